#include "model/term.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "model/text.h"

namespace selfassess {
namespace {

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

// Recursive-descent parser over one string; columns are 1-based.
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Result<Term> ParseAll() {
    SkipSpace();
    if (AtEnd()) return Fail("expected a term, found the end of the text");
    auto term = ParseTerm(0);
    if (!term) return term;
    SkipSpace();
    if (!AtEnd()) return Fail(fmt::format("unexpected '{}' after the term", Here()));
    return term;
  }

 private:
  static constexpr int kMaxNesting = 256;

  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  void SkipSpace() {
    while (!AtEnd() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  // The whole character at the position (never half of a UTF-8 one), shown as in an
  // excerpt. REQUIRES: !AtEnd().
  std::string Here() const { return Excerpt(CharacterAt(text_, pos_)); }
  // "column C: what in 'text'"; a long text is shown as an excerpt of its start.
  std::unexpected<Error> Fail(std::string what) const {
    return MakeError(ErrorCode::kParse,
                     fmt::format("column {}: {} in '{}'", pos_ + 1, what, Excerpt(text_)));
  }

  std::string ParseName() {
    std::size_t start = pos_;
    while (!AtEnd() && IsNameChar(text_[pos_])) ++pos_;
    return std::string(text_.substr(start, pos_ - start));
  }

  Result<Term> ParseTerm(int depth) {
    if (depth > kMaxNesting) return Fail("terms nested too deeply");
    SkipSpace();
    if (AtEnd()) return Fail("expected a term, found the end of the text");
    char c = Peek();
    if (c == '?') {
      ++pos_;
      if (AtEnd() || !IsNameStart(Peek())) return Fail("expected a variable name after '?'");
      return Term::Variable(ParseName());
    }
    if (c == '"') return ParseString();
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      return ParseNumber();
    }
    if (!IsNameStart(c)) return Fail(fmt::format("unexpected '{}', expected a term", Here()));
    std::string name = ParseName();
    SkipSpace();
    if (Peek() != '(') return Term::Constant(std::move(name));
    ++pos_;
    std::vector<Term> args;
    SkipSpace();
    if (Peek() == ')') {
      ++pos_;
      return Term::Compound(std::move(name), {});
    }
    while (true) {
      auto arg = ParseTerm(depth + 1);
      if (!arg) return arg;
      args.push_back(std::move(*arg));
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() == ')') {
        ++pos_;
        break;
      }
      if (AtEnd()) return Fail("expected ')' or ',', found the end of the text");
      return Fail(fmt::format("expected ')' or ',', found '{}'", Here()));
    }
    return Term::Compound(std::move(name), std::move(args));
  }

  Result<Term> ParseString() {
    ++pos_;  // opening quote
    std::string value;
    while (!AtEnd() && Peek() != '"') {
      char c = text_[pos_++];
      if (c == '\\') {
        if (AtEnd()) break;
        char escaped = text_[pos_++];
        switch (escaped) {
          case 'n': value.push_back('\n'); break;
          case 't': value.push_back('\t'); break;
          case '"':
          case '\\': value.push_back(escaped); break;
          default: --pos_; return Fail(fmt::format("unknown escape '\\{}'", escaped));
        }
      } else {
        value.push_back(c);
      }
    }
    if (AtEnd()) return Fail("unterminated string, expected '\"'");
    ++pos_;  // closing quote
    return Term::String(std::move(value));
  }

  Result<Term> ParseNumber() {
    std::size_t start = pos_;
    if (Peek() == '-' || Peek() == '+') ++pos_;
    while (!AtEnd() && (std::isalnum(static_cast<unsigned char>(Peek())) || Peek() == '.' ||
                        ((Peek() == '-' || Peek() == '+') &&
                         (text_[pos_ - 1] == 'e' || text_[pos_ - 1] == 'E')))) {
      ++pos_;
    }
    std::string_view token = text_.substr(start, pos_ - start);
    std::string_view digits = token;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    double value = 0.0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(value)) {
      pos_ = start;
      return Fail(fmt::format("'{}' is not a finite number", token));
    }
    return Term::Number(value);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

void AppendQuoted(const std::string& value, std::string& out) {
  out.push_back('"');
  for (char c : value) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default: out.push_back(c);
    }
  }
  out.push_back('"');
}

void AppendTerm(const Term& term, std::string& out) {
  switch (term.kind()) {
    case Term::Kind::kVariable:
      out.push_back('?');
      out += term.name();
      return;
    case Term::Kind::kString:
      AppendQuoted(term.name(), out);
      return;
    case Term::Kind::kNumber:
    case Term::Kind::kConstant:
      out += term.name();
      return;
    case Term::Kind::kCompound:
      out += term.name();
      out.push_back('(');
      for (std::size_t i = 0; i < term.args().size(); ++i) {
        if (i > 0) out.push_back(',');
        AppendTerm(term.args()[i], out);
      }
      out.push_back(')');
      return;
  }
}

bool OccursIn(const std::string& variable, const Term& term, const Bindings& bindings) {
  const Term& resolved = Resolve(term, bindings);
  if (resolved.is_variable()) return resolved.name() == variable;
  for (const Term& arg : resolved.args()) {
    if (OccursIn(variable, arg, bindings)) return true;
  }
  return false;
}

bool UnifyInPlace(const Term& a, const Term& b, Bindings& bindings) {
  const Term& x = Resolve(a, bindings);
  const Term& y = Resolve(b, bindings);
  if (x.is_variable() && y.is_variable() && x.name() == y.name()) return true;
  if (x.is_variable()) {
    if (OccursIn(x.name(), y, bindings)) return false;
    bindings[x.name()] = y;
    return true;
  }
  if (y.is_variable()) {
    if (OccursIn(y.name(), x, bindings)) return false;
    bindings[y.name()] = x;
    return true;
  }
  if (x.kind() != y.kind() || x.name() != y.name() || x.arity() != y.arity()) return false;
  if (x.is_number()) return x.number() == y.number();
  for (std::size_t i = 0; i < x.arity(); ++i) {
    if (!UnifyInPlace(x.args()[i], y.args()[i], bindings)) return false;
  }
  return true;
}

}  // namespace

Term::Term() : kind_(Kind::kConstant), name_("nil") {}

Term Term::Named(Kind kind, std::string name) {
  Term term;
  term.kind_ = kind;
  term.name_ = std::move(name);
  return term;
}

Term Term::Constant(std::string name) { return Named(Kind::kConstant, std::move(name)); }

Term Term::Variable(std::string name) { return Named(Kind::kVariable, std::move(name)); }

Term Term::Number(double value) {
  Term term;
  term.kind_ = Kind::kNumber;
  term.number_ = value == 0.0 ? 0.0 : value;  // one zero: -0 prints and compares as 0
  term.name_ = fmt::format("{}", term.number_);
  return term;
}

Term Term::String(std::string value) { return Named(Kind::kString, std::move(value)); }

Term Term::Compound(std::string functor, std::vector<Term> args) {
  if (args.empty()) return Constant(std::move(functor));
  Term term;
  term.kind_ = Kind::kCompound;
  term.name_ = std::move(functor);
  term.args_ = std::move(args);
  return term;
}

Result<Term> Term::Parse(std::string_view text) { return Parser(text).ParseAll(); }

bool Term::IsGround() const {
  if (kind_ == Kind::kVariable) return false;
  for (const Term& arg : args_) {
    if (!arg.IsGround()) return false;
  }
  return true;
}

std::string Term::ToString() const {
  std::string out;
  AppendTerm(*this, out);
  return out;
}

std::size_t Term::Hash() const {
  std::size_t seed = std::hash<std::string>()(name_) ^ (static_cast<std::size_t>(kind_) << 1);
  for (const Term& arg : args_) {
    seed ^= arg.Hash() + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
  }
  return seed;
}

bool operator==(const Term& a, const Term& b) {
  if (a.kind_ != b.kind_) return false;
  if (a.kind_ == Term::Kind::kNumber) return a.number_ == b.number_;
  return a.name_ == b.name_ && a.args_ == b.args_;
}

std::strong_ordering operator<=>(const Term& a, const Term& b) {
  if (a.kind_ != b.kind_) return a.kind_ <=> b.kind_;
  if (a.kind_ == Term::Kind::kNumber) {
    if (a.number_ < b.number_) return std::strong_ordering::less;
    if (a.number_ > b.number_) return std::strong_ordering::greater;
    return std::strong_ordering::equal;
  }
  if (auto order = a.name_ <=> b.name_; order != 0) return order;
  if (auto order = a.args_.size() <=> b.args_.size(); order != 0) return order;
  for (std::size_t i = 0; i < a.args_.size(); ++i) {
    if (auto order = a.args_[i] <=> b.args_[i]; order != 0) return order;
  }
  return std::strong_ordering::equal;
}

const Term& Resolve(const Term& term, const Bindings& bindings) {
  const Term* current = &term;
  while (current->is_variable()) {
    auto it = bindings.find(current->name());
    if (it == bindings.end()) break;
    current = &it->second;
  }
  return *current;
}

bool Unify(const Term& a, const Term& b, Bindings& bindings) {
  Bindings trial = bindings;
  if (!UnifyInPlace(a, b, trial)) return false;
  bindings = std::move(trial);
  return true;
}

Term Substitute(const Term& term, const Bindings& bindings) {
  const Term& resolved = Resolve(term, bindings);
  if (resolved.kind() != Term::Kind::kCompound) return resolved;
  std::vector<Term> args;
  args.reserve(resolved.arity());
  for (const Term& arg : resolved.args()) args.push_back(Substitute(arg, bindings));
  return Term::Compound(resolved.name(), std::move(args));
}

void CollectVariables(const Term& term, std::vector<std::string>& names) {
  if (term.is_variable()) {
    for (const std::string& name : names) {
      if (name == term.name()) return;
    }
    names.push_back(term.name());
    return;
  }
  for (const Term& arg : term.args()) CollectVariables(arg, names);
}

Term RenameVariables(const Term& term, std::string_view suffix) {
  if (term.is_variable()) return Term::Variable(term.name() + std::string(suffix));
  if (term.kind() != Term::Kind::kCompound) return term;
  std::vector<Term> args;
  args.reserve(term.arity());
  for (const Term& arg : term.args()) args.push_back(RenameVariables(arg, suffix));
  return Term::Compound(term.name(), std::move(args));
}

Result<std::vector<Term>> ParseTerms(const std::vector<std::string>& texts) {
  std::vector<Term> terms;
  terms.reserve(texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    auto term = Term::Parse(texts[i]);
    if (!term) return std::unexpected(term.error().WithContext(fmt::format("item {}", i + 1)));
    terms.push_back(std::move(*term));
  }
  return terms;
}

std::string JoinTerms(const std::vector<Term>& terms, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (i > 0) out += separator;
    out += terms[i].ToString();
  }
  return out;
}

}  // namespace selfassess
