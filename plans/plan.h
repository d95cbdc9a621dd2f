// A plan: an action script expanded through its steps (sub-scripts, if, retry, choose,
// repeat) into a tree whose leaves are the unknowns of the assessment. Built by
// plans/plan_builder.h from the library, the model and the beliefs; evaluated
// exactly (plans/plan_exact.h) or by Monte Carlo (plans/plan_monte_carlo.h).
//
// Semantics of one execution of a node (what both engines compute):
//   kLeaf      succeeds with probability p of its variable (every occurrence of the
//              variable shares the one unknown p; given p, occurrences are independent
//              Bernoulli trials); takes a log-normal time, successful and failed runs
//              apart.
//   kSequence  runs its children in order; the first failure ends it (failure). An empty
//              sequence succeeds at once.
//   kIf        a decided condition runs the branch it decided; an uncertain one runs
//              children[0] (then) with probability q of its condition variable, else
//              children[1] (else; may be an empty sequence). Evaluating takes no time.
//   kRetry     runs children[0] up to `count` times, until it succeeds.
//   kRepeat    runs children[0] exactly `count` times; the first failure ends it.
//   kChoose    runs the alternative children[chosen] (set when the plan is built, by
//              success or by duration).
#ifndef SELFASSESS_PLANS_PLAN_H_
#define SELFASSESS_PLANS_PLAN_H_

#include <optional>
#include <string>
#include <vector>

#include "model/action_script.h"
#include "model/beta_bernoulli.h"
#include "model/duration_model.h"
#include "model/error.h"

namespace selfassess {

// One unknown of the plan: the success probability of a signature (or, for an `if`,
// the probability that its condition holds), with the duration of one attempt.
struct PlanVariable {
  enum class Kind { kAction, kCondition };
  Kind kind = Kind::kAction;
  std::string name;    // "raise(arms)", or the condition "blocked(door)"
  BetaBernoulli beta;  // posterior of p (or q)
  // Log-normal duration of one attempt, with Normal–Inverse-Gamma parameter
  // uncertainty on log seconds: a Monte Carlo sample draws (mu, sigma^2) once per
  // variable and then each occurrence's duration. Conditions take no time.
  NormalInverseGamma success_duration;
  NormalInverseGamma failure_duration;
  std::string source;  // where beta came from ("signature", "prior", ...), for explanations
  double observations = 0.0;  // the trials behind beta
};

using PlanNodeId = int;
inline constexpr PlanNodeId kNoPlanNode = -1;

// One node of a plan's tree, of one `kind` (the semantics above); the fields a kind
// does not use keep their defaults. Nodes refer to their children and variables by
// index into the Plan that holds them, so a node means nothing outside its plan;
// Plan::Validate checks every index and count.
struct PlanNode {
  enum class Kind { kLeaf, kSequence, kIf, kRetry, kRepeat, kChoose };
  Kind kind = Kind::kSequence;
  int variable = -1;                 // kLeaf: index into Plan::variables
  int condition = -1;                // kIf, uncertain: index of its condition variable
  std::optional<bool> decided;       // kIf: the beliefs decided it when the plan was built
  std::vector<PlanNodeId> children;  // see the semantics above
  int count = 0;                     // kRetry: attempts (>= 1); kRepeat: times (>= 0)
  ChooseBy by = ChooseBy::kSuccess;  // kChoose
  int chosen = 0;                    // kChoose: index into children
  // kLeaf: seconds the step has already been running (in situ); its remaining time is
  // drawn conditional on the duration exceeding this.
  double elapsed_s = 0.0;
  std::string label;                 // "raise(arms)", "if blocked(door)", "retry 3"
  // The top-level step of the plan this node belongs to (0-based), or -1 for the root.
  int top_level_step = -1;
};

// A whole plan: its nodes (children before or after their parents, in any order: the
// root is named), its unknowns, and the root. A value: built once by the plan builder,
// read by both engines, copied for what-ifs (a prefix of the root's steps, say). It
// owns everything it refers to; it is valid when Validate() says so.
struct Plan {
  std::vector<PlanNode> nodes;
  std::vector<PlanVariable> variables;
  PlanNodeId root = kNoPlanNode;

  // Adds a node and returns its id.
  PlanNodeId Add(PlanNode node);
  // Adds a variable and returns its index.
  int AddVariable(PlanVariable variable);
  // Errors (kInvalidArgument) for dangling ids, a kRetry count < 1, a kRepeat count
  // < 0, a kChoose with no alternatives or `chosen` out of range, a kIf without two
  // children, a cycle, a leaf without a variable. Both engines call it.
  [[nodiscard]] Result<void> Validate() const;
  // Number of leaf nodes reachable from the root (occurrences, not variables).
  std::size_t LeafCount() const;
};

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_H_
