#include <algorithm>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <cstddef>
#include <utility>

#include "plans/positive_polynomial.h"

// The moments half of positive_polynomial.h: PolyMoments, the expectations of positive
// polynomials under independent Beta variables (positive_polynomial.cc holds their
// arithmetic).
namespace selfassess::internal {
namespace {

// A moment E[p^i (1-p)^j] is a product of ratios for i + j up to kDirectMoment (one
// rounding per ratio), log-gamma differences beyond (relative error ~1e-16 (i+j)
// log(i+j)); in polynomials, up to kSmallMoment it is multiplied in without a log.
constexpr Exponent kDirectMoment = 2048;
constexpr Exponent kSmallMoment = 32;

// log E[p^up (1 - p)^down], p ~ Beta(alpha, beta): prod_{l<up} (alpha + l) / (s + l)
// prod_{l<down} (beta + l) / (s + up + l), s = alpha + beta, flushed into the log
// before it can underflow; log-gamma differences for large exponents.
double LogBetaMoment(double alpha, double beta, Exponent up, Exponent down) {
  const double s = alpha + beta;
  if (up + down > kDirectMoment) {
    using boost::math::lgamma;
    return lgamma(alpha + up) - lgamma(alpha) + lgamma(beta + down) - lgamma(beta) -
           lgamma(s + up + down) + lgamma(s);
  }
  double log_moment = 0.0, product = 1.0;
  auto multiply = [&](double ratio) {
    if (ratio < 1e-100) {  // a huge strength: into the log at once, not subnormal
      log_moment += std::log(ratio);
      return;
    }
    product *= ratio;
    if (product < 1e-200) log_moment += std::log(product), product = 1.0;
  };
  // The ratios (numerator + l) / (denominator + l), l in [1, count), a chunk at a time:
  // numerators and denominators multiplied apart, in four chains each, and one division
  // per chunk. A ratio at a time was a division per factor and one serial chain of
  // multiplications (a 10,000-leaf sequence spent a fifth of its time here). Every
  // factor lies in [1, largest] (l >= 1), so a chunk's products stay within
  // [1, largest^chunk], at most [1, 1e100] unless one factor alone is larger (chunk 1),
  // and its ratio is at most 1 (numerator <= denominator): `product`, kept within
  // [1e-200, 1] and multiplied only by ratios above 1e-100, cannot underflow. Two
  // roundings per factor, as before.
  const double largest = std::max(10.0, s + up + down);
  const int chunk = std::clamp(static_cast<int>(100.0 / std::log10(largest)), 1, 64);
  const auto ratios = [&](double numerator, double denominator, Exponent count) {
    double l = 1.0;
    for (Exponent left = count - 1; left > 0;) {
      const Exponent take = std::min<Exponent>(left, static_cast<Exponent>(chunk));
      double n[4] = {1.0, 1.0, 1.0, 1.0}, d[4] = {1.0, 1.0, 1.0, 1.0};
      Exponent i = 0;
      for (; i + 3 < take; i += 4, l += 4.0) {
        for (int c = 0; c < 4; ++c) {
          n[c] *= numerator + (l + c);
          d[c] *= denominator + (l + c);
        }
      }
      for (int c = 0; i < take; ++i, ++c, l += 1.0) {
        n[c] *= numerator + l;
        d[c] *= denominator + l;
      }
      multiply(((n[0] * n[1]) * (n[2] * n[3])) / ((d[0] * d[1]) * (d[2] * d[3])));
      left -= take;
    }
  };
  // The first factor of each product alone: its numerator, alpha or beta, may be tiny.
  if (up > 0) {
    multiply(alpha / s);
    ratios(alpha, s, up);
  }
  if (down > 0) {
    multiply(beta / (s + up));
    ratios(beta, s + up, down);
  }
  return log_moment + std::log(product);
}

}  // namespace

double PolyMoments::LonePowerLog(int var, Exponent up, Exponent down) const {
  if (var == pinned_) {  // a point mass; 0 * log(0) = 0
    return (up == 0 ? 0.0 : up * std::log(pinned_p_)) +
           (down == 0 ? 0.0 : down * std::log1p(-pinned_p_));
  }
  const BetaBernoulli& beta = betas_[var];
  return LogBetaMoment(beta.alpha(), beta.beta(), up, down);
}

void PolyMoments::MultiplyMoment(Scaled& x, int var, Exponent up, Exponent down) const {
  if (var == pinned_ || up + down > kSmallMoment) {
    x.MultiplyLog(LonePowerLog(var, up, down));
    return;
  }
  const BetaBernoulli& beta = betas_[var];
  const double a = beta.alpha(), b = beta.beta(), s = beta.strength();
  for (Exponent l = 0; l < up; ++l) x.Multiply((a + l) / (s + l));
  for (Exponent l = 0; l < down; ++l) x.Multiply((b + l) / (s + up + l));
}

// log E[poly] (-infinity for zero), summed in the scaled domain. A canonical
// polynomial in one variable by M(i + 1, D - i - 1) = M(i, D - i) (a + i) / (b + D - i -
// 1).
double PolyMoments::LogExpectation(const Poly& poly) {
  scaled_.clear();
  if (poly.vars.size() == 1 && poly.vars[0] != pinned_ && poly.IsCanonical()) {
    const BetaBernoulli& beta = betas_[poly.vars[0]];
    const Exponent degree = poly.exps[0] + poly.exps[1];
    dense_.assign(degree + 1, 0.0);
    for (std::size_t t = 0; t < poly.terms(); ++t)
      dense_[poly.exps[2 * t]] = poly.coefs[t];
    Scaled moment;
    moment.MultiplyLog(LonePowerLog(poly.vars[0], 0, degree));
    for (Exponent up = 0; up <= degree; ++up) {
      if (dense_[up] != 0.0)
        scaled_.push_back({moment.mantissa * dense_[up], moment.exponent});
      if (up < degree)
        moment.Multiply((beta.alpha() + up) / (beta.beta() + degree - up - 1));
    }
    return LogSum();
  }
  if (double sum = 0.0; PlainExpectation(poly, sum)) return std::log(sum);
  for (std::size_t t = 0; t < poly.terms(); ++t) {
    Scaled term{poly.coefs[t], 0};
    for (std::size_t k = 0; k < poly.width(); k += 2) {
      const Exponent up = poly.row(t)[k], down = poly.row(t)[k + 1];
      if (up != 0 || down != 0) MultiplyMoment(term, poly.vars[k / 2], up, down);
    }
    scaled_.push_back(term);
  }
  return LogSum();
}

// x *= E[the monomial of row a (times that of row b, when not null)] in plain doubles;
// false when MultiplySmallMoment refuses a variable's moment.
bool PolyMoments::MultiplyPlainTerm(const Poly& poly, const Exponent* a,
                                    const Exponent* b, double& x) const {
  for (std::size_t k = 0; k < poly.width(); k += 2) {
    const Exponent up = a[k] + (b != nullptr ? b[k] : 0);
    const Exponent down = a[k + 1] + (b != nullptr ? b[k + 1] : 0);
    if ((up != 0 || down != 0) && !MultiplySmallMoment(x, poly.vars[k / 2], up, down))
      return false;
  }
  return true;
}

bool PolyMoments::PlainExpectation(const Poly& poly, double& mean) const {
  double sum = 0.0;
  for (std::size_t t = 0; t < poly.terms(); ++t) {
    double term = poly.coefs[t];
    if (!MultiplyPlainTerm(poly, poly.row(t), nullptr, term)) return false;
    sum += term;
  }
  if (!(sum >= kPlainFloor && sum < HUGE_VAL)) return false;
  mean = sum;
  return true;
}

bool PolyMoments::PlainSquareExpectation(const Poly& poly, double& second) const {
  if (!Pairwise(poly) || poly.terms() > kPlainPairwiseTerms) return false;
  double sum = 0.0;
  for (std::size_t i = 0; i < poly.terms(); ++i) {
    for (std::size_t j = i; j < poly.terms(); ++j) {
      double term = poly.coefs[i] * poly.coefs[j] * (i == j ? 1.0 : 2.0);
      if (!MultiplyPlainTerm(poly, poly.row(i), poly.row(j), term)) return false;
      sum += term;
    }
  }
  if (!(sum >= kPlainFloor && sum < HUGE_VAL)) return false;
  second = sum;
  return true;
}

bool PolyMoments::Pairwise(const Poly& poly) {
  return !(poly.vars.size() == 1 && poly.IsCanonical());
}

std::size_t PolyMoments::Pairs(const Poly& poly) {
  return poly.terms() * (poly.terms() + 1) / 2;
}

// x *= E[p^up (1 - p)^down] by the ratios of MultiplyMoment in plain doubles, for
// up + down <= kSmallMoment and var not pinned (else false). A product that underflows
// only makes a term 0: a term below 1e-308 changes a sum above kPlainFloor by less than
// 1e-58 relatively, so the callers keep the plain sum only from there up.
bool PolyMoments::MultiplySmallMoment(double& x, int var, Exponent up,
                                      Exponent down) const {
  if (var == pinned_ || up + down > kSmallMoment) return false;
  const BetaBernoulli& beta = betas_[var];
  const double a = beta.alpha(), b = beta.beta(), s = beta.strength();
  for (Exponent l = 0; l < up; ++l) x *= (a + l) / (s + l);
  for (Exponent l = 0; l < down; ++l) x *= (b + l) / (s + up + l);
  return true;
}

// log E[poly^2]: pair by pair, without forming the square, but for a canonical
// polynomial in one variable (a convolution). The square of a polynomial in several
// variables is not canonical: p^i (1 - p)^j times p^k (1 - p)^l of other degrees gives
// (i + k, j + l) pairs that denote the same function in many ways and do not merge, so
// the square of a 648-term factor passed 20000 terms while the pairs cost 210,000
// moment products and no memory.
bool PolyMoments::LogSquareExpectation(const Poly& poly, PolyArithmetic& arithmetic,
                                       double& log_second) {
  if (!Pairwise(poly)) {
    Poly square;
    if (!arithmetic.Multiply(poly, poly, square)) return false;
    log_second = LogExpectation(square);
    return true;
  }
  if (!arithmetic.Spend(Pairs(poly))) return false;
  if (double sum = 0.0; PlainSquareExpectation(poly, sum)) {
    log_second = std::log(sum);
    return true;
  }
  if (TabledLogSquare(poly, log_second)) return true;
  scaled_.clear();
  for (std::size_t i = 0; i < poly.terms(); ++i) {
    for (std::size_t j = i; j < poly.terms(); ++j) {
      Scaled term{poly.coefs[i] * poly.coefs[j] * (i == j ? 1.0 : 2.0), 0};
      for (std::size_t k = 0; k < poly.width(); k += 2) {
        const Exponent up = poly.row(i)[k] + poly.row(j)[k];
        const Exponent down = poly.row(i)[k + 1] + poly.row(j)[k + 1];
        if (up != 0 || down != 0) MultiplyMoment(term, poly.vars[k / 2], up, down);
      }
      scaled_.push_back(term);
    }
  }
  log_second = LogSum();
  return true;
}

// log E[poly^2] pair by pair from tables of log E[p_v^u (1 - p_v)^d] over the
// exponents a pair can reach, filled by the ratio recurrences (one rounding per step).
// Each pair's term c_i c_j E[m_i m_j] is at most sqrt(T_ii T_jj) <= max_i T_ii
// (Cauchy-Schwarz, T_ii = c_i^2 E[m_i^2]), so the terms are summed as exp(log term -
// that maximum) without overflow; one that underflows changes the sum by less than
// 1e-300 relatively. False (nothing computed) when the tables would pass
// kMaxTableEntries.
bool PolyMoments::TabledLogSquare(const Poly& poly, double& log_second) {
  const std::size_t count = poly.vars.size(), width = poly.width();
  std::vector<Exponent> max_up(count, 0), max_down(count, 0);
  for (std::size_t t = 0; t < poly.terms(); ++t) {
    for (std::size_t l = 0; l < count; ++l) {
      max_up[l] = std::max(max_up[l], poly.row(t)[2 * l]);
      max_down[l] = std::max(max_down[l], poly.row(t)[2 * l + 1]);
    }
  }
  std::vector<std::size_t> offset(count + 1, 0), stride(count, 0);
  for (std::size_t l = 0; l < count; ++l) {
    stride[l] = 2 * static_cast<std::size_t>(max_down[l]) + 1;
    offset[l + 1] = offset[l] + (2 * static_cast<std::size_t>(max_up[l]) + 1) * stride[l];
    if (offset[l + 1] > kMaxTableEntries) return false;
  }
  table_.resize(offset[count]);
  for (std::size_t l = 0; l < count; ++l) {
    const int var = poly.vars[l];
    double* entry = table_.data() + offset[l];
    const Exponent ups = 2 * max_up[l], downs = 2 * max_down[l];
    if (var == pinned_) {
      for (Exponent u = 0; u <= ups; ++u) {
        for (Exponent d = 0; d <= downs; ++d)
          entry[u * stride[l] + d] = LonePowerLog(var, u, d);
      }
      continue;
    }
    const BetaBernoulli& beta = betas_[var];
    const double a = beta.alpha(), b = beta.beta(), s = beta.strength();
    // L(u, 0) by the up ratios, then L(u, d + 1) = L(u, d) + log((b + d) / (s + u + d)).
    double up_log = 0.0;
    for (Exponent u = 0; u <= ups; ++u) {
      if (u > 0) up_log += std::log((a + (u - 1)) / (s + (u - 1)));
      double log_moment = up_log;
      entry[u * stride[l]] = log_moment;
      for (Exponent d = 0; d < downs; ++d) {
        log_moment += std::log((b + d) / (s + u + d));
        entry[u * stride[l] + d + 1] = log_moment;
      }
    }
  }
  auto log_term = [&](std::size_t i, std::size_t j) {
    double log_value = std::log(poly.coefs[i]) + std::log(poly.coefs[j]);
    const Exponent* x = poly.row(i);
    const Exponent* y = poly.row(j);
    for (std::size_t k = 0, l = 0; k < width; k += 2, ++l)
      log_value += table_[offset[l] + (x[k] + y[k]) * stride[l] + x[k + 1] + y[k + 1]];
    return log_value;
  };
  double largest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.terms(); ++i)
    largest = std::max(largest, log_term(i, i));
  if (largest == -std::numeric_limits<double>::infinity()) {
    log_second = largest;
    return true;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < poly.terms(); ++i) {
    sum += std::exp(log_term(i, i) - largest);
    for (std::size_t j = i + 1; j < poly.terms(); ++j)
      sum += 2.0 * std::exp(log_term(i, j) - largest);
  }
  log_second = largest + std::log(sum);
  return true;
}

double PolyMoments::LogSum() const {
  long largest = std::numeric_limits<long>::min();
  for (const Scaled& term : scaled_) {
    if (term.mantissa > 0.0) largest = std::max(largest, term.exponent);
  }
  if (largest == std::numeric_limits<long>::min())
    return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const Scaled& term : scaled_) {
    sum += term.exponent == largest  // the common case: no ldexp call
               ? term.mantissa
               : std::ldexp(term.mantissa,
                            static_cast<int>(std::max(term.exponent - largest, -2000L)));
  }
  return Scaled{sum, largest}.Log();
}

}  // namespace selfassess::internal
