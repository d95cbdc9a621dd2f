#include "dialogue/parser.h"

#include <array>
#include <span>
#include <string_view>
#include <utility>

namespace selfassess {
namespace {

// Matches `pattern` against words[pos...]. Pattern words are separated by spaces; "a|b"
// accepts either word; a leading '~' makes the word optional (taken when present, with
// no backtracking). Returns the position after the match.
std::optional<std::size_t> MatchAt(const std::vector<Word>& words, std::size_t pos,
                                   std::string_view pattern) {
  std::size_t i = 0;
  while (i < pattern.size()) {
    std::size_t end = pattern.find(' ', i);
    if (end == std::string_view::npos) end = pattern.size();
    std::string_view token = pattern.substr(i, end - i);
    i = end + 1;
    if (token.empty()) continue;
    const bool optional = token.front() == '~';
    if (optional) token.remove_prefix(1);
    bool matched = false;
    if (pos < words.size()) {
      std::size_t j = 0;
      while (j <= token.size() && !matched) {
        std::size_t bar = token.find('|', j);
        if (bar == std::string_view::npos) bar = token.size();
        matched = token.substr(j, bar - j) == words[pos].lower;
        j = bar + 1;
      }
    }
    if (matched) {
      ++pos;
    } else if (!optional) {
      return std::nullopt;
    }
  }
  return pos;
}

// The first of `patterns` that matches at `pos`.
std::optional<std::size_t> MatchAny(const std::vector<Word>& words, std::size_t pos,
                                    std::span<const std::string_view> patterns) {
  for (std::string_view pattern : patterns) {
    if (auto end = MatchAt(words, pos, pattern)) return end;
  }
  return std::nullopt;
}

bool MatchesWhole(const std::vector<Word>& words, std::string_view pattern) {
  auto end = MatchAt(words, 0, pattern);
  return end && *end == words.size();
}

Word MakeWord(std::string text) {
  std::string lower = ToLower(text);
  return Word{std::move(text), std::move(lower)};
}

// Spells out the contractions the forms use: what's -> what is, i'd -> i would.
std::vector<Word> ExpandContractions(const std::vector<Word>& words) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kExpansions = {{
      {"what's", "what is"},
      {"whats", "what is"},
      {"what're", "what are"},
      {"how's", "how is"},
      {"it's", "it is"},
      {"that's", "that is"},
      {"you're", "you are"},
      {"don't", "do not"},
      {"i'd", "i would"},
      {"i'm", "i am"},
      {"let's", "let us"},
      {"who's", "who is"},
  }};
  std::vector<Word> out;
  out.reserve(words.size());
  for (const Word& word : words) {
    bool expanded = false;
    for (const auto& [contraction, expansion] : kExpansions) {
      if (word.lower != contraction) continue;
      std::size_t space = expansion.find(' ');
      out.push_back(MakeWord(std::string(expansion.substr(0, space))));
      out.push_back(MakeWord(std::string(expansion.substr(space + 1))));
      expanded = true;
      break;
    }
    if (!expanded) out.push_back(word);
  }
  return out;
}

// Replaces the typographic apostrophe (U+2019) by '.
std::string StraightenApostrophes(std::string_view text) {
  static constexpr std::string_view kCurly = "\xE2\x80\x99";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.substr(i, kCurly.size()) == kCurly) {
      out.push_back('\'');
      i += kCurly.size() - 1;
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

std::vector<Word> Slice(const std::vector<Word>& words, std::size_t begin, std::size_t end) {
  if (begin >= end || begin >= words.size()) return {};
  return std::vector<Word>(words.begin() + static_cast<std::ptrdiff_t>(begin),
                           words.begin() + static_cast<std::ptrdiff_t>(std::min(end, words.size())));
}

std::optional<StepLocation> LocationOf(const std::string& word) {
  if (word == "current" || word == "present") return StepLocation::kCurrent;
  if (word == "previous" || word == "prior" || word == "last" || word == "preceding") {
    return StepLocation::kPrevious;
  }
  if (word == "next" || word == "following" || word == "upcoming") return StepLocation::kNext;
  return std::nullopt;
}

Request StepOfCurrentGoal(StepLocation location) {
  Request request;
  request.kind = Request::Kind::kStepOf;
  request.location = location;
  return request;
}

Request Simple(Request::Kind kind) {
  Request request;
  request.kind = kind;
  return request;
}

}  // namespace

UtteranceParser::UtteranceParser(const ActionLibrary& library)
    : library_(library), matcher_(library) {
  for (const Word& word : SplitWords(library_.robot_name())) robot_name_.push_back(word.lower);
}

Request UtteranceParser::Parse(std::string_view utterance) const {
  try {
    return ParseWords(ExpandContractions(SplitWords(StraightenApostrophes(utterance))), true);
  } catch (...) {
    // Nothing below is expected to throw; an allocation failure reads as not understood.
    return Simple(Request::Kind::kUnknown);
  }
}

bool UtteranceParser::IsRobotName(const std::vector<Word>& words, std::size_t begin,
                                  std::size_t& end) const {
  if (robot_name_.empty() || begin + robot_name_.size() > words.size()) return false;
  for (std::size_t i = 0; i < robot_name_.size(); ++i) {
    if (words[begin + i].lower != robot_name_[i]) return false;
  }
  end = begin + robot_name_.size();
  return true;
}

Request UtteranceParser::ParseWords(std::vector<Word> words, bool allow_greeting) const {
  if (words.empty() || words.size() > kMaxWords) return Simple(Request::Kind::kUnknown);
  if (allow_greeting) {
    if (auto greeting = ParseGreeting(words)) return *greeting;
  }
  // The robot's name alone is a greeting.
  std::size_t name_end = 0;
  if (IsRobotName(words, 0, name_end) && name_end == words.size()) {
    Request request = Simple(Request::Kind::kGreet);
    request.name = JoinWords(words, 0, words.size(), false);
    return request;
  }
  // Politeness, fillers and the robot's name as a vocative.
  bool polite = false;
  std::vector<Word> kept;
  for (Word& word : words) {
    if (word.lower == "please" || word.lower == "kindly") {
      polite = true;
    } else {
      kept.push_back(std::move(word));
    }
  }
  words = std::move(kept);
  for (bool changed = true; changed && !words.empty();) {
    changed = false;
    const std::string& first = words.front().lower;
    if (first == "okay" || first == "ok" || first == "now" || first == "so" ||
        first == "alright" || first == "well") {
      words.erase(words.begin());
      changed = true;
    } else if (IsRobotName(words, 0, name_end) && name_end < words.size()) {
      words.erase(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(name_end));
      changed = true;
    } else if (words.size() > robot_name_.size() &&
               IsRobotName(words, words.size() - robot_name_.size(), name_end)) {
      words.resize(words.size() - robot_name_.size());
      changed = true;
    }
  }
  if (words.empty()) return Simple(Request::Kind::kUnknown);

  if (auto request = ParseControl(words)) return *request;
  if (auto request = ParseCompare(words)) return *request;
  if (auto request = ParseWeakestStep(words)) return *request;
  if (auto request = ParseStepOf(words)) return *request;
  if (auto request = ParseDuration(words)) return *request;
  if (auto request = ParseConfidence(words)) return *request;
  if (auto request = ParseProbability(words)) return *request;
  if (auto request = ParseDescribe(words)) return *request;
  if (auto request = ParseKnowHow(words, polite)) return *request;
  if (auto request = ParseDo(words)) return *request;

  // "Dance." or "Please fly.": an order when the action is known or asked politely.
  PhraseMatch match = MatchPhrase(words);
  if (match.known || polite) {
    Request request = Simple(Request::Kind::kDo);
    request.action = std::move(match.action);
    request.phrase = std::move(match.phrase);
    return request;
  }
  return Simple(Request::Kind::kUnknown);
}

std::optional<Request> UtteranceParser::ParseGreeting(const std::vector<Word>& words) const {
  auto pos = MatchAny(words, 0,
                      std::array<std::string_view, 3>{
                          "hello|hi|hey|greetings|howdy|hiya",
                          "good morning|afternoon|evening|day",
                          "nice to meet you",
                      });
  if (!pos) return std::nullopt;
  while (*pos < words.size() && (words[*pos].lower == "there" || words[*pos].lower == "again" ||
                                 words[*pos].lower == "to")) {
    ++*pos;
  }
  Request greet = Simple(Request::Kind::kGreet);
  if (*pos == words.size()) return greet;
  std::size_t name_end = 0;
  if (IsRobotName(words, *pos, name_end)) {
    greet.name = JoinWords(words, *pos, name_end, false);
    if (name_end == words.size()) return greet;
    // "Hello Dempster, please dance." answers the request.
    Request rest = ParseWords(Slice(words, name_end, words.size()), false);
    return rest.kind == Request::Kind::kUnknown ? greet : rest;
  }
  Request rest = ParseWords(Slice(words, *pos, words.size()), false);
  if (rest.kind != Request::Kind::kUnknown) return rest;
  for (std::size_t i = *pos; i < words.size(); ++i) {
    if (words[i].lower == "please" || words[i].lower == "kindly") continue;
    if (!greet.name.empty()) greet.name.push_back(' ');
    greet.name += words[i].text;
  }
  return greet;
}

std::optional<Request> UtteranceParser::ParseControl(const std::vector<Word>& words) const {
  const std::string& first = words.front().lower;
  if (MatchAt(words, 0, "stop|wait|pause for ~a|one moment|second|minute|bit|while") ||
      first == "pause" || first == "wait" || first == "freeze" || MatchAt(words, 0, "hold on|it") ||
      MatchAt(words, 0, "hang on")) {
    return Simple(Request::Kind::kSuspend);
  }
  if (first == "resume" || first == "continue" || first == "proceed" || first == "unpause" ||
      MatchesWhole(words, "go on") || MatchesWhole(words, "carry on") ||
      MatchesWhole(words, "keep going") || MatchesWhole(words, "go ahead")) {
    return Simple(Request::Kind::kResume);
  }
  if (first == "stop" || first == "cancel" || first == "abort" || first == "quit" ||
      MatchAt(words, 0, "never mind") || MatchesWhole(words, "forget it")) {
    return Simple(Request::Kind::kCancel);
  }
  return std::nullopt;
}

std::optional<Request> UtteranceParser::ParseStepOf(const std::vector<Word>& words) const {
  if (auto end = MatchAt(words, 0, "what are you doing")) {
    if (*end == words.size() || MatchesWhole(words, "what are you doing now") ||
        MatchesWhole(words, "what are you doing right now") ||
        MatchesWhole(words, "what are you doing at the moment")) {
      return StepOfCurrentGoal(StepLocation::kCurrent);
    }
    if (MatchesWhole(words, "what are you doing next")) {
      return StepOfCurrentGoal(StepLocation::kNext);
    }
  }
  if (MatchesWhole(words, "what did you just do") || MatchesWhole(words, "what did you do last") ||
      MatchesWhole(words, "what did you do before this|that")) {
    return StepOfCurrentGoal(StepLocation::kPrevious);
  }
  if (MatchesWhole(words, "what will you do next") || MatchesWhole(words, "what is next") ||
      MatchesWhole(words, "what comes next")) {
    return StepOfCurrentGoal(StepLocation::kNext);
  }
  std::optional<std::size_t> pos;
  StepLocation location = StepLocation::kCurrent;
  if (auto end = MatchAt(words, 0, "what|which step are you on|at|in")) {
    pos = end;
  } else if (auto start = MatchAt(words, 0, "what|which ~is|was ~will ~be ~the|your")) {
    if (*start < words.size()) {
      if (auto found = LocationOf(words[*start].lower)) {
        if (auto end = MatchAt(words, *start + 1, "step")) {
          location = *found;
          pos = end;
        }
      }
    }
  }
  if (!pos) return std::nullopt;
  if (auto end = MatchAt(words, *pos, "now")) pos = end;
  if (*pos == words.size()) return StepOfCurrentGoal(location);
  auto of = MatchAt(words, *pos, "of|in|for");
  if (!of || *of == words.size()) return std::nullopt;
  std::optional<Request> request = About(Request::Kind::kStepOf, words, *of);
  if (request) request->location = location;
  return request;
}

std::optional<Request> UtteranceParser::ParseProbability(const std::vector<Word>& words) const {
  std::optional<std::size_t> pos;
  if (auto end = MatchAt(words, 0,
                         "what|how is|are ~the|your probability|chance|chances|likelihood|odds")) {
    if (auto to = MatchAt(words, *end, "for you to")) {
      pos = to;
    } else if (auto you = MatchAt(words, *end, "~that|of you")) {
      pos = you;
    }
  } else if (auto to = MatchAny(words, 0,
                                std::array<std::string_view, 2>{
                                    "how likely|probable are you to",
                                    "how likely|probable is it for you to",
                                })) {
    pos = to;
  } else if (auto you = MatchAt(words, 0, "how likely|probable is it ~that you")) {
    pos = you;
  }
  if (!pos) return std::nullopt;
  if (auto end = MatchAny(words, *pos,
                          std::array<std::string_view, 3>{
                              "are able to",
                              "would|will be able to",
                              "can|will|could|would|might|shall",
                          })) {
    pos = end;
  }
  if (auto end = MatchAt(words, *pos, "successfully")) pos = end;
  return About(Request::Kind::kProbability, words, *pos);
}

std::optional<Request> UtteranceParser::ParseDuration(const std::vector<Word>& words) const {
  static constexpr std::array<std::string_view, 5> kPatterns = {
      "how long will|would|does|could|might it take ~you to",
      "how long do|would|will you need to",
      "how much time will|would|does|do it take ~you to",
      "how much time do|would|will you need to",
      "how long will|would|does|do ~it take ~you to",
  };
  return AboutAfterAny(Request::Kind::kDuration, words, kPatterns);
}

std::optional<Request> UtteranceParser::ParseConfidence(const std::vector<Word>& words) const {
  auto end = MatchAt(words, 0, "how sure|confident|certain are you");
  if (!end) return std::nullopt;
  std::size_t pos = *end;
  if (auto you = MatchAt(words, pos, "~that you")) pos = *you;
  if (auto can = MatchAny(words, pos,
                          std::array<std::string_view, 3>{
                              "are able to",
                              "would|will be able to",
                              "can|will|could|would",
                          })) {
    pos = *can;
  } else if (auto of = MatchAt(words, *end, "of|about")) {
    pos = *of;
  }
  return About(Request::Kind::kConfidence, words, pos);
}

std::optional<Request> UtteranceParser::ParseWeakestStep(const std::vector<Word>& words) const {
  // "Which step of dance is most likely to fail?", "What is the weakest step of dance?",
  // "Which step of dance is the riskiest?"
  std::optional<std::size_t> of;
  if (auto step = MatchAt(words, 0, "which|what step ~of|in")) of = step;
  if (!of) {
    if (auto weakest = MatchAt(words, 0, "what|which is the weakest|riskiest step of|in")) {
      return About(Request::Kind::kWeakestStep, words, *weakest);
    }
    return std::nullopt;
  }
  // Find where the action phrase ends: at "is most likely to fail" / "is the riskiest".
  for (std::size_t i = *of; i < words.size(); ++i) {
    if (words[i].lower != "is" && words[i].lower != "would" && words[i].lower != "will") {
      continue;
    }
    auto tail = MatchAny(words, i,
                         std::array<std::string_view, 4>{
                             "is most likely to fail",
                             "is the most likely to fail",
                             "would|will most likely fail",
                             "is the riskiest|weakest",
                         });
    if (tail && *tail == words.size() && i > *of) {
      return About(Request::Kind::kWeakestStep, Slice(words, 0, i), *of);
    }
  }
  return std::nullopt;
}

std::optional<Request> UtteranceParser::ParseCompare(const std::vector<Word>& words) const {
  // "Which is more likely to succeed, X or Y?", "Which is faster, X or Y?",
  // "Which would be quicker, X or Y?"
  bool by_duration = false;
  std::optional<std::size_t> pos;
  if (auto end = MatchAt(words, 0,
                         "which|what is|would|will ~be more likely to succeed|work")) {
    pos = end;
  } else if (auto faster = MatchAt(words, 0,
                                   "which|what is|would|will ~be faster|quicker|shorter")) {
    pos = faster;
    by_duration = true;
  }
  if (!pos) return std::nullopt;
  if (auto of = MatchAt(words, *pos, "for you")) pos = of;
  if (auto to = MatchAt(words, *pos, "to")) pos = to;
  std::size_t or_at = words.size();
  for (std::size_t i = *pos; i < words.size(); ++i) {
    if (words[i].lower == "or") or_at = i;
  }
  if (or_at == words.size() || or_at == *pos || or_at + 1 == words.size()) return std::nullopt;
  auto first = About(Request::Kind::kCompare, Slice(words, 0, or_at), *pos);
  auto second = About(Request::Kind::kCompare, words, or_at + 1);
  if (!first || !second) return std::nullopt;
  first->other_action = std::move(second->action);
  first->other_phrase = std::move(second->phrase);
  first->by_duration = by_duration;
  return first;
}

std::optional<Request> UtteranceParser::ParseDescribe(const std::vector<Word>& words) const {
  static constexpr std::array<std::string_view, 8> kPatterns = {
      "~can|could ~you describe|explain how you would|will|can",
      "~can|could ~you describe|explain how ~to|you",
      "~can|could ~you tell me how you would|will|can",
      "~can|could ~you tell me how ~to|you",
      "how would|do|will|can|should you",
      "how to",
      "~can|could ~you describe|explain",
      "what would you do to",
  };
  return AboutAfterAny(Request::Kind::kDescribe, words, kPatterns);
}

std::optional<Request> UtteranceParser::ParseKnowHow(const std::vector<Word>& words,
                                                     bool polite) const {
  static constexpr std::array<std::string_view, 5> kPatterns = {
      "do you know how ~to",
      "are you able to",
      "would|will you be able to",
      "is it possible for you to",
      "do you have the ability to",
  };
  if (auto known = AboutAfterAny(Request::Kind::kKnowHow, words, kPatterns)) return known;
  if (auto pos = MatchAt(words, 0, "can|could you")) {
    return About(polite ? Request::Kind::kDo : Request::Kind::kKnowHow, words, *pos);
  }
  return std::nullopt;
}

std::optional<Request> UtteranceParser::ParseDo(const std::vector<Word>& words) const {
  static constexpr std::array<std::string_view, 6> kPatterns = {
      "would|will you",
      "i want|need you to",
      "i would like you to",
      "go ahead and",
      "try to",
      "you should|may|must",
  };
  return AboutAfterAny(Request::Kind::kDo, words, kPatterns);
}

std::optional<Request> UtteranceParser::AboutAfterAny(
    Request::Kind kind, const std::vector<Word>& words,
    std::span<const std::string_view> patterns) const {
  auto pos = MatchAny(words, 0, patterns);
  if (!pos) return std::nullopt;
  return About(kind, words, *pos);
}

std::optional<Request> UtteranceParser::About(Request::Kind kind, const std::vector<Word>& words,
                                              std::size_t begin) const {
  if (begin >= words.size()) return std::nullopt;
  PhraseMatch match = MatchPhrase(Slice(words, begin, words.size()));
  Request request = Simple(kind);
  request.action = std::move(match.action);
  request.phrase = std::move(match.phrase);
  return request;
}

PhraseMatch UtteranceParser::MatchPhrase(std::vector<Word> words) const {
  ToFirstPerson(words);
  PhraseMatch match = matcher_.Match(words);
  if (match.known || words.empty()) return match;
  // "dance now", "dance for me again", "the dance", "my dance".
  std::vector<Word> trimmed = words;
  for (bool changed = true; changed && trimmed.size() > 1;) {
    changed = false;
    if (trimmed.back().lower == "now" || trimmed.back().lower == "again") {
      trimmed.pop_back();
      changed = true;
    } else if (trimmed.size() > 2 && trimmed[trimmed.size() - 2].lower == "for" &&
               (trimmed.back().lower == "me" || trimmed.back().lower == "us")) {
      trimmed.resize(trimmed.size() - 2);
      changed = true;
    } else if (trimmed.size() > 2 && trimmed[trimmed.size() - 2].lower == "right" &&
               trimmed.back().lower == "now") {
      trimmed.resize(trimmed.size() - 2);
      changed = true;
    }
  }
  while (!trimmed.empty()) {
    PhraseMatch candidate = matcher_.Match(trimmed);
    if (candidate.known) return candidate;
    const std::string& first = trimmed.front().lower;
    if (trimmed.size() < 2 || !(first == "my" || first == "the" || first == "this" ||
                                first == "that" || first == "a" || first == "an")) {
      break;
    }
    trimmed.erase(trimmed.begin());
  }
  return match;
}

}  // namespace selfassess
