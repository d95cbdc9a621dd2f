#include "dialogue/say.h"

#include <algorithm>

#include <fmt/format.h>

#include "model/action_script.h"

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

}  // namespace selfassess
