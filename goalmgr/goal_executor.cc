#include "goalmgr/goal_executor.h"

#include <memory>
#include <utility>

#include <fmt/format.h>


namespace selfassess {
namespace {

Outcome OutcomeOf(ActionStatus status) {
  switch (status) {
    case ActionStatus::kSucceeded: return Outcome::kSuccess;
    case ActionStatus::kCanceled: return Outcome::kCanceled;
    default: return Outcome::kFailure;
  }
}

}  // namespace

GoalExecutor::GoalExecutor(Goal& goal, const Selection& selection,
                           ExecutorEnvironment& environment)
    : goal_(goal), env_(environment) {
  ExecutionNode root;
  root.kind = ExecutionNode::Kind::kAction;
  root.action = selection.action;
  root.script = selection.match.script;
  root.arguments = selection.match.bindings;
  NodeId id = tree_.Add(std::move(root), kNoNode);
  NotifyNode(id);
  const ActionScript* script = tree_.node(id).script;
  if (script != nullptr && !script->primitive) AddStepNodes(id, script->steps);
}

void GoalExecutor::AddStepNodes(NodeId parent, const std::vector<Step>& steps) {
  const Bindings bindings = tree_.node(parent).arguments;
  for (const Step& step : steps) {
    ExecutionNode child;
    if (step.kind == Step::Kind::kAction) {
      child.kind = ExecutionNode::Kind::kAction;
      child.action = Substitute(step.action, bindings);
      if (auto match = env_.library->Find(child.action)) {
        child.script = match->script;
        child.arguments = match->bindings;
      }
    } else {
      child.kind = ExecutionNode::Kind::kControl;
      child.action = Term::String(step.ToString());
      child.step = &step;
      child.arguments = bindings;
      switch (step.kind) {
        case Step::Kind::kRetry: child.label = fmt::format("retry {}", step.attempts); break;
        case Step::Kind::kRepeat: child.label = fmt::format("repeat {}", step.times); break;
        case Step::Kind::kChoose:
          child.label = fmt::format("choose by {}", ToString(step.by));
          break;
        default: child.label = std::string(ToString(step.kind)); break;
      }
    }
    NotifyNode(tree_.Add(std::move(child), parent));
  }
}

void GoalExecutor::Advance(std::unique_lock<std::mutex>& lock) {
  SELFASSESS_CHECK(!finished_);
  if (!started_) {
    started_ = true;
    goal_.started_s = env_.clock->NowS();
    NotifyGoal();
  }
  if (cancel_requested_) {
    AdvanceCanceled();
    return;
  }
  if (tree_.node(tree_.root()).status == ActionStatus::kPending ||
      tree_.node(tree_.root()).status == ActionStatus::kPaused) {
    Start(tree_.root(), lock);
    return;
  }
  if (frames_.empty()) return;  // nothing left: the goal has ended
  if (!WatchOperatingConditions()) return;
  Frame& top = frames_.back();
  // A control step is never innermost between events: its next group starts as the
  // last ends.
  SELFASSESS_CHECK(top.kind != Frame::Kind::kControl);
  if (top.next < top.steps.size()) {
    NodeId child = top.steps[top.next++];
    Start(child, lock);
  } else if (top.kind == Frame::Kind::kScript) {
    CompleteScript();
  } else {
    CompleteGroup();
  }
}

void GoalExecutor::AdvanceCanceled() {
  if (frames_.empty()) {
    ExecutionNode& root = tree_.node(tree_.root());
    if (!IsTerminal(root.status)) {
      Finish(root.id, ActionStatus::kCanceled,
             Because(Justification::Reason::kCanceled, "it was canceled before it started"));
    }
    return;
  }
  // Canceling the next step (or the innermost node) ends every frame through the
  // usual propagation: each enclosing node ends canceled.
  Frame& top = frames_.back();
  NodeId next = top.next < top.steps.size() ? top.steps[top.next] : kNoNode;
  if (next != kNoNode) {
    ++top.next;
    Finish(next, ActionStatus::kCanceled,
           Because(Justification::Reason::kCanceled, "it was canceled before it started"));
  } else {
    NodeId node = top.node;
    frames_.pop_back();
    Finish(node, ActionStatus::kCanceled,
           Because(Justification::Reason::kCanceled, "it was canceled"));
  }
}

void GoalExecutor::Start(NodeId id, std::unique_lock<std::mutex>& lock) {
  {
    ExecutionNode& node = tree_.node(id);
    if (paused_node_ == id) paused_node_.reset();
    node.context = env_.robot->CurrentContext();
    node.start_s = env_.clock->NowS();
    node.status = ActionStatus::kCheckingPreconditions;
  }
  NotifyNode(id);
  if (tree_.node(id).kind == ExecutionNode::Kind::kControl) {
    StartControl(id);
    return;
  }
  // No reference to the node is kept from here on: the condition checks add nodes,
  // which may move the tree's storage.
  const ActionScript* script = tree_.node(id).script;
  if (script == nullptr) {
    Finish(id, ActionStatus::kFailed,
           Because(Justification::Reason::kUnsupported,
                   fmt::format("no script of the library runs {}",
                               tree_.node(id).action.ToString())));
    return;
  }
  Predict(id);
  if (auto failing = CheckConditions(id, ConditionCheck::kPre, script->pre)) {
    Finish(id, ActionStatus::kFailed,
           Because(Justification::Reason::kPreconditionFailed,
                   fmt::format("the pre-condition {} did not hold", failing->ToString()),
                   *failing));
    return;
  }
  if (auto failing = CheckConditions(id, ConditionCheck::kOperating, script->operating)) {
    Finish(id, ActionStatus::kFailed,
           Because(Justification::Reason::kOperatingConditionFailed,
                   fmt::format("the operating condition {} did not hold", failing->ToString()),
                   *failing));
    return;
  }
  if (script->primitive) {
    RunPrimitive(id, lock);
    return;
  }
  if (tree_.StepChildren(id).empty())
    AddStepNodes(id, script->steps);  // the root's exist
  tree_.node(id).status = ActionStatus::kRunning;
  tree_.node(id).ran = true;
  NotifyNode(id);
  PushStepsFrame(Frame::Kind::kScript, id);
}

void GoalExecutor::PushStepsFrame(Frame::Kind kind, NodeId node, std::string why) {
  Frame frame;
  frame.kind = kind;
  frame.node = node;
  frame.steps = tree_.StepChildren(node);
  frame.why = std::move(why);
  frames_.push_back(std::move(frame));
}

void GoalExecutor::RunPrimitive(NodeId id, std::unique_lock<std::mutex>& lock) {
  auto signature = Signature::FromTerm(tree_.node(id).action);
  if (!signature || !env_.robot->CanExecute(*signature)) {
    Finish(id, ActionStatus::kFailed,
           Because(Justification::Reason::kPrimitiveFailed,
                   fmt::format("the robot cannot {}", tree_.node(id).action.ToString())));
    return;
  }
  tree_.node(id).status = ActionStatus::kRunning;
  tree_.node(id).ran = true;
  NotifyNode(id);
  in_primitive_ = true;
  std::stop_token stop = stop_.get_token();
  lock.unlock();
  PrimitiveResult result = env_.robot->Execute(*signature, stop);
  lock.lock();
  in_primitive_ = false;

  const ExecutionNode& node = tree_.node(id);
  switch (result.outcome) {
    case Outcome::kSuccess: {
      if (auto applied = env_.beliefs->Apply(node.script->post, node.arguments); !applied) {
        Finish(id, ActionStatus::kFailed,
               Because(Justification::Reason::kPostconditionFailed,
                       "its post-conditions could not be applied: " + applied.error().message));
        return;
      }
      Finish(id, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded, "the robot completed it"));
      return;
    }
    case Outcome::kCanceled:
      Finish(id, ActionStatus::kCanceled,
             Because(Justification::Reason::kCanceled, "it was canceled while it ran"));
      return;
    case Outcome::kFailure:
    case Outcome::kTimeout:
      Finish(id, ActionStatus::kFailed,
             Because(Justification::Reason::kPrimitiveFailed,
                     result.justification.empty() ? "the robot reported a failure"
                                                  : result.justification));
      return;
  }
}

void GoalExecutor::CompleteScript() {
  const NodeId id = frames_.back().node;
  frames_.pop_back();
  const ActionScript& script = *tree_.node(id).script;
  const Bindings arguments = tree_.node(id).arguments;
  if (auto valid = env_.beliefs->CheckEffects(script.post, arguments); !valid) {
    Finish(id, ActionStatus::kFailed,
           Because(Justification::Reason::kPostconditionFailed,
                   "its post-conditions could not be applied: " + valid.error().message));
    return;
  }
  // Post-conditions take effect in order (DESIGN.md section 4): not(P) retracts every
  // fact matching P, and a later one may assert again part of what an earlier one
  // retracted (not(looking(?any)), looking(left)). So each one is checked right after
  // it is applied, against the state it was meant to produce; every one is applied, and
  // the first that did not hold fails the script.
  Result<std::optional<Term>> failing = std::optional<Term>();
  for (const Term& post : script.post) {
    if (auto applied = env_.beliefs->Apply({post}, arguments); !applied) {
      Finish(id, ActionStatus::kFailed,
             Because(
                 Justification::Reason::kPostconditionFailed,
                 "its post-conditions could not be applied: " + applied.error().message));
      return;
    }
    if (!failing || failing->has_value()) continue;  // the first failure is kept
    failing = env_.beliefs->FirstFailing({post}, arguments);
  }
  if (!script.post.empty()) {
    if (auto failed = SettleCheck(AddCheck(id, ConditionCheck::kPost, script.post),
                                  ConditionCheck::kPost, failing)) {
      Finish(
          id, ActionStatus::kFailed,
          Because(Justification::Reason::kPostconditionFailed,
                  fmt::format("the post-condition {} did not hold", failed->ToString()),
                  *failed));
      return;
    }
  }
  Finish(id, ActionStatus::kSucceeded,
         Because(Justification::Reason::kSucceeded, "every step succeeded"));
}

void GoalExecutor::CompleteGroup() {
  Frame frame = std::move(frames_.back());
  frames_.pop_back();
  Finish(frame.node, ActionStatus::kSucceeded,
         Because(Justification::Reason::kSucceeded,
                 frame.why.empty() ? "every step succeeded"
                                   : frame.why + " and every step succeeded"));
}

void GoalExecutor::Finish(NodeId id, ActionStatus status, Justification justification) {
  ExecutionNode& node = tree_.node(id);
  node.status = status;
  node.justification = std::move(justification);
  node.end_s = env_.clock->NowS();
  if (paused_node_ == id) paused_node_.reset();
  if (status == ActionStatus::kFailed) ApplyFailurePostConditions(id);
  // An execution is recorded when the action was attempted: not when its pre- or
  // operating conditions stopped it from starting, nor when it never ran.
  const bool attempted = node.kind == ExecutionNode::Kind::kAction && node.ran;
  if (attempted) Record(id, OutcomeOf(status));
  NotifyNode(id);
  if (id == tree_.root()) {
    EndGoal();
    return;
  }
  if (frames_.empty() || tree_.node(id).parent != frames_.back().node) return;
  const Frame& top = frames_.back();
  if (top.kind == Frame::Kind::kControl) {
    std::shared_ptr<ControlRunner> runner = top.runner;  // alive while it ends its frame
    runner->GroupEnded(*this, top.node, id);
  } else if (status != ActionStatus::kSucceeded) {
    PropagateFailure(id);
  } else if (top.kind == Frame::Kind::kGroup && top.next >= top.steps.size()) {
    // A group ends with its last step, so that what follows (the next attempt or run,
    // or the step after the control step) is the next thing to start.
    CompleteGroup();
  }
}

void GoalExecutor::SkipRemaining(const Frame& frame, const std::string& text) {
  for (std::size_t i = frame.next; i < frame.steps.size(); ++i) {
    ExecutionNode& skipped = tree_.node(frame.steps[i]);
    if (IsTerminal(skipped.status)) continue;
    skipped.status = ActionStatus::kCanceled;
    skipped.justification = Because(Justification::Reason::kNotRun, text);
    NotifyNode(skipped.id);
  }
}

void GoalExecutor::PropagateFailure(NodeId failed_child) {
  Frame frame = std::move(frames_.back());
  frames_.pop_back();
  const ExecutionNode& child = tree_.node(failed_child);
  int step_index = 0;
  for (std::size_t i = 0; i < frame.steps.size(); ++i) {
    if (frame.steps[i] == failed_child) step_index = static_cast<int>(i);
  }
  SkipRemaining(frame, fmt::format("it never ran because step {} ({}) did not succeed",
                                   step_index + 1, child.action.ToString()));
  const bool canceled = child.status == ActionStatus::kCanceled;
  Finish(frame.node, canceled ? ActionStatus::kCanceled : ActionStatus::kFailed,
         Because(canceled ? Justification::Reason::kCanceled : Justification::Reason::kStepFailed,
                 fmt::format("step {} ({}) {}: {}", step_index + 1, child.action.ToString(),
                             canceled ? "was canceled" : "failed", child.justification.text),
                 std::nullopt, step_index));
}

void GoalExecutor::EndGoal() {
  const ExecutionNode& root = tree_.node(tree_.root());
  goal_.ended_s = env_.clock->NowS();
  switch (root.status) {
    case ActionStatus::kSucceeded: {
      goal_.status = GoalStatus::kSatisfied;
      goal_.justification = fmt::format("{} succeeded", root.action.ToString());
      if (goal_.kind == Goal::Kind::kState) {
        auto holds = env_.beliefs->Holds(goal_.target);
        if (!holds || !*holds) {
          goal_.status = GoalStatus::kFailed;
          goal_.justification = fmt::format("{} succeeded but {} does not hold",
                                            root.action.ToString(), goal_.target.ToString());
        }
      }
      break;
    }
    case ActionStatus::kCanceled:
      goal_.status = GoalStatus::kCanceled;
      goal_.justification = root.justification.text;
      break;
    default:
      goal_.status = GoalStatus::kFailed;
      goal_.justification = root.justification.text;
      break;
  }
  finished_ = true;
  NotifyGoal();
}

void GoalExecutor::MarkPaused() {
  if (finished_) return;
  NodeId next = kNoNode;
  if (!started_ || tree_.node(tree_.root()).status == ActionStatus::kPending) {
    next = tree_.root();
  } else {
    for (auto frame = frames_.rbegin(); frame != frames_.rend(); ++frame) {
      // A loop's next group does not exist yet (it starts when the last one ends).
      if (frame->kind == Frame::Kind::kControl) break;
      if (frame->next < frame->steps.size()) {
        next = frame->steps[frame->next];
        break;
      }
    }
  }
  if (next == kNoNode || tree_.node(next).status != ActionStatus::kPending) return;
  tree_.node(next).status = ActionStatus::kPaused;
  paused_node_ = next;
  NotifyNode(next);
}

void GoalExecutor::ClearPaused() {
  if (!paused_node_) return;
  ExecutionNode& node = tree_.node(*paused_node_);
  if (node.status == ActionStatus::kPaused) {
    node.status = ActionStatus::kPending;
    NotifyNode(node.id);
  }
  paused_node_.reset();
}

void GoalExecutor::RequestCancel() {
  cancel_requested_ = true;
  stop_.request_stop();
}

void GoalExecutor::Predict(NodeId id) {
  if (!env_.predict) return;
  ExecutionNode& node = tree_.node(id);
  Result<SuccessEstimate> estimate = env_.predict(node.action, node.context);
  if (!estimate) return;  // no prediction: the node says why nothing was predicted
  node.prediction = *estimate;
  for (ExecutionObserver* observer : env_.observers) {
    observer->OnPrediction(goal_, node, *estimate, env_.clock->NowS());
  }
}

void GoalExecutor::Record(NodeId id, Outcome outcome) {
  const ExecutionNode& node = tree_.node(id);
  auto signature = Signature::FromTerm(node.action);
  if (!signature) return;
  Observation observation{*signature, node.context, outcome, node.duration_s()};
  if (!env_.model->Record(observation)) return;
  for (ExecutionObserver* observer : env_.observers) {
    observer->OnExecution(goal_, node, observation);
  }
}

void GoalExecutor::NotifyNode(NodeId id) {
  for (ExecutionObserver* observer : env_.observers) observer->OnNode(goal_, tree_.node(id));
}

void GoalExecutor::NotifyGoal() {
  for (ExecutionObserver* observer : env_.observers) observer->OnGoal(goal_);
}

}  // namespace selfassess
