#include "model/context.h"

#include <gtest/gtest.h>

namespace selfassess {
namespace {

TEST(Context, ParsesCategoricalAndNumericFeatures) {
  auto context = Context::Parse({"light=dim", "clutter=high", "battery=0.4"});
  ASSERT_TRUE(context) << context.error().message;
  EXPECT_EQ(context->ToString(), "battery=0.4,clutter=high,light=dim");
  EXPECT_TRUE(context->Get("battery")->is_numeric());
  EXPECT_DOUBLE_EQ(context->Get("battery")->number(), 0.4);
  EXPECT_EQ(context->Get("clutter")->category(), "high");
  EXPECT_FALSE(context->Get("floor"));
  EXPECT_TRUE(context->HasNumeric());
}

TEST(Context, CanonicalFormRoundTrips) {
  auto context = Context::Parse({"floor=carpet", "battery=1"});
  ASSERT_TRUE(context);
  auto again = Context::ParseCanonical(context->ToString());
  ASSERT_TRUE(again);
  EXPECT_EQ(*again, *context);
  auto empty = Context::ParseCanonical("");
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->empty());
}

TEST(Context, RejectsMalformedFeaturesNamingThem) {
  for (const char* bad : {"floor", "=carpet", "floor=", "fl oor=x", "floor=a=b", "1x=2",
                          "battery=nan", "battery=inf", "floor=car pet"}) {
    auto feature = Context::ParseFeature(bad);
    ASSERT_FALSE(feature) << bad;
    EXPECT_EQ(feature.error().code, ErrorCode::kParse);
    EXPECT_NE(feature.error().message.find(bad), std::string::npos) << feature.error().message;
  }
}

TEST(Context, RejectsARepeatedFeature) {
  auto context = Context::Parse({"floor=carpet", "floor=tile"});
  ASSERT_FALSE(context);
  EXPECT_NE(context.error().message.find("more than once"), std::string::npos);
}

TEST(Context, SubsetAndOrdering) {
  Context small = *Context::Parse({"floor=carpet"});
  Context big = *Context::Parse({"floor=carpet", "light=dim"});
  EXPECT_TRUE(small.IsSubsetOf(big));
  EXPECT_FALSE(big.IsSubsetOf(small));
  EXPECT_TRUE(Context().IsSubsetOf(small));
  EXPECT_NE(small, big);
  EXPECT_EQ(ContextHash()(small), ContextHash()(*Context::ParseCanonical("floor=carpet")));
}

}  // namespace
}  // namespace selfassess
