#include "dialogue/phrase_matcher.h"

#include <utility>

#include "dialogue/say.h"
#include "model/action_script.h"

namespace selfassess {
namespace {

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         c == '_' || c == '-';
}

bool IsVariableWord(const std::string& word) {
  if (word.size() < 2 || word[0] != '?') return false;
  for (std::size_t i = 1; i < word.size(); ++i) {
    if (!IsNameChar(word[i])) return false;
  }
  return true;
}

std::vector<std::string> TemplateWords(std::string_view say) {
  std::vector<std::string> words;
  std::string current;
  auto push = [&] {
    while (!current.empty() && (current.back() == '.' || current.back() == ',' ||
                                current.back() == '!' || current.back() == '?' ||
                                current.back() == ';' || current.back() == ':')) {
      current.pop_back();
    }
    if (!current.empty()) words.push_back(ToLower(current));
    current.clear();
  };
  for (char c : say) {
    if (static_cast<unsigned char>(c) <= 0x20) {
      push();
    } else {
      current.push_back(c);
    }
  }
  push();
  return words;
}

// A word that can stand as an argument: a constant or a number.
std::optional<Term> ArgumentOf(const std::string& word) {
  auto term = Term::Parse(word);
  if (!term) return std::nullopt;
  if (term->kind() != Term::Kind::kConstant && term->kind() != Term::Kind::kNumber) {
    return std::nullopt;
  }
  return *term;
}

// The script's term with the given bindings; unbound arguments stay variables.
Term BuildAction(const ActionScript& script, const Bindings& bindings) {
  std::vector<Term> args;
  args.reserve(script.args.size());
  for (const ArgumentSpec& arg : script.args) {
    args.push_back(Substitute(Term::Variable(arg.variable), bindings));
  }
  return Term::Compound(script.name, std::move(args));
}

Term UnknownConstant(const std::vector<Word>& words) {
  std::string name;
  for (const Word& word : words) {
    if (!name.empty()) name.push_back('_');
    for (char c : word.lower) name.push_back(IsNameChar(c) ? c : '_');
  }
  bool has_letter_or_digit = false;
  for (char c : name) has_letter_or_digit |= c != '_' && c != '-';
  if (!has_letter_or_digit) return Term::Constant("action");
  // A name starts with a letter (model/term.h's grammar).
  if (!((name[0] >= 'a' && name[0] <= 'z') || (name[0] >= 'A' && name[0] <= 'Z'))) {
    name = "action_" + name;
  }
  return Term::Constant(std::move(name));
}

bool IsArticle(const std::string& word) { return word == "the" || word == "a" || word == "an"; }

}  // namespace

void ToFirstPerson(std::vector<Word>& words) {
  for (Word& word : words) {
    const char* replacement = nullptr;
    if (word.lower == "your") replacement = "my";
    if (word.lower == "yourself") replacement = "myself";
    if (word.lower == "yours") replacement = "mine";
    if (word.lower == "you") replacement = "me";
    if (replacement != nullptr) {
      word.text = replacement;
      word.lower = replacement;
    }
  }
}

ActionPhraseMatcher::ActionPhraseMatcher(const ActionLibrary& library) : library_(library) {
  for (const ActionScript& script : library_.scripts()) {
    Template entry;
    entry.script = &script;
    entry.words = TemplateWords(script.say.empty() ? script.name : script.say);
    if (!entry.words.empty()) templates_.push_back(std::move(entry));
  }
}

std::optional<PhraseMatch> ActionPhraseMatcher::Known(const Term& action,
                                                      std::string phrase) const {
  if (!library_.Find(action)) return std::nullopt;
  return PhraseMatch{action, std::move(phrase), true};
}

std::optional<PhraseMatch> ActionPhraseMatcher::MatchTerm(const std::vector<Word>& words) const {
  bool written_term = false;
  for (const Word& word : words) written_term |= word.text.find('(') != std::string::npos;
  if (!written_term) return std::nullopt;
  for (bool lower : {false, true}) {
    auto term = Term::Parse(JoinWords(words, 0, words.size(), lower));
    if (!term || !term->is_atomic_or_compound()) continue;
    if (auto known = Known(*term, SayAction(library_, *term))) return known;
  }
  auto term = Term::Parse(JoinWords(words, 0, words.size(), false));
  if (term && term->is_atomic_or_compound()) {
    return PhraseMatch{*term, JoinWords(words, 0, words.size(), true), false};
  }
  return std::nullopt;
}

std::optional<PhraseMatch> ActionPhraseMatcher::MatchTemplates(
    const std::vector<Word>& words) const {
  const std::string phrase = JoinWords(words, 0, words.size(), true);
  for (const Template& entry : templates_) {
    if (entry.words.size() != words.size()) continue;
    // Arguments read in lower case first, then as written (for members such as Tyler).
    for (bool lower : {true, false}) {
      Bindings bindings;
      bool matched = true;
      for (std::size_t i = 0; i < words.size() && matched; ++i) {
        const std::string& expected = entry.words[i];
        if (!IsVariableWord(expected)) {
          matched = expected == words[i].lower;
          continue;
        }
        const std::string variable = expected.substr(1);
        if (variable == kActorVariable) {
          matched = words[i].lower == "myself";
          continue;
        }
        auto value = ArgumentOf(lower ? words[i].lower : words[i].text);
        if (!value) {
          matched = false;
          continue;
        }
        auto [it, inserted] = bindings.emplace(variable, *value);
        if (!inserted && it->second != *value) matched = false;
      }
      if (!matched) continue;
      if (auto known = Known(BuildAction(*entry.script, bindings), phrase)) return known;
    }
  }
  return std::nullopt;
}

std::optional<PhraseMatch> ActionPhraseMatcher::MatchByName(const std::vector<Word>& words) const {
  const std::string phrase = JoinWords(words, 0, words.size(), true);
  const std::size_t arity = words.size() - 1;
  for (bool lower : {true, false}) {
    const std::string name = lower ? words[0].lower : words[0].text;
    if (!library_.HasActionNamed(name)) continue;
    if (const ActionScript* script = library_.FindByName(name, arity)) {
      std::vector<Term> args;
      for (std::size_t i = 1; i < words.size(); ++i) {
        auto value = ArgumentOf(lower ? words[i].lower : words[i].text);
        if (!value) break;
        args.push_back(*value);
      }
      if (args.size() == arity) {
        if (auto known = Known(Term::Compound(script->name, std::move(args)), phrase)) {
          return known;
        }
      }
    }
    if (words.size() == 1) {
      // A bare name of a script that takes arguments: its head, raise(?part).
      for (const ActionScript& script : library_.scripts()) {
        if (script.name != name) continue;
        if (auto known = Known(script.Head(), phrase)) return known;
      }
    }
  }
  return std::nullopt;
}

PhraseMatch ActionPhraseMatcher::Match(const std::vector<Word>& words) const {
  if (words.empty()) return PhraseMatch{Term::Constant("nothing"), "", false};
  if (auto match = MatchTerm(words)) return *match;
  if (auto match = MatchTemplates(words)) return *match;
  if (auto match = MatchByName(words)) return *match;
  if (words.size() > 1 && IsArticle(words[0].lower)) {
    std::vector<Word> rest(words.begin() + 1, words.end());
    PhraseMatch match = Match(rest);
    if (match.known) return match;
  }
  return PhraseMatch{UnknownConstant(words), JoinWords(words, 0, words.size(), true), false};
}

}  // namespace selfassess
