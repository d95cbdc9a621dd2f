// The plan compiler of the Monte Carlo engine (plan_monte_carlo.cc): a plan tree becomes
// a flat program of jumps for the timed walk and a stack program for P(success | p).
#ifndef SELFASSESS_PLANS_PLAN_PROGRAM_H_
#define SELFASSESS_PLANS_PLAN_PROGRAM_H_

#include <cstdint>
#include <vector>

#include "plans/plan.h"
#include "model/error.h"

// Internal to plans/: included by plan_monte_carlo.cc and plan_program.cc only.
namespace selfassess::internal {

// The walk's instruction set. Jumps replace the recursion of the plan tree: a failing
// leaf jumps to the failure handler of its innermost retry, or to kFail at the end.
enum class Op : uint8_t {
  kLeaf,            // run leaf `node` of `variable`: success: next; failure: goto target
  kLeafInProgress,  // the same; its first run per sample is conditioned on elapsed_s
  kBranch,          // with probability q of condition `variable`: next, else goto target
  kJump,            // goto target
  kSetCounter,      // counters[slot] = count; next
  kRetryFailed,     // --counters[slot] > 0 ? goto target (the body) : goto fail_target
  kLoop,            // --counters[slot] > 0 ? goto target (the body) : next
  kSucceed,         // the sample ends in success
  kFail,            // the sample ends in failure
};

struct Instruction {
  Op op = Op::kSucceed;
  int variable = -1;
  int node = -1;
  int slot = -1;         // a counter slot, or the in-progress slot of kLeafInProgress
  int target = -1;       // a label while compiling, a pc afterwards
  int fail_target = -1;  // kRetryFailed
  int count = 0;         // kSetCounter
  double elapsed_s = 0.0;
  double log_elapsed = 0.0;
};

// The success probability given the sample's p and q, P(success | parameters), as a
// stack program: given the parameters, all runs are independent, so a sequence
// multiplies, retry k is 1 - (1 - x)^k, repeat k is x^k, an if mixes by q.
enum class ProbabilityOp : uint8_t {
  kPush,
  kPushInProgress,  // an in-progress leaf: its p conditioned on having run log_elapsed
  kMultiplyBy,
  kOne,
  kMultiply,
  kRetry,
  kPower,
  kMix
};
struct ProbabilityInstruction {
  ProbabilityOp op;
  int variable = -1;  // kPush, kPushInProgress, kMultiplyBy, kMix (the condition)
  int count = 0;      // kRetry, kPower
  int slot = -1;      // kPushInProgress: the in-progress slot of its kLeafInProgress
  double log_elapsed = 0.0;  // kPushInProgress
};

// A compiled plan. Jump targets are instruction indices (pcs) into `code`, which ends
// with kSucceed and then kFail; `probability` leaves P(success | the sample's p and q)
// alone on its stack.
struct PlanProgram {
  std::vector<Instruction> code;
  std::vector<ProbabilityInstruction> probability;
  int counter_slots = 0;      // slots of kSetCounter, kRetryFailed and kLoop
  int in_progress_slots = 0;  // slots of kLeafInProgress
  int stack_depth = 0;        // deepest stack `probability` needs
  // The most leaf runs one sample can take: every retry using all its attempts, every
  // uncertain if its longer branch (saturating at 2^62).
  uint64_t max_leaf_runs = 0;
};

// Compiles `plan` (decided ifs and chooses resolved, shared nodes expanded at every
// use). Errors: kInvalidArgument for a leaf whose variable is a condition, an undecided
// if whose variable is an action, or a negative or non-finite elapsed_s (the message
// names the plan node); kLimitExceeded when the program would exceed 2^20 instructions
// or the plan nests deeper than 10000 nodes. REQUIRES: plan.Validate() succeeds.
// (The bound on leaf runs per sample is SimulatePlan's to check, with its options.)
[[nodiscard]] Result<PlanProgram> CompilePlan(const Plan& plan);

}  // namespace selfassess::internal

#endif  // SELFASSESS_PLANS_PLAN_PROGRAM_H_
