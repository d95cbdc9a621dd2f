#include "dialogue/words.h"

#include <algorithm>

namespace selfassess {
namespace {

bool IsSeparator(unsigned char c) {
  return c <= 0x20 || c == 0x7f || c == ',' || c == ';' || c == ':';
}

bool IsStrippable(char c) {
  return c == '.' || c == '!' || c == '?' || c == '"' || c == '\'' || c == '`';
}

void Push(std::string& current, std::vector<Word>& words) {
  std::size_t begin = 0;
  std::size_t end = current.size();
  while (begin < end && IsStrippable(current[begin])) ++begin;
  // A word that ends a written term, such as "raise(arms).", keeps its ')'.
  while (end > begin && IsStrippable(current[end - 1])) --end;
  if (end > begin) {
    std::string text = current.substr(begin, end - begin);
    std::string lower = ToLower(text);
    words.push_back(Word{std::move(text), std::move(lower)});
  }
  current.clear();
}

}  // namespace

std::vector<Word> SplitWords(std::string_view text) {
  std::vector<Word> words;
  std::string current;
  int depth = 0;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (depth > 0) {
      if (c == '(') ++depth;
      if (c == ')') --depth;
      // Inside a term, control characters still read as spaces.
      current.push_back(c < 0x20 || c == 0x7f ? ' ' : ch);
      continue;
    }
    if (IsSeparator(c)) {
      Push(current, words);
      continue;
    }
    if (c == '(') ++depth;
    current.push_back(ch);
  }
  Push(current, words);
  return words;
}

std::string ToLower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](char c) {
    return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
  });
  return out;
}

std::string Capitalize(std::string_view text) {
  std::string out(text);
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z') {
    out[0] = static_cast<char>(out[0] - 'a' + 'A');
  }
  return out;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && ToLower(a) == ToLower(b);
}

std::string JoinWords(const std::vector<Word>& words, std::size_t begin, std::size_t end,
                      bool lower) {
  std::string out;
  end = std::min(end, words.size());
  for (std::size_t i = begin; i < end; ++i) {
    if (!out.empty()) out.push_back(' ');
    out += lower ? words[i].lower : words[i].text;
  }
  return out;
}

}  // namespace selfassess
