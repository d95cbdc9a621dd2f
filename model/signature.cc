#include "model/signature.h"

#include <functional>
#include <utility>

#include <fmt/format.h>

namespace selfassess {

Signature::Signature(Term term) : term_(std::move(term)) {
  SELFASSESS_CHECK(term_.IsGround() && term_.is_atomic_or_compound());
  key_ = term_.ToString();
}

Result<Signature> Signature::FromTerm(const Term& term) {
  if (!term.is_atomic_or_compound()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("'{}' is not an action: expected name or name(args)",
                                 term.ToString()));
  }
  if (!term.IsGround()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("'{}' has unbound variables: a signature names every "
                                 "argument, e.g. raise(arms)",
                                 term.ToString()));
  }
  return Signature(term);
}

Result<Signature> Signature::Parse(std::string_view text) {
  auto term = Term::Parse(text);
  if (!term) return std::unexpected(term.error());
  return FromTerm(*term);
}

Term ConditionSignature(const std::vector<Term>& conditions) {
  SELFASSESS_CHECK(!conditions.empty());
  if (conditions.size() == 1) return conditions.front();
  return Term::Compound("and", conditions);
}

std::size_t SignatureHash::operator()(const Signature& signature) const {
  return std::hash<std::string>()(signature.key());
}

}  // namespace selfassess
