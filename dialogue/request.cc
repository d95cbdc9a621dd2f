#include "dialogue/request.h"

#include <fmt/format.h>

#include "model/enum_names.h"

namespace selfassess {
namespace {

constexpr EnumNames<Request::Kind, 14> kKindNames{
    "request kind",
    "greet|knowHow|describe|probabilityOf|do|suspend|resume|cancel|stepOf|durationOf|"
    "confidenceIn|weakestStepOf|compare|unknown"};
}  // namespace

std::string_view ToString(Request::Kind kind) { return kKindNames.Name(kind); }

Result<Request::Kind> ParseRequestKind(std::string_view text) { return kKindNames.Parse(text); }

std::string ToString(const Request& request) {
  const std::string action = request.action.ToString();
  switch (request.kind) {
    case Request::Kind::kGreet:
      return request.name.empty() ? "greet" : fmt::format("greet({})", request.name);
    case Request::Kind::kDescribe:
      return fmt::format("describe(how({}))", action);
    case Request::Kind::kSuspend:
    case Request::Kind::kResume:
    case Request::Kind::kCancel:
    case Request::Kind::kUnknown:
      return std::string(ToString(request.kind));
    case Request::Kind::kStepOf:
      return fmt::format("stepOf({},{})", ToString(request.location),
                         request.about_current_goal() ? "?goal" : action);
    case Request::Kind::kCompare:
      return fmt::format("compare({},{},{})", request.by_duration ? "duration" : "success",
                         action, request.other_action.ToString());
    default:
      // knowHow(dance), probabilityOf(dance), do(dance), durationOf(dance), ...: the
      // kind's name applied to the action.
      return fmt::format("{}({})", ToString(request.kind), action);
  }
}

}  // namespace selfassess
