#include "model/text.h"

#include <gtest/gtest.h>

#include <string>

namespace selfassess {
namespace {

TEST(Text, FindsTheFirstByteThatIsNotUtf8OrIsNul) {
  EXPECT_EQ(FindInvalidUtf8OrNul("plain ascii"), std::nullopt);
  EXPECT_EQ(FindInvalidUtf8OrNul("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
            std::nullopt);
  EXPECT_EQ(FindInvalidUtf8OrNul("ab\xff"), 2u);
  EXPECT_EQ(FindInvalidUtf8OrNul("a\xc3"), 1u);             // cut short
  EXPECT_EQ(FindInvalidUtf8OrNul("\xc0\xaf"), 0u);          // overlong '/'
  EXPECT_EQ(FindInvalidUtf8OrNul("x\xed\xa0\x80"), 1u);     // a surrogate
  EXPECT_EQ(FindInvalidUtf8OrNul("\xf4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(FindInvalidUtf8OrNul(std::string("R\0x", 3)), 1u);
}

// Issue 12: a message echoed a 128 KB input whole, and cut 'é' in half.
TEST(Text, AnExcerptIsShortCutAtACharacterAndEscapesWhatIsNotText) {
  EXPECT_EQ(Excerpt("dance"), "dance");
  EXPECT_EQ(Excerpt(std::string(100, 'a'), 10), "aaaaaaaaaa... (100 bytes)");
  std::string accents;
  for (int i = 0; i < 10; ++i) accents += "\xc3\xa9";
  EXPECT_EQ(Excerpt(accents, 5), "\xc3\xa9\xc3\xa9... (20 bytes)");  // never 2.5 of them
  EXPECT_EQ(Excerpt("a\xff"
                    "b"),
            "a\\xffb");
  EXPECT_EQ(Excerpt(std::string("R\0x", 3)), "R\\x00x");
  EXPECT_EQ(Excerpt("two\nlines"), "two\\x0alines");
  EXPECT_EQ(CharacterAt("a\xc3\xa9z", 1), "\xc3\xa9");
  EXPECT_EQ(CharacterAt("a\xffz", 1), "\xff");
}

}  // namespace
}  // namespace selfassess
