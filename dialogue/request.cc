#include "dialogue/request.h"

#include <array>
#include <utility>

#include <fmt/format.h>

namespace selfassess {
namespace {

constexpr std::array<std::pair<Request::Kind, std::string_view>, 14> kKindNames = {{
    {Request::Kind::kGreet, "greet"},
    {Request::Kind::kKnowHow, "knowHow"},
    {Request::Kind::kDescribe, "describe"},
    {Request::Kind::kProbability, "probabilityOf"},
    {Request::Kind::kDo, "do"},
    {Request::Kind::kSuspend, "suspend"},
    {Request::Kind::kResume, "resume"},
    {Request::Kind::kCancel, "cancel"},
    {Request::Kind::kStepOf, "stepOf"},
    {Request::Kind::kDuration, "durationOf"},
    {Request::Kind::kConfidence, "confidenceIn"},
    {Request::Kind::kWeakestStep, "weakestStepOf"},
    {Request::Kind::kCompare, "compare"},
    {Request::Kind::kUnknown, "unknown"},
}};

}  // namespace

std::string_view ToString(Request::Kind kind) {
  for (const auto& [value, name] : kKindNames) {
    if (value == kind) return name;
  }
  return "unknown";
}

Result<Request::Kind> ParseRequestKind(std::string_view text) {
  for (const auto& [value, name] : kKindNames) {
    if (name == text) return value;
  }
  return MakeError(ErrorCode::kParse, fmt::format("unknown request kind '{}'", text));
}

std::string ToString(const Request& request) {
  const std::string action = request.action.ToString();
  switch (request.kind) {
    case Request::Kind::kGreet:
      return request.name.empty() ? "greet" : fmt::format("greet({})", request.name);
    case Request::Kind::kKnowHow:
      return fmt::format("knowHow({})", action);
    case Request::Kind::kDescribe:
      return fmt::format("describe(how({}))", action);
    case Request::Kind::kProbability:
      return fmt::format("probabilityOf({})", action);
    case Request::Kind::kDo:
      return fmt::format("do({})", action);
    case Request::Kind::kSuspend:
    case Request::Kind::kResume:
    case Request::Kind::kCancel:
    case Request::Kind::kUnknown:
      return std::string(ToString(request.kind));
    case Request::Kind::kStepOf:
      return fmt::format("stepOf({},{})", ToString(request.location),
                         request.about_current_goal() ? "?goal" : action);
    case Request::Kind::kDuration:
      return fmt::format("durationOf({})", action);
    case Request::Kind::kConfidence:
      return fmt::format("confidenceIn({})", action);
    case Request::Kind::kWeakestStep:
      return fmt::format("weakestStepOf({})", action);
    case Request::Kind::kCompare:
      return fmt::format("compare({},{},{})", request.by_duration ? "duration" : "success",
                         action, request.other_action.ToString());
  }
  return "unknown";
}

}  // namespace selfassess
