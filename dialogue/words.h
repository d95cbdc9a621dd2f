// Words of an English utterance: splitting that tolerates case, punctuation and extra
// spaces while keeping a term written inline ("raise(arms)") in one piece, and the
// small text helpers the parser and the conversation share.
#ifndef SELFASSESS_DIALOGUE_WORDS_H_
#define SELFASSESS_DIALOGUE_WORDS_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace selfassess {

// One word as written and in ASCII lower case.
struct Word {
  std::string text;
  std::string lower;
};

// Splits an utterance into words. Outside parentheses, whitespace (and control
// characters), commas, semicolons and colons separate words, and . ! ? and quotes are
// stripped from both ends of a word; inside parentheses everything is kept, so
// "raise( arms )" stays one word. Never fails: any byte string gives some words.
std::vector<Word> SplitWords(std::string_view text);

// ASCII lower case; other bytes unchanged.
std::string ToLower(std::string_view text);
// The first byte in ASCII upper case: "dance has ended" -> "Dance has ended".
std::string Capitalize(std::string_view text);
bool EqualsIgnoreCase(std::string_view a, std::string_view b);

// Words [begin, end) joined by single spaces, as written or in lower case.
std::string JoinWords(const std::vector<Word>& words, std::size_t begin, std::size_t end,
                      bool lower);

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_WORDS_H_
