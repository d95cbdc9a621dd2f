// Positive polynomials in p_v and (1 - p_v) for the exact plan engine (plan_exact.cc):
// their arithmetic within term and work limits (positive_polynomial.cc), and their
// moments under Beta p_v (polynomial_moments.cc).
#ifndef SELFASSESS_PLANS_POSITIVE_POLYNOMIAL_H_
#define SELFASSESS_PLANS_POSITIVE_POLYNOMIAL_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include "plans/small_pod_vector.h"
#include "model/beta_bernoulli.h"

// Internal to plans/: included by plan_exact.cc only; the model and the precision
// argument are written down in plan_exact.h. Coefficients are never negative and nothing
// is ever subtracted, so sums and products carry no cancellation; moments are products
// of positive ratios, kept as mantissa * 2^exponent so that long plans do not underflow.
// Not thread-safe: each evaluation owns its PolyArithmetic and PolyMoments.
namespace selfassess::internal {

using Exponent = std::uint32_t;
using Vars = SmallPodVector<int, 4>;

// Degree bound (checked on the plan before expanding): exponents, and sums of two,
// fit an Exponent.
inline constexpr double kMaxDegree = 1073741824.0;

// sum_t coefs[t] prod_l p_{vars[l]}^{row_t[2l]} (1 - p_{vars[l]})^{row_t[2l+1]}, with
// dense rows over the sorted `vars`: distinct, in no order, positive coefficients. No
// terms: zero. Inline storage keeps the many tiny polynomials off the heap.
struct Poly {
  Vars vars;
  SmallPodVector<Exponent, 16> exps;
  SmallPodVector<double, 4> coefs;
  std::size_t terms() const { return coefs.size(); }
  std::size_t width() const { return 2 * vars.size(); }
  const Exponent* row(std::size_t t) const { return exps.data() + t * width(); }
  // True when each variable has one degree (up + down) in all terms (in one variable:
  // a Bernstein basis, so the terms differ in their up-exponents).
  bool IsCanonical() const;
};

// The constant polynomial `coefficient` (no variables, one term).
inline Poly Constant(double coefficient) {
  Poly poly;
  poly.coefs.push_back(coefficient);
  return poly;
}

// The single monomial p_var^up (1 - p_var)^down.
inline Poly Monomial(int var, Exponent up, Exponent down) {
  Poly poly = Constant(1.0);
  poly.vars.push_back(var);
  poly.exps.push_back(up);
  poly.exps.push_back(down);
  return poly;
}

// One variable's part of a monomial: p^up (1 - p)^down.
struct Power {
  int var;
  Exponent up;
  Exponent down;
};

// scale * prod(shift) * poly (poly null: 1), one summand of PolyArithmetic::Sum.
struct Piece {
  const Poly* poly = nullptr;
  SmallPodVector<Power, 4> shift;
  double scale = 1.0;
};

// Drops the variables whose exponents are zero in every term of `poly`.
void DropUnusedVariables(Poly& poly);

// poly *= p^power.up (1 - p)^power.down for p = p_{power.var}, in place.
// REQUIRES: power.var is one of poly.vars.
void MultiplyByPower(Poly& poly, const Power& power);

// mantissa * 2^exponent: products of many moments, far outside the double range.
struct Scaled {
  static constexpr double kLn2 = std::numbers::ln2;
  double mantissa = 1.0;
  long exponent = 0;
  void Multiply(double x) {
    mantissa *= x;
    if ((mantissa < 0x1p-500 || mantissa > 0x1p500) && mantissa != 0.0) {
      int twos = 0;
      mantissa = std::frexp(mantissa, &twos);
      exponent += twos;
    }
  }
  double Log() const {  // log(mantissa 2^exponent)
    return std::log(mantissa) + static_cast<double>(exponent) * kLn2;
  }
  void MultiplyLog(double log_x) {  // *= exp(log_x)
    if (log_x == -std::numeric_limits<double>::infinity()) {
      mantissa = 0.0;
      return;
    }
    const double twos = std::floor(log_x / kLn2);
    exponent += static_cast<long>(twos);
    Multiply(std::exp(log_x - twos * kLn2));
  }
};

// Accumulates terms into a polynomial over fixed variables, merging equal rows through
// an open-addressing hash table; refuses to pass `max_terms` or `max_exponents`.
class PolyBuilder {
 public:
  // Starts building into `target` (emptied) over `vars`; `target` must outlive the
  // Add calls that follow.
  void Start(Poly& target, const Vars& vars, std::size_t max_terms,
             std::size_t max_exponents);
  // Adds coefficient * row (poly.width() exponents). False when the result would be
  // too large; the polynomial then holds the terms added so far.
  bool Add(const Exponent* row, double coefficient);

 private:
  Poly* poly_ = nullptr;
  std::vector<std::uint64_t> hashes_;  // of each term's row
  std::vector<std::int32_t> slots_;
  std::size_t max_terms_ = 0, max_exponents_ = 0;
};

// The arithmetic of positive polynomials under two limits: at most `max_terms`
// monomials (and 64 * max_terms exponents) in any polynomial it forms, and at most
// `max_work` elementary term operations (pairs multiplied, terms added) in total over
// its lifetime. Every operation returns false once a limit is passed, failure() says
// which; the output is then unspecified. A polynomial is canonical when each variable
// has one degree (up + down) in all its terms.
class PolyArithmetic {
 public:
  enum class Failure { kNone, kTooManyTerms, kTooMuchWork };

  PolyArithmetic(std::size_t max_terms, std::size_t max_work)
      : max_terms_(max_terms), max_work_(max_work) {}

  // out = a * b; out may alias a or b. Products of canonical polynomials stay
  // canonical, so only sums are compacted.
  bool Multiply(const Poly& a, const Poly& b, Poly& out);
  // out = the product of `factors` (at least one), canonical polynomials in one and
  // the same variable with a total degree below 2^22 (CanMultiplyUnivariate), as
  // repeated Multiply would give it but in one dense buffer, without forming the
  // partial products as polynomials. out must not alias a factor.
  bool MultiplyUnivariate(std::span<const Poly* const> factors, Poly& out);
  static bool CanMultiplyUnivariate(std::span<const Poly* const> factors);
  // out = the sum of the pieces, in one pass, then compacted towards canonical (see
  // Compact in the .cc); out may alias a piece's poly.
  bool Sum(std::span<const Piece> pieces, Poly& out);
  bool Sum(std::initializer_list<Piece> pieces, Poly& out) {
    return Sum(std::span<const Piece>(pieces.begin(), pieces.size()), out);
  }
  // out = y sum_{j<n} x^j and, when x_to_n is not null, *x_to_n = x^n.
  bool Geometric(const Poly& x, int n, const Poly& y, Poly& out, Poly* x_to_n);
  // out = a^n (n <= 0: 1), by repeated squaring.
  bool PowerOf(const Poly& a, int n, Poly& out);
  // Charges `work` term operations to the budget; false once it passes max_work.
  bool Spend(std::size_t work);
  // Why the last operation that returned false gave up (kNone while none has).
  Failure failure() const { return failure_; }

 private:
  bool Compact(Poly& poly);
  bool TooManyTerms() {
    failure_ = Failure::kTooManyTerms;
    return false;
  }

  const std::size_t max_terms_;
  const std::size_t max_work_;
  std::size_t work_ = 0;
  Failure failure_ = Failure::kNone;
  PolyBuilder builder_;
  std::vector<Exponent> lifted_a_, lifted_b_, row_;
  std::vector<double> dense_, next_;
  Poly compacted_;
  std::vector<Poly> powers_;   // Geometric's x^j
  std::vector<Piece> pieces_;  // Geometric's summands
};

// Expectations of positive polynomials when the p_v are independent, p_v ~ betas[v],
// except the variable `pinned` (-1: none), which is the constant pinned_p (a point
// mass). Logs throughout: long plans leave the double range.
class PolyMoments {
 public:
  // REQUIRES: pinned_p in [0, 1] when pinned >= 0.
  PolyMoments(std::vector<BetaBernoulli> betas, int pinned, double pinned_p)
      : betas_(std::move(betas)), pinned_(pinned), pinned_p_(pinned_p) {}

  // log E[p_var^up (1 - p_var)^down] (-infinity when it is zero).
  double LonePowerLog(int var, Exponent up, Exponent down) const;
  // log E[poly] (-infinity for zero).
  double LogExpectation(const Poly& poly);
  // log E[poly^2] into `log_second`, charging `arithmetic`'s budget (pair by pair,
  // without forming the square, unless Pairwise(poly) is false). False when
  // `arithmetic` gives up.
  bool LogSquareExpectation(const Poly& poly, PolyArithmetic& arithmetic,
                            double& log_second);
  // E[poly] and E[poly^2] in plain doubles, the fast path of the two above: false when
  // an exponent is large, the pinned variable occurs, the result is near underflow
  // (below kPlainFloor) or, for the square, poly is not taken pair by pair or has more
  // than kPlainPairwiseTerms terms; the output is then unchanged. PlainSquareExpectation
  // charges no budget: Pairs(poly) is its work.
  bool PlainExpectation(const Poly& poly, double& mean) const;
  bool PlainSquareExpectation(const Poly& poly, double& second) const;
  // True when E[poly^2] is summed pair by pair: every polynomial but a canonical
  // one-variable one, whose square is a cheaper convolution. Its square is never
  // formed, so max_terms bounds the factors themselves, not their squares (which the
  // redundant basis inflates), and the work budget bounds the pairs. Its pair count.
  static bool Pairwise(const Poly& poly);
  static std::size_t Pairs(const Poly& poly);

 private:
  void MultiplyMoment(Scaled& x, int var, Exponent up, Exponent down) const;
  // x *= E[p_var^up (1 - p_var)^down] in plain doubles for small exponents (see the
  // .cc); false, x unchanged, when the scaled domain is needed.
  bool MultiplySmallMoment(double& x, int var, Exponent up, Exponent down) const;
  bool MultiplyPlainTerm(const Poly& poly, const Exponent* a, const Exponent* b,
                         double& x) const;
  double LogSum() const;
  bool TabledLogSquare(const Poly& poly, double& log_second);

  // The plain-double sums of LogExpectation and LogSquareExpectation are kept from here
  // up; below, the scaled domain recomputes them.
  static constexpr double kPlainFloor = 1e-250;
  // PlainSquareExpectation takes at most this many terms (ratio loops per pair); larger
  // pairwise polynomials are summed from tables of log moments (TabledLogSquare), of at
  // most kMaxTableEntries entries in all, else in the scaled domain.
  static constexpr std::size_t kPlainPairwiseTerms = 64;
  static constexpr std::size_t kMaxTableEntries = std::size_t{1} << 22;
  const std::vector<BetaBernoulli> betas_;
  const int pinned_;
  const double pinned_p_;
  std::vector<double> dense_;
  std::vector<Scaled> scaled_;
  std::vector<double> table_;  // TabledLogSquare's log moments
};

}  // namespace selfassess::internal

#endif  // SELFASSESS_PLANS_POSITIVE_POLYNOMIAL_H_
