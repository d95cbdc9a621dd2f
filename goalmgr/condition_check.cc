#include "goalmgr/condition_check.h"

#include "model/enum_names.h"

namespace selfassess {
constexpr EnumNames<ConditionCheck, 4> kCheckNames{"condition check",
                                                   "pre|operating|post|if"};

std::string_view ToString(ConditionCheck check) { return kCheckNames.Name(check); }

Justification::Reason FailureReason(ConditionCheck check) {
  switch (check) {
    case ConditionCheck::kPre:
      return Justification::Reason::kPreconditionFailed;
    case ConditionCheck::kOperating:
      return Justification::Reason::kOperatingConditionFailed;
    case ConditionCheck::kPost:
      return Justification::Reason::kPostconditionFailed;
    case ConditionCheck::kIf:
      return Justification::Reason::kConditionFalse;
  }
  return Justification::Reason::kPostconditionFailed;
}

}  // namespace selfassess
