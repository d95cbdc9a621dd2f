#include "model/term.h"

#include <gtest/gtest.h>

namespace selfassess {
namespace {

Term T(std::string_view text) {
  auto term = Term::Parse(text);
  EXPECT_TRUE(term.has_value()) << text << ": " << term.error().message;
  return term.value_or(Term());
}

TEST(Term, ParsesAndPrintsEveryKind) {
  EXPECT_EQ(T("raise(arms)").ToString(), "raise(arms)");
  EXPECT_EQ(T("  at( cup , table )").ToString(), "at(cup,table)");
  EXPECT_EQ(T("?agent").kind(), Term::Kind::kVariable);
  EXPECT_EQ(T("?agent").ToString(), "?agent");
  EXPECT_EQ(T("0.4").number(), 0.4);
  EXPECT_EQ(T("-3").number(), -3.0);
  EXPECT_EQ(T("1e3").ToString(), "1000");
  EXPECT_EQ(T("\"a \\\"q\\\" b\"").name(), "a \"q\" b");
  EXPECT_EQ(T("go-to(break_room)").name(), "go-to");
}

TEST(Term, PrintedFormParsesBackToAnEqualTerm) {
  for (std::string_view text : {"f(g(?x,1.5),\"s,t\",c)", "not(looking(?any))", "x", "-0.25"}) {
    Term term = T(text);
    EXPECT_EQ(T(term.ToString()), term) << text;
  }
}

TEST(Term, EmptyArgumentListIsTheConstant) {
  EXPECT_EQ(T("dance()"), T("dance"));
  EXPECT_EQ(T("dance()").kind(), Term::Kind::kConstant);
}

TEST(Term, ParseErrorsNameTheColumn) {
  auto missing_paren = Term::Parse("raise(arms");
  ASSERT_FALSE(missing_paren);
  EXPECT_EQ(missing_paren.error().code, ErrorCode::kParse);
  EXPECT_NE(missing_paren.error().message.find("column 11"), std::string::npos)
      << missing_paren.error().message;

  auto junk = Term::Parse("raise(arms) x");
  ASSERT_FALSE(junk);
  EXPECT_NE(junk.error().message.find("column 13"), std::string::npos) << junk.error().message;

  auto bad_variable = Term::Parse("f(?)");
  ASSERT_FALSE(bad_variable);
  EXPECT_NE(bad_variable.error().message.find("column 4"), std::string::npos);

  EXPECT_FALSE(Term::Parse(""));
  EXPECT_FALSE(Term::Parse("f(,)"));
  EXPECT_FALSE(Term::Parse("\"open"));
  EXPECT_FALSE(Term::Parse("1.2.3"));
}

TEST(Term, DeepNestingIsAnErrorNotACrash) {
  std::string text;
  for (int i = 0; i < 10000; ++i) text += "f(";
  auto term = Term::Parse(text);
  ASSERT_FALSE(term);
  EXPECT_NE(term.error().message.find("nested too deeply"), std::string::npos);
}

TEST(Term, UnifyBindsVariablesBothWays) {
  Bindings bindings;
  ASSERT_TRUE(Unify(T("raise(?part)"), T("raise(arms)"), bindings));
  EXPECT_EQ(bindings.at("part"), T("arms"));
  Bindings more;
  ASSERT_TRUE(Unify(T("at(?x,table)"), T("at(cup,?y)"), more));
  EXPECT_EQ(Substitute(T("at(?x,?y)"), more), T("at(cup,table)"));
}

TEST(Term, FailedUnifyLeavesBindingsUnchanged) {
  Bindings bindings{{"z", T("1")}};
  EXPECT_FALSE(Unify(T("f(?x,b)"), T("f(a,c)"), bindings));
  EXPECT_EQ(bindings.size(), 1u);
  EXPECT_FALSE(Unify(T("f(a)"), T("g(a)"), bindings));
  EXPECT_FALSE(Unify(T("f(a)"), T("f(a,b)"), bindings));
  EXPECT_FALSE(Unify(T("1"), T("2"), bindings));
}

TEST(Term, OccursCheckRejectsCyclicBindings) {
  Bindings bindings;
  EXPECT_FALSE(Unify(T("?x"), T("f(?x)"), bindings));
}

TEST(Term, SharedVariablesMustAgree) {
  Bindings bindings;
  EXPECT_TRUE(Unify(T("p(?x,?x)"), T("p(a,a)"), bindings));
  Bindings other;
  EXPECT_FALSE(Unify(T("p(?x,?x)"), T("p(a,b)"), other));
}

TEST(Term, OrderingAndHashAreConsistentWithEquality) {
  EXPECT_EQ(T("f(a)").Hash(), T("f( a )").Hash());
  EXPECT_LT(T("f(a)"), T("f(b)"));
  EXPECT_NE(T("f(a)"), T("f(\"a\")"));
  EXPECT_NE(T("f(1)"), T("f(a)"));
  EXPECT_EQ(T("f(1)"), T("f(1.0)"));
}

TEST(Term, RenameAndCollectVariables) {
  std::vector<std::string> names;
  CollectVariables(T("f(?x,g(?y,?x))"), names);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(RenameVariables(T("f(?x,a)"), "#1").ToString(), "f(?x#1,a)");
  EXPECT_FALSE(T("f(?x)").IsGround());
  EXPECT_TRUE(T("f(x)").IsGround());
}

TEST(Term, ParseTermsNamesTheItem) {
  auto terms = ParseTerms({"a", "b(", "c"});
  ASSERT_FALSE(terms);
  EXPECT_NE(terms.error().message.find("item 2"), std::string::npos);
}

}  // namespace
}  // namespace selfassess
