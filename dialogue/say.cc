#include "dialogue/say.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "model/action_script.h"
#include "model/number_format.h"

namespace selfassess {
namespace {

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         c == '_' || c == '-';
}

std::string Underscores(std::string text) {
  std::replace(text.begin(), text.end(), '_', ' ');
  return text;
}

std::string JoinList(const std::vector<std::string>& clauses, std::string_view lead,
                     std::string_view conjunction) {
  if (clauses.empty()) return "";
  if (clauses.size() == 1) return clauses.front();
  if (clauses.size() == 2) {
    return fmt::format("{}{} {} {}", lead, clauses[0], conjunction, clauses[1]);
  }
  std::string out(lead);
  for (std::size_t i = 0; i + 1 < clauses.size(); ++i) out += clauses[i] + ", ";
  return fmt::format("{}{} {}", out, conjunction, clauses.back());
}

}  // namespace

std::string TermWords(const Term& term) {
  switch (term.kind()) {
    case Term::Kind::kConstant:
    case Term::Kind::kVariable:
      return Underscores(term.name());
    case Term::Kind::kNumber:
      return term.ToString();
    case Term::Kind::kString:
      return term.name();
    case Term::Kind::kCompound: {
      std::string out = Underscores(term.name());
      for (const Term& arg : term.args()) out += " " + TermWords(arg);
      return out;
    }
  }
  return term.ToString();
}

std::string FillSay(std::string_view say_template, const Bindings& bindings) {
  std::string out;
  std::size_t i = 0;
  while (i < say_template.size()) {
    const char c = say_template[i];
    if (c != '?' || i + 1 >= say_template.size() || !IsNameChar(say_template[i + 1])) {
      out.push_back(c);
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < say_template.size() && IsNameChar(say_template[end])) ++end;
    std::string name(say_template.substr(i + 1, end - i - 1));
    const Term value = Substitute(Term::Variable(name), bindings);
    const bool is_self = value.kind() == Term::Kind::kConstant && value.name() == kSelfConstant;
    if (name == kActorVariable && (value.is_variable() || is_self)) {
      out += "myself";
    } else {
      out += TermWords(value);
    }
    i = end;
  }
  return out;
}

std::string SayAction(const ActionLibrary& library, const Term& action) {
  if (auto match = library.Find(action)) return FillSay(match->script->say, match->bindings);
  return TermWords(action);
}

std::string JoinClauses(const std::vector<std::string>& clauses) {
  return JoinList(clauses, "", "and");
}

std::string JoinAlternatives(const std::vector<std::string>& clauses) {
  return JoinList(clauses, "either ", "or");
}

std::string JoinChoices(const std::vector<std::string>& clauses) {
  return JoinList(clauses, "", "or");
}

std::optional<std::string> AskForMissingArgument(const ActionLibrary& library,
                                                 const Term& action) {
  if (action.IsGround()) return std::nullopt;
  auto match = library.Find(action);
  if (!match) return std::nullopt;
  const ActionScript& script = *match->script;
  const ArgumentSpec* missing = nullptr;
  for (const ArgumentSpec& arg : script.args) {
    if (!Substitute(Term::Variable(arg.variable), match->bindings).IsGround()) {
      missing = &arg;
      break;
    }
  }
  if (missing == nullptr) return std::nullopt;
  // Where the template first names the argument's variable: "raise my |?part".
  const std::string reference = "?" + missing->variable;
  auto find_reference = [&](const std::string& say) {
    std::size_t at = std::string::npos;
    for (std::size_t from = 0; (at = say.find(reference, from)) != std::string::npos;
         from = at + 1) {
      const std::size_t end = at + reference.size();
      if (end >= say.size() || !IsNameChar(say[end])) break;
    }
    return at;
  };
  std::string say = script.say;
  std::size_t at = find_reference(say);
  if (at == std::string::npos) {
    // The template does not say the argument: the words of the term instead.
    say = Underscores(script.name);
    for (const ArgumentSpec& arg : script.args) say += " ?" + arg.variable;
    at = find_reference(say);
  }
  // The words before it are said once; a trailing determiner goes with each value.
  std::vector<std::string> before;
  {
    std::string word;
    for (char c : say.substr(0, at)) {
      if (c == ' ') {
        if (!word.empty()) before.push_back(std::move(word));
        word.clear();
      } else {
        word.push_back(c);
      }
    }
    if (!word.empty()) before.push_back(std::move(word));
  }
  std::string rest_template = say.substr(at);
  static constexpr std::string_view kDeterminers[] = {"my", "the", "a", "an", "your"};
  while (!before.empty() && std::find(std::begin(kDeterminers), std::end(kDeterminers),
                                      before.back()) != std::end(kDeterminers)) {
    rest_template = before.back() + " " + rest_template;
    before.pop_back();
  }
  std::string lead_template;
  for (const std::string& word : before)
    lead_template += (lead_template.empty() ? "" : " ") + word;
  const std::string lead = FillSay(lead_template, match->bindings);

  auto members = library.types().find(missing->type);
  if (members == library.types().end() || members->second.empty()) {
    const std::string which =
        fmt::format("I need to know which {} you mean.", Underscores(missing->variable));
    if (lead.empty()) return which;
    return fmt::format("To {}, {}", lead, which);
  }
  std::vector<std::string> choices;
  for (const Term& value : members->second) {
    Bindings bindings = match->bindings;
    bindings.insert_or_assign(missing->variable, value);
    choices.push_back(FillSay(rest_template, bindings));
  }
  return fmt::format("Should I {}{}{}?", lead, lead.empty() ? "" : " ",
                     JoinChoices(choices));
}

std::string FormatSeconds(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "an unknown time";
  auto round_to = [](double value, double step) { return std::round(value / step) * step; };
  if (seconds >= 120.0) {
    double minutes = seconds / 60.0;
    return fmt::format("{} minutes", FormatNumber(round_to(minutes, minutes < 10 ? 0.1 : 1.0)));
  }
  double shown = seconds < 1.0 ? std::round(seconds * 100.0) / 100.0
                               : round_to(seconds, seconds < 100.0 ? 0.1 : 1.0);
  return fmt::format("{} second{}", FormatNumber(shown), shown == 1.0 ? "" : "s");
}


}  // namespace selfassess
