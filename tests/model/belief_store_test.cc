#include "model/belief_store.h"

#include <gtest/gtest.h>

namespace selfassess {
namespace {

Term T(std::string_view text) { return *Term::Parse(text); }

class BeliefStoreTest : public testing::Test {
 protected:
  void SetUp() override {
    for (const char* fact : {"down(arms)", "looking(forward)", "open(door)", "open(window)",
                             "standing(self)"}) {
      ASSERT_TRUE(store_.Assert(T(fact)));
    }
    ASSERT_TRUE(store_.AddRule(*Rule::Parse("reachable(?x) :- open(?x)")));
  }
  BeliefStore store_;
};

TEST_F(BeliefStoreTest, FactsAndRulesAnswerTruth) {
  EXPECT_TRUE(*store_.Holds(T("down(arms)")));
  EXPECT_FALSE(*store_.Holds(T("up(arms)")));
  EXPECT_TRUE(*store_.Holds(T("reachable(door)")));
  EXPECT_FALSE(*store_.Holds(T("reachable(wall)")));
  EXPECT_TRUE(*store_.Holds(T("looking(?where)")));
}

TEST_F(BeliefStoreTest, QueryReturnsEveryBindingInOrder) {
  auto solutions = store_.Query(T("reachable(?x)"));
  ASSERT_TRUE(solutions);
  ASSERT_EQ(solutions->size(), 2u);
  EXPECT_EQ((*solutions)[0].at("x"), T("door"));
  EXPECT_EQ((*solutions)[1].at("x"), T("window"));
  // Only the query's own variables appear, never the renamed rule variables.
  EXPECT_EQ((*solutions)[0].size(), 1u);
}

TEST_F(BeliefStoreTest, NegationByFailure) {
  EXPECT_TRUE(*store_.Holds(T("not(up(arms))")));
  EXPECT_FALSE(*store_.Holds(T("not(down(arms))")));
  EXPECT_TRUE(*store_.HoldsAll({T("open(?x)"), T("not(reachable(wall))")}));
}

TEST_F(BeliefStoreTest, ApplyRetractsEveryMatchAndAssertsInOrder) {
  Bindings bindings{{"dir", T("left")}};
  ASSERT_TRUE(store_.Apply({T("not(looking(?any))"), T("looking(?dir)")}, bindings));
  EXPECT_TRUE(*store_.Holds(T("looking(left)")));
  EXPECT_FALSE(*store_.Holds(T("looking(forward)")));
  EXPECT_EQ(store_.Retract(T("open(?x)")), 2u);
  EXPECT_FALSE(*store_.Holds(T("reachable(door)")));
}

TEST_F(BeliefStoreTest, ApplyWithUnboundEffectChangesNothing) {
  auto result = store_.Apply({T("not(down(arms))"), T("up(?part)")}, {});
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_TRUE(*store_.Holds(T("down(arms)")));
}

TEST_F(BeliefStoreTest, AssertRejectsNonGroundAndDuplicatesAreNoOps) {
  EXPECT_FALSE(store_.Assert(T("up(?x)")));
  EXPECT_FALSE(store_.Assert(T("not(up(arms))")));
  EXPECT_FALSE(store_.Assert(T("42")));
  std::size_t before = store_.facts().size();
  ASSERT_TRUE(store_.Assert(T("down(arms)")));
  EXPECT_EQ(store_.facts().size(), before);
}

TEST_F(BeliefStoreTest, FirstFailingNamesTheCondition) {
  auto failing = store_.FirstFailing({T("down(arms)"), T("looking(?d)"), T("up(?p)")},
                                     {{"p", T("head")}});
  ASSERT_TRUE(failing);
  ASSERT_TRUE(failing->has_value());
  EXPECT_EQ(failing->value(), T("up(head)"));
  auto none = store_.FirstFailing({T("down(arms)")}, {});
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->has_value());
}

TEST(BeliefStore, NonTerminatingRulesHitTheDepthBound) {
  BeliefStore store(BeliefStore::Options{.max_depth = 20});
  ASSERT_TRUE(store.AddRule(*Rule::Parse("p(?x) :- p(f(?x))")));
  auto result = store.Holds(T("p(a)"));
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kLimitExceeded);
  EXPECT_NE(result.error().message.find("20"), std::string::npos);
}

TEST(BeliefStore, RecursiveRulesThatTerminateWork) {
  BeliefStore store;
  ASSERT_TRUE(store.Assert(T("edge(a,b)")));
  ASSERT_TRUE(store.Assert(T("edge(b,c)")));
  ASSERT_TRUE(store.AddRule(*Rule::Parse("path(?x,?y) :- edge(?x,?y)")));
  ASSERT_TRUE(store.AddRule(*Rule::Parse("path(?x,?z) :- edge(?x,?y), path(?y,?z)")));
  EXPECT_TRUE(*store.Holds(T("path(a,c)")));
  auto reachable = store.Query(T("path(a,?to)"));
  ASSERT_TRUE(reachable);
  EXPECT_EQ(reachable->size(), 2u);
}

TEST(BeliefStore, TooManySolutionsIsAnError) {
  BeliefStore store(BeliefStore::Options{.max_solutions = 3});
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(store.Assert(Term::Compound("n", {Term::Number(i)})));
  auto result = store.Query(T("n(?x)"));
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kLimitExceeded);
}

TEST(Rule, ParseErrorsNameWhere) {
  auto rule = Rule::Parse("a(?x) :- b(?x), c(");
  ASSERT_FALSE(rule);
  EXPECT_EQ(rule.error().code, ErrorCode::kParse);
  EXPECT_NE(rule.error().message.find("body item 2"), std::string::npos) << rule.error().message;
  EXPECT_FALSE(Rule::Parse("a :- b :- c"));
  auto parsed = Rule::Parse("at(?x, ?y) :- on(?x, ?y), not(moving(?x))");
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->body.size(), 2u);
  EXPECT_EQ(parsed->ToString(), "at(?x,?y) :- on(?x,?y), not(moving(?x))");
}

}  // namespace
}  // namespace selfassess
