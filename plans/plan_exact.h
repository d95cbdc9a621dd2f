// Exact success moments of a plan (plans/plan.h): E[S] and E[S^2] of the plan's
// success probability S under the shared-variable dependence, by expanding S into
// polynomials over the plan's unknowns. The Monte Carlo engine (plan_monte_carlo.h) is
// the fallback when the expansion grows past the configured limits.
//
// The model. Each PlanVariable v has an unknown p_v ~ Beta(a_v, b_v), independent
// across variables (action and condition variables alike); every occurrence of v shares
// the one p_v. Given all p, S(p) is the probability that one execution succeeds:
//   leaf v -> p_v;   sequence -> the product of its children;   decided if / choose ->
//   the branch taken;   uncertain if -> q S(then) + (1 - q) S(else);
//   retry k -> 1 - (1 - S(body))^k;   repeat n -> S(body)^n.
// S is a polynomial in the p's, so E[S] and E[S^2] are finite sums of Beta moments.
//
// The algorithm. Every node carries its success S and, below a retry, its failure
// F = 1 - S, both as polynomials with NON-NEGATIVE coefficients in the monomials
// prod_v p_v^{i_v} (1 - p_v)^{j_v}: each is a sum over execution paths of products of
// p's and (1 - p)'s (sequence F = F1 + S1 F2 + S1 S2 F3 + ...; retry S = S_b sum_{j<k}
// F_b^j, F = F_b^k; repeat F = F_b sum_{j<n} S_b^j; if F = q F_then + (1-q) F_else).
// Nothing is ever subtracted, so there is no cancellation: retry 10 of retry 10 of p,
// whose expansion in powers of p alone has alternating coefficients up to C(100, 50)
// ~ 1e29, stays accurate to rounding. Because p + (1 - p) = 1 makes this basis
// redundant, after each sum a variable whose degree varies over the terms is rewritten
// in the Bernstein basis of its largest degree (positive coefficients again) when that
// does not add terms; a polynomial in one variable is then canonical, at most degree
// + 1 terms. S is kept as a product of FACTORS over disjoint variable sets (two factors
// are multiplied only when they share a variable, found by union-find), so
// E[S] = prod E[factor] and E[S^2] = prod E[factor^2]; factors of one term collapse
// into one exponent pair per variable. The moment of a monomial is
//   E[p^i (1 - p)^j] = B(a + i, b + j) / B(a, b)
//                    = prod_{l<i} (a + l) prod_{l<j} (b + l) / prod_{l<i+j} (a + b + l),
// a product of ratios (log-gamma differences beyond i + j = 2048), summed as
// mantissa * 2^exponent so that long plans do not underflow.
//
// Precision. All sums are of positive terms, so the relative error of E[S] and E[S^2]
// is a small multiple of the double epsilon (1.1e-16) times the number of operations
// on a term (tested to 1e-10 against quadrature, nested retries of 10 included), plus
// that of the moments: ~1e-16 (i + j) per product of ratios, ~1e-16 (i + j) log(i + j)
// by log-gamma (about 1e-10 at i + j = 10^5).
//
// Cost. A sequence of 10,000 leaves takes ~0.1-0.2 ms (bench/bench_plan_exact.cc).
// Every polynomial operation has a fixed cost of a few thousand instructions, so each
// retry or uncertain if costs ~1 us (10,000 nodes with one control step in ten:
// ~0.9 ms); factors that share variables cost up to terms^2 (their pairs, for E[S^2],
// summed without forming the square: max_terms bounds the factors, max_work the pairs).
#ifndef SELFASSESS_PLANS_PLAN_EXACT_H_
#define SELFASSESS_PLANS_PLAN_EXACT_H_

#include <cstddef>
#include <string>

#include "plans/plan.h"
#include "model/beta_bernoulli.h"
#include "model/error.h"

namespace selfassess {

struct ExactOptions {
  // Most monomials one polynomial (a factor, an intermediate) may hold, and
  // (times 64) most exponents stored for it. Default 20000. Past it the engine gives
  // up without error (ExactSuccess::exact = false) and the caller falls back to Monte
  // Carlo. Larger allows more shared structure at quadratic cost in time.
  std::size_t max_terms = 20000;
  // Deepest plan accepted (nodes on the longest root-to-leaf path). Default 256.
  // Deeper plans are an error (kLimitExceeded).
  int max_depth = 256;
  // Most node occurrences accepted (a node reached along two paths counts twice).
  // Default 1,000,000. Larger plans are an error (kLimitExceeded).
  std::size_t max_nodes = 1000000;
  // Most elementary term operations (pairs multiplied, terms added) in one
  // evaluation: bounds the time to roughly 0.1-0.5 s. Default 10,000,000. Past it,
  // exact = false as for max_terms.
  std::size_t max_work = 10000000;

  // Errors (kInvalidArgument) for max_terms, max_depth, max_nodes or max_work < 1.
  [[nodiscard]] Result<void> Validate() const;
};

struct ExactSuccess {
  // True when mean and second_moment are exact; false when the expansion passed
  // ExactOptions::max_terms or max_work: use Monte Carlo and report `reason`.
  bool exact = false;
  std::string reason;          // empty when exact
  double mean = 0.0;           // E[S], in [0, 1]
  double second_moment = 0.0;  // E[S^2], in [mean^2, mean]
  std::size_t terms = 0;       // monomials over all factors (diagnostics)
  std::size_t factors = 0;     // independent factors (one per lone variable, too)

  // Var[S] = E[S^2] - E[S]^2, never negative.
  double variance() const;
  // The Beta with this mean and variance (BetaBernoulli::MomentMatched). The mean is
  // first kept within [1e-12, 1 - 1e-12] (a plan that almost surely fails or succeeds
  // still has a proper Beta); a zero variance gives the strength cap.
  // REQUIRES: exact.
  BetaBernoulli MomentMatched() const;
};

// Mean and second moment of the success probability of `plan` (see the model above).
// Errors: plan.Validate()'s error (kInvalidArgument) for a malformed plan; options'
// Validate() error; kLimitExceeded for a plan deeper than options.max_depth or with
// more than options.max_nodes node occurrences (the message names the limit and the
// plan's size). A plan whose expansion is too large is NOT an error: the result has
// exact = false and a reason. Thread-safe (no shared state); the plan is not retained.
[[nodiscard]] Result<ExactSuccess> ComputeExactSuccess(const Plan& plan,
                                                       const ExactOptions& options = {});

// As ComputeExactSuccess, with variable `variable`'s p replaced by the constant
// `pinned_p` (a point mass: every occurrence succeeds with probability pinned_p), e.g.
// pinned_p = 1 to ask how much the plan would gain if that step never failed.
// Errors as above, and kInvalidArgument for `variable` outside plan.variables or
// `pinned_p` outside [0, 1].
[[nodiscard]] Result<ExactSuccess> ComputeExactSuccessWith(
    const Plan& plan, int variable, double pinned_p, const ExactOptions& options = {});

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_EXACT_H_
