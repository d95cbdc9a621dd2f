#include "dialogue/conversation.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "dialogue/description.h"
#include "dialogue/say.h"
#include "dialogue/words.h"
#include "model/number_format.h"

namespace selfassess {
namespace {

constexpr std::string_view kNothingRunning = "I am not doing anything right now.";
constexpr std::string_view kNotUnderstood = "Sorry, I did not understand that.";

std::string DoNotKnow(const Request& request) {
  return fmt::format("I do not know how to {}.", request.phrase);
}

}  // namespace

Conversation::Conversation(GoalManager& manager, SelfAssessment& assessment,
                           std::string speaker)
    : manager_(manager),
      assessment_(assessment),
      speaker_(std::move(speaker)),
      parser_(manager.library()) {}

std::string Conversation::Respond(std::string_view utterance) {
  try {
    last_request_ = parser_.Parse(utterance);
    return Answer(last_request_);
  } catch (const std::exception& error) {
    // No part of selfassess is expected to throw; say so rather than crash.
    return fmt::format("Sorry, something went wrong: {}.", error.what());
  } catch (...) {
    return "Sorry, something went wrong.";
  }
}

std::string Conversation::Answer(const Request& request) {
  // A known action named without an argument it needs ("raise") gets a question back
  // ("Should I raise my arms or my head?") whatever is asked of it; Compare asks for
  // either of its two actions itself.
  switch (request.kind) {
    case Request::Kind::kDescribe:
    case Request::Kind::kProbability:
    case Request::Kind::kDo:
    case Request::Kind::kDuration:
    case Request::Kind::kConfidence:
    case Request::Kind::kWeakestStep:
      if (auto ask = AskForMissingArgument(manager_.library(), request.action)) return *ask;
      break;
    default:
      break;
  }
  switch (request.kind) {
    case Request::Kind::kGreet: return Greet(request);
    case Request::Kind::kKnowHow: return KnowHow(request);
    case Request::Kind::kDescribe: return Describe(request);
    case Request::Kind::kProbability: return Probability(request);
    case Request::Kind::kDo: return Do(request);
    case Request::Kind::kSuspend: return Suspend();
    case Request::Kind::kResume: return Resume();
    case Request::Kind::kCancel: return Cancel();
    case Request::Kind::kStepOf: return StepOf(request);
    case Request::Kind::kDuration: return Duration(request);
    case Request::Kind::kConfidence: return Confidence(request);
    case Request::Kind::kWeakestStep: return WeakestStep(request);
    case Request::Kind::kCompare: return Compare(request);
    case Request::Kind::kUnknown: break;
  }
  return std::string(kNotUnderstood);
}

std::string Conversation::Greet(const Request& request) const {
  const std::string& robot = manager_.library().robot_name();
  if (request.name.empty() || robot.empty() || EqualsIgnoreCase(request.name, robot)) {
    return speaker_.empty() ? "Hello." : fmt::format("Hello {}.", speaker_);
  }
  return fmt::format("I am {}, not {}.", robot, request.name);
}

std::string Conversation::KnowHow(const Request& request) const {
  if (manager_.library().Find(request.action)) return "Yes.";
  return fmt::format("No, I do not know how to {}.", request.phrase);
}

std::string Conversation::Describe(const Request& request) const {
  auto description = DescribeHow(manager_.library(), request.action);
  if (!description) return DoNotKnow(request);
  return *description;
}

std::string Conversation::Probability(const Request& request) const {
  const ActionLibrary& library = manager_.library();
  if (!library.Find(request.action)) return DoNotKnow(request);
  auto estimate = assessment_.Assess(request.action);
  if (!estimate) {
    if (estimate.error().code == ErrorCode::kNotFound) return DoNotKnow(request);
    return fmt::format("I cannot assess that: {}.", estimate.error().message);
  }
  if (estimate->unmet_condition) {
    return fmt::format("I cannot {} now: {} does not hold, so the probability is 0.",
                       SayAction(library, request.action), *estimate->unmet_condition);
  }
  return fmt::format("The probability that I {} is {}.", SayAction(library, request.action),
                     FormatNumber(estimate->mean));
}

namespace {

// "between 8.1 and 11.9 seconds": the unit once when both ends share it.
std::string Between(double low_s, double high_s) {
  std::string low = FormatSeconds(low_s);
  std::string high = FormatSeconds(high_s);
  auto unit = [](const std::string& text) { return text.substr(text.find(' ') + 1); };
  auto number = [](const std::string& text) { return text.substr(0, text.find(' ')); };
  std::string low_unit = unit(low);
  std::string high_unit = unit(high);
  if (low_unit.rfind("second", 0) == 0 && high_unit.rfind("second", 0) == 0) {
    return fmt::format("between {} and {}", number(low), high);
  }
  if (low_unit == high_unit) return fmt::format("between {} and {}", number(low), high);
  return fmt::format("between {} and {}", low, high);
}

double QuantileOf(const DurationEstimate& estimate, double q, double otherwise) {
  for (const auto& [level, seconds] : estimate.quantiles) {
    if (std::fabs(level - q) < 1e-9) return seconds;
  }
  return otherwise;
}

}  // namespace

std::string Conversation::Duration(const Request& request) const {
  const ActionLibrary& library = manager_.library();
  if (!library.Find(request.action)) return DoNotKnow(request);
  auto estimate = assessment_.AssessDuration(request.action);
  if (!estimate) return fmt::format("I cannot estimate that: {}.", estimate.error().message);
  if (estimate->unmet_condition) {
    return fmt::format("I cannot {} now: {} does not hold.", SayAction(library, request.action),
                       *estimate->unmet_condition);
  }
  if (estimate->median_s <= 0.0 && estimate->quantiles.empty()) {
    return fmt::format("I have finished: nothing is left to {}.", SayAction(library, request.action));
  }
  const double low = QuantileOf(*estimate, 0.1, estimate->median_s);
  const double high = QuantileOf(*estimate, 0.9, estimate->median_s);
  return fmt::format("It will take me about {}, most likely {}.", FormatSeconds(estimate->median_s),
                     Between(low, high));
}

std::string Conversation::Confidence(const Request& request) const {
  const ActionLibrary& library = manager_.library();
  if (!library.Find(request.action)) return DoNotKnow(request);
  auto estimate = assessment_.Assess(request.action);
  if (!estimate) return fmt::format("I cannot assess that: {}.", estimate.error().message);
  std::string basis =
      estimate->n <= 0.0
          ? "but I have no experience of it yet"
          : fmt::format("from {} attempt{}", FormatNumber(estimate->n), estimate->n == 1.0 ? "" : "s");
  return fmt::format("I am {}% sure that the probability that I {} is between {} and {}: my "
                     "best estimate is {}, {}.",
                     FormatNumber(estimate->level * 100.0), SayAction(library, request.action),
                     FormatNumber(estimate->interval.lower), FormatNumber(estimate->interval.upper),
                     FormatNumber(estimate->mean), basis);
}

std::string Conversation::WeakestStep(const Request& request) const {
  const ActionLibrary& library = manager_.library();
  if (!library.Find(request.action)) return DoNotKnow(request);
  auto explanation = assessment_.Explain(request.action);
  if (!explanation) return fmt::format("I cannot assess that: {}.", explanation.error().message);
  if (!explanation->most_likely_to_fail) {
    return fmt::format("{} has no step that can fail.", Capitalize(request.phrase));
  }
  const StepRisk& weakest = *explanation->most_likely_to_fail;
  auto step = Term::Parse(weakest.step);
  std::string clause = step ? SayAction(library, *step) : weakest.step;
  std::string answer = fmt::format(
      "The step of {} most likely to fail is that I {}: about {}% of my attempts would fail "
      "there.",
      request.phrase, clause, FormatNumber(std::round(weakest.failure_share * 100.0)));
  if (explanation->best_improvement && explanation->best_improvement->step != weakest.step &&
      explanation->best_improvement->success_if_perfect > explanation->success) {
    auto best = Term::Parse(explanation->best_improvement->step);
    answer += fmt::format(" Improving how I {} would help most.",
                          best ? SayAction(library, *best) : explanation->best_improvement->step);
  }
  return answer;
}

std::string Conversation::Compare(const Request& request) const {
  const ActionLibrary& library = manager_.library();
  if (!library.Find(request.action)) return DoNotKnow(request);
  if (!library.Find(request.other_action)) {
    Request other = request;
    other.phrase = request.other_phrase;
    return DoNotKnow(other);
  }
  if (auto ask = AskForMissingArgument(library, request.action)) return *ask;
  if (auto ask = AskForMissingArgument(library, request.other_action)) return *ask;
  auto comparison = assessment_.Compare(request.action, request.other_action,
                                     request.by_duration ? CompareBy::kDuration : CompareBy::kSuccess);
  if (!comparison) return fmt::format("I cannot compare them: {}.", comparison.error().message);
  const Term& better = comparison->better == 0 ? request.action : request.other_action;
  const Term& worse = comparison->better == 0 ? request.other_action : request.action;
  const double better_value = comparison->better == 0 ? comparison->first_value : comparison->second_value;
  const double worse_value = comparison->better == 0 ? comparison->second_value : comparison->first_value;
  if (request.by_duration) {
    return fmt::format("It is faster if I {}: about {} against {} if I {}.",
                       SayAction(library, better), FormatSeconds(better_value),
                       FormatSeconds(worse_value), SayAction(library, worse));
  }
  return fmt::format("I am more likely to succeed if I {}: {} against {} if I {}.",
                     SayAction(library, better), FormatNumber(better_value),
                     FormatNumber(worse_value), SayAction(library, worse));
}

std::string Conversation::Do(const Request& request) {
  auto id = manager_.Submit(request.action);
  if (id) return "Okay.";
  if (id.error().code == ErrorCode::kNotFound) return DoNotKnow(request);
  return fmt::format("I cannot do that: {}.", id.error().message);
}

std::optional<Goal> Conversation::GoalToControl() const {
  if (auto current = manager_.CurrentGoal()) {
    if (auto goal = manager_.GetGoal(*current)) return goal;
  }
  std::vector<Goal> active = manager_.ActiveGoals();
  for (auto it = active.rbegin(); it != active.rend(); ++it) {
    if (it->status == GoalStatus::kPending) return *it;
  }
  return std::nullopt;
}

std::string Conversation::Suspend() {
  std::optional<Goal> goal = GoalToControl();
  if (!goal) return std::string(kNothingRunning);
  if (goal->status == GoalStatus::kSuspended && goal->suspended_by_request) {
    return fmt::format("I have already paused {}.", SayAction(manager_.library(), goal->action));
  }
  if (auto done = manager_.Suspend(goal->id); !done) {
    return fmt::format("I cannot pause: {}.", done.error().message);
  }
  return "Okay.";
}

std::string Conversation::Resume() {
  // The most recently started goal that is suspended; goals paused by request first
  // (a preempted goal resumes by itself when the higher one is done).
  std::optional<Goal> chosen;
  for (const Goal& goal : manager_.ActiveGoals()) {
    if (goal.status != GoalStatus::kSuspended) continue;
    auto key = [](const Goal& g) {
      return std::make_pair(g.suspended_by_request, g.started_s.value_or(g.submitted_s));
    };
    if (!chosen || key(goal) >= key(*chosen)) chosen = goal;
  }
  if (!chosen) return "There is nothing to resume.";
  if (auto done = manager_.Resume(chosen->id); !done) {
    return fmt::format("I cannot resume: {}.", done.error().message);
  }
  // A goal of higher priority that started during the pause keeps the robot
  // (GoalManager::Resume): say so rather than let "Okay." promise more.
  std::optional<Goal> resumed = manager_.GetGoal(chosen->id);
  std::optional<GoalId> current = manager_.CurrentGoal();
  if (resumed && resumed->status == GoalStatus::kSuspended && current &&
      *current != chosen->id) {
    if (std::optional<Goal> running = manager_.GetGoal(*current)) {
      const ActionLibrary& library = manager_.library();
      return fmt::format("Okay. I will continue to {} after I {}.",
                         SayAction(library, resumed->action),
                         SayAction(library, running->action));
    }
  }
  return "Okay.";
}

std::string Conversation::Cancel() {
  std::optional<Goal> goal = GoalToControl();
  if (!goal) return std::string(kNothingRunning);
  if (auto done = manager_.Cancel(goal->id); !done) {
    return fmt::format("I cannot stop: {}.", done.error().message);
  }
  return "Okay.";
}

std::string Conversation::StepClause(GoalId id, const StepInfo& step) const {
  const ActionLibrary& library = manager_.library();
  if (step.script != nullptr) return "I " + FillSay(step.script->say, step.arguments);
  if (step.action.is_string()) {
    // A control step: find it in its parent's script to put it in words.
    auto tree = manager_.TreeOf(id);
    if (tree && step.node >= 0 && static_cast<std::size_t>(step.node) < tree->size()) {
      const ExecutionNode& node = tree->node(step.node);
      if (node.parent != kNoNode) {
        const ExecutionNode& parent = tree->node(node.parent);
        std::vector<NodeId> siblings = tree->StepChildren(parent.id);
        auto it = std::find(siblings.begin(), siblings.end(), node.id);
        const auto index = static_cast<std::size_t>(it - siblings.begin());
        if (parent.script != nullptr && it != siblings.end() &&
            index < parent.script->steps.size()) {
          return DescribeStep(library, parent.script->steps[index], parent.arguments);
        }
      }
    }
    return "I " + step.action.name();
  }
  return "I " + TermWords(step.action);
}

std::string Conversation::StepOf(const Request& request) const {
  if (request.about_current_goal()) return StepOfCurrentGoal(request.location);
  std::optional<GoalId> id = manager_.FindGoal(request.action);
  if (!id) return fmt::format("I have not been asked to {}.", request.phrase);
  auto step = manager_.StepOf(request.location, *id);
  if (!step) return fmt::format("I cannot tell: {}.", step.error().message);
  const std::string location(ToString(request.location));
  if (step->has_value()) {
    return fmt::format("The {} step of {} is that {}.", location, request.phrase,
                       StepClause(*id, **step));
  }
  std::optional<Goal> goal = manager_.GetGoal(*id);
  const bool ended = goal && IsTerminal(goal->status);
  const std::string subject = Capitalize(request.phrase);
  switch (request.location) {
    case StepLocation::kCurrent:
      return ended ? fmt::format("{} has ended, so it has no current step.", subject)
                   : fmt::format("{} has no current step.", subject);
    case StepLocation::kPrevious:
      return ended ? fmt::format("{} has no previous step.", subject)
                   : fmt::format("{} has no previous step yet.", subject);
    case StepLocation::kNext:
      return ended ? fmt::format("{} has ended, so it has no next step.", subject)
                   : fmt::format("{} has no next step.", subject);
  }
  return std::string(kNotUnderstood);
}

std::string Conversation::StepOfCurrentGoal(StepLocation location) const {
  const ActionLibrary& library = manager_.library();
  std::optional<Goal> goal = GoalToControl();
  if (!goal) return std::string(kNothingRunning);
  const std::string doing = SayAction(library, goal->action);
  if (goal->status == GoalStatus::kPending) {
    if (location == StepLocation::kCurrent) return fmt::format("I am about to {}.", doing);
  }
  auto step = manager_.StepOf(location, goal->id);
  if (!step) return fmt::format("I cannot tell: {}.", step.error().message);
  if (location == StepLocation::kCurrent) {
    const std::string state = goal->status == GoalStatus::kSuspended ? "have paused" : "am doing";
    if (!step->has_value()) return fmt::format("I {} {}.", state, doing);
    return fmt::format("I {} {}: the current step is that {}.", state, doing,
                       StepClause(goal->id, **step));
  }
  Request about;
  about.kind = Request::Kind::kStepOf;
  about.location = location;
  about.action = goal->action;
  about.phrase = doing;
  if (step->has_value()) {
    return fmt::format("The {} step of {} is that {}.", ToString(location), doing,
                       StepClause(goal->id, **step));
  }
  return StepOf(about);
}

}  // namespace selfassess
