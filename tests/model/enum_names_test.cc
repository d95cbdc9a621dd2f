// EnumNames (model/enum_names.h): one table read by ToString and Parse.
#include "model/enum_names.h"

#include <gtest/gtest.h>

namespace selfassess {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr EnumNames<Colour, 3> kColourNames{"colour", "red|green|blue"};

TEST(EnumNames, NamesFollowTheDeclarationOrder) {
  static_assert(kColourNames.Name(Colour::kGreen) == "green");
  EXPECT_EQ(kColourNames.Name(Colour::kRed), "red");
  EXPECT_EQ(kColourNames.Name(Colour::kBlue), "blue");
}

TEST(EnumNames, ParseIsTheInverseAndNamesWhatItDoesNotKnow) {
  for (Colour colour : {Colour::kRed, Colour::kGreen, Colour::kBlue}) {
    auto parsed = kColourNames.Parse(kColourNames.Name(colour));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, colour);
  }
  EXPECT_FALSE(kColourNames.Find("Red")) << "exact names only";
  auto unknown = kColourNames.Parse("mauve");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::kParse);
  EXPECT_EQ(unknown.error().message, "unknown colour 'mauve'");
}

}  // namespace
}  // namespace selfassess
