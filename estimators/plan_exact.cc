#include "estimators/plan_exact.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

// GCC 12 reports a false -Wstringop-overread inside small_vector's inlined copies.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-overread"
#include <boost/container/small_vector.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>

#include <boost/math/special_functions/gamma.hpp>

namespace selfassess {
namespace {

using boost::container::small_vector;
using Exponent = std::uint32_t;
using Vars = small_vector<int, 4>;
constexpr double kLn2 = std::numbers::ln2;
// Degree bound (checked on the plan before expanding): exponents, and sums of two,
// fit an Exponent.
constexpr double kMaxDegree = 1073741824.0;
// A moment E[p^i (1-p)^j] is a product of ratios for i + j up to kDirectMoment (one
// rounding per ratio), log-gamma differences beyond (relative error ~1e-16 (i+j)
// log(i+j)); in polynomials, up to kSmallMoment it is multiplied in without a log.
constexpr Exponent kDirectMoment = 2048;
constexpr Exponent kSmallMoment = 32;

// sum_t coefs[t] prod_l p_{vars[l]}^{row_t[2l]} (1 - p_{vars[l]})^{row_t[2l+1]}, with
// dense rows over the sorted `vars`: distinct, in no order, positive coefficients. No
// terms: zero. Inline storage keeps the many tiny polynomials off the heap.
struct Poly {
  Vars vars;
  small_vector<Exponent, 16> exps;
  small_vector<double, 4> coefs;
  std::size_t terms() const { return coefs.size(); }
  std::size_t width() const { return 2 * vars.size(); }
  const Exponent* row(std::size_t t) const { return exps.data() + t * width(); }
};

Poly Constant(double coefficient) {
  Poly poly;
  poly.coefs.push_back(coefficient);
  return poly;
}

Poly Monomial(int var, Exponent up, Exponent down) {
  Poly poly = Constant(1.0);
  poly.vars.push_back(var);
  poly.exps.push_back(up);
  poly.exps.push_back(down);
  return poly;
}

// True when each variable has one degree in all terms (in one variable: a Bernstein
// basis, so the terms differ in their up-exponents).
bool Canonical(const Poly& poly) {
  for (std::size_t t = 1; t < poly.terms(); ++t) {
    for (std::size_t k = 0; k < poly.width(); k += 2) {
      if (poly.row(t)[k] + poly.row(t)[k + 1] != poly.row(0)[k] + poly.row(0)[k + 1])
        return false;
    }
  }
  return true;
}

// `poly`'s rows over `vars`, a sorted superset of poly.vars.
template <typename Out>
void Lift(const Poly& poly, const Vars& vars, Out& lifted) {
  const std::size_t width = 2 * vars.size();
  lifted.assign(poly.terms() * width, 0);
  for (std::size_t l = 0, k = 0; l < poly.vars.size(); ++l, ++k) {
    while (vars[k] != poly.vars[l]) ++k;
    for (std::size_t t = 0; t < poly.terms(); ++t) {
      lifted[t * width + 2 * k] = poly.row(t)[2 * l];
      lifted[t * width + 2 * k + 1] = poly.row(t)[2 * l + 1];
    }
  }
}

// One variable's part of a monomial: p^up (1 - p)^down.
struct Power {
  int var;
  Exponent up;
  Exponent down;
};

// A node's success S = coefficient * prod(monomial) * prod(factors), the factors over
// pairwise disjoint variables, none in `monomial`; and its failure F when a retry
// above needs it (else zero).
struct Value {
  double coefficient = 1.0;
  small_vector<Power, 2> monomial;  // sorted by var
  std::vector<Poly> factors;        // each with two or more terms
  Poly failure;
};

// scale * prod(shift) * poly (poly null: 1), one summand of Engine::Sum.
struct Piece {
  const Poly* poly = nullptr;
  small_vector<Power, 4> shift;
  double scale = 1.0;
};

// mantissa * 2^exponent: products of many moments, far outside the double range.
struct Scaled {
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
    product *= ratio;
    if (product < 1e-200) log_moment += std::log(product), product = 1.0;
  };
  for (Exponent l = 0; l < up; ++l) multiply((alpha + l) / (s + l));
  for (Exponent l = 0; l < down; ++l) multiply((beta + l) / (s + up + l));
  return log_moment + std::log(product);
}

// Accumulates terms into a polynomial over fixed variables, merging equal rows through
// an open-addressing hash table; refuses to pass `max_terms` or `max_exponents`.
class PolyBuilder {
 public:
  // Starts building into `target` (emptied) over `vars`.
  void Start(Poly& target, const Vars& vars, std::size_t max_terms,
             std::size_t max_exponents) {
    poly_ = &target;
    poly_->vars = vars;
    poly_->exps.clear();
    poly_->coefs.clear();
    max_terms_ = max_terms;
    max_exponents_ = max_exponents;
    hashes_.clear();
    slots_.assign(16, -1);
  }
  // Adds coefficient * row. False when the result would be too large.
  bool Add(const Exponent* row, double coefficient) {
    Poly& poly = *poly_;
    const std::size_t width = poly.width();
    std::uint64_t hash = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = 0; i < width; ++i) {
      hash = (hash ^ row[i]) * 0xFF51AFD7ED558CCDull;
      hash ^= hash >> 29;
    }
    std::size_t slot = hash & (slots_.size() - 1);
    for (; slots_[slot] >= 0; slot = (slot + 1) & (slots_.size() - 1)) {
      const std::size_t t = static_cast<std::size_t>(slots_[slot]);
      if (hashes_[t] == hash && std::equal(row, row + width, poly.row(t))) {
        poly.coefs[t] += coefficient;
        return true;
      }
    }
    if (poly.terms() >= max_terms_ || poly.exps.size() + width > max_exponents_)
      return false;
    slots_[slot] = static_cast<std::int32_t>(poly.terms());
    poly.exps.insert(poly.exps.end(), row, row + width);
    poly.coefs.push_back(coefficient);
    hashes_.push_back(hash);
    if (2 * poly.terms() > slots_.size()) {  // rehash at load 1/2
      slots_.assign(2 * slots_.size(), -1);
      for (std::size_t t = 0; t < poly.terms(); ++t) {
        for (slot = hashes_[t] & (slots_.size() - 1); slots_[slot] >= 0;)
          slot = (slot + 1) & (slots_.size() - 1);
        slots_[slot] = static_cast<std::int32_t>(t);
      }
    }
    return true;
  }

 private:
  Poly* poly_ = nullptr;
  std::vector<std::uint64_t> hashes_;  // of each term's row
  std::vector<std::int32_t> slots_;
  std::size_t max_terms_ = 0, max_exponents_ = 0;
};

// One evaluation of one plan. Operations return false when the expansion passes the
// limits (reason() says which); that is a fallback, not an error.
class Engine {
 public:
  Engine(const Plan& plan, const ExactOptions& options, int pinned, double pinned_p)
      : plan_(plan), options_(options), pinned_(pinned), pinned_p_(pinned_p) {
    const std::size_t count = plan.variables.size();
    stamp_of_.assign(count, 0);
    in_factor_.assign(count, 0);
    up_.assign(count, 0);
    down_.assign(count, 0);
    union_find_.assign(count, 0);
    group_.assign(count, -1);
  }
  bool Evaluate(ExactSuccess& result);
  const std::string& reason() const { return reason_; }

 private:
  bool GiveUp(const std::string& why) {
    const PlanNode& node = plan_.nodes[current_];
    reason_ = fmt::format("{} at plan node {} ({})", why, current_,
                          node.label.empty() ? "unlabelled" : node.label);
    return false;
  }
  bool Spend(std::size_t work) {
    work_ += work;
    return work_ <= options_.max_work ||
           GiveUp(fmt::format("the expansion needs more than {} term operations "
                              "(ExactOptions::max_work)",
                              options_.max_work));
  }
  bool TooManyTerms() {
    return GiveUp(fmt::format("a factor would exceed {} terms (ExactOptions::max_terms)",
                              options_.max_terms));
  }
  // out = a * b; out may alias a or b. Products of canonical polynomials stay
  // canonical, so only sums are Compact()ed.
  bool Multiply(const Poly& a, const Poly& b, Poly& out);
  // out = the sum of the pieces, in one pass.
  bool Sum(const std::vector<Piece>& pieces, Poly& out);
  // out = y sum_{j<n} x^j and, when x_to_n, *x_to_n = x^n.
  bool Geometric(const Poly& x, int n, const Poly& y, Poly& out, Poly* x_to_n);
  bool Compact(Poly& poly);
  bool PowerOf(const Poly& a, int n, Poly& out);
  bool Expand(const Value& value, Poly& out);
  void ToValue(Poly poly, Value& value) const;
  Value LeafValue(int var, bool need_failure) const;
  bool CombineProduct(std::vector<Value>::iterator begin,
                      std::vector<Value>::iterator end, const int* leaf_begin,
                      const int* leaf_end, Value& out);
  bool Complete(PlanNodeId id, bool need_failure, std::size_t value_base,
                std::size_t leaf_base, Value& out);
  double LonePowerLog(int var, Exponent up, Exponent down) const;
  void MultiplyMoment(Scaled& x, int var, Exponent up, Exponent down) const;
  double LogExpectation(const Poly& poly);
  bool LogSquareExpectation(const Poly& poly, double& log_second);
  double LogSum() const;
  // Union-find over the variables stamped in this round.
  void Touch(int var) {
    if (stamp_of_[var] == stamp_) return;
    stamp_of_[var] = stamp_;
    up_[var] = down_[var] = 0;
    union_find_[var] = var;
    group_[var] = -1;
    touched_.push_back(var);
  }
  int Find(int var) {
    while (union_find_[var] != var)
      var = union_find_[var] = union_find_[union_find_[var]];
    return var;
  }

  const Plan& plan_;
  const ExactOptions& options_;
  const int pinned_;
  const double pinned_p_;
  PlanNodeId current_ = 0;
  std::string reason_;
  std::size_t work_ = 0;
  PolyBuilder builder_;
  std::vector<Exponent> lifted_a_, lifted_b_, row_;
  std::vector<double> dense_;
  std::vector<Scaled> scaled_;
  std::vector<Value> values_;   // finished children of the open frames, in order
  std::vector<int> leaf_vars_;  // leaf children of open sequences (success only)
  std::vector<std::uint32_t> stamp_of_, in_factor_;
  std::uint32_t stamp_ = 0;
  std::vector<Exponent> up_, down_;
  std::vector<int> union_find_, group_, touched_;
  std::vector<Poly> pending_;
  Poly compacted_;
};

bool Engine::Multiply(const Poly& a, const Poly& b, Poly& out) {
  if (a.terms() == 0 || b.terms() == 0) {
    out = Poly{};
    return true;
  }
  if (!Spend(a.terms() * b.terms())) return false;
  Vars vars;
  std::set_union(a.vars.begin(), a.vars.end(), b.vars.begin(), b.vars.end(),
                 std::back_inserter(vars));
  const std::size_t width = 2 * vars.size();
  Poly temporary;
  Poly& result = (&out == &a || &out == &b) ? temporary : out;
  if (a.terms() == 1 || b.terms() == 1) {
    // Times one term: every row shifts by the same exponents; none can merge.
    const Poly& one = a.terms() == 1 ? a : b;
    const Poly& many = a.terms() == 1 ? b : a;
    Lift(one, vars, row_);
    Lift(many, vars, result.exps);
    for (std::size_t k = 0; k < result.exps.size(); ++k)
      result.exps[k] += row_[k % width];
    result.coefs = many.coefs;
    for (double& coefficient : result.coefs) coefficient *= one.coefs[0];
    result.vars = vars;
  } else if (width == 2 && a.vars == b.vars && Canonical(a) && Canonical(b)) {
    // One variable, one degree each: the product is a convolution.
    const Exponent degree = a.exps[0] + a.exps[1] + b.exps[0] + b.exps[1];
    dense_.assign(degree + 1, 0.0);
    for (std::size_t i = 0; i < a.terms(); ++i) {
      double* shifted = dense_.data() + a.exps[2 * i];
      for (std::size_t j = 0; j < b.terms(); ++j)
        shifted[b.exps[2 * j]] += a.coefs[i] * b.coefs[j];
    }
    result.vars = vars;
    result.exps.clear();
    result.coefs.clear();
    result.exps.reserve(2 * degree + 2);
    result.coefs.reserve(degree + 1);
    for (Exponent up = 0; up <= degree; ++up) {
      if (dense_[up] == 0.0) continue;
      if (result.terms() == options_.max_terms) return TooManyTerms();
      result.exps.push_back(up);
      result.exps.push_back(degree - up);
      result.coefs.push_back(dense_[up]);
    }
  } else {
    Lift(a, vars, lifted_a_);
    Lift(b, vars, lifted_b_);
    builder_.Start(result, vars, options_.max_terms, 64 * options_.max_terms);
    row_.resize(width);
    for (std::size_t i = 0; i < a.terms(); ++i) {
      for (std::size_t j = 0; j < b.terms(); ++j) {
        for (std::size_t k = 0; k < width; ++k) {
          row_[k] = lifted_a_[i * width + k] + lifted_b_[j * width + k];
        }
        if (!builder_.Add(row_.data(), a.coefs[i] * b.coefs[j])) return TooManyTerms();
      }
    }
  }
  if (&result != &out) out = std::move(result);
  return true;
}

bool Engine::Sum(const std::vector<Piece>& pieces, Poly& out) {
  Vars vars;
  std::size_t terms = 0;
  for (const Piece& piece : pieces) {
    if (piece.poly != nullptr)
      vars.insert(vars.end(), piece.poly->vars.begin(), piece.poly->vars.end());
    for (const Power& power : piece.shift) vars.push_back(power.var);
    terms += piece.poly != nullptr ? piece.poly->terms() : 1;
  }
  std::sort(vars.begin(), vars.end());
  vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
  if (!Spend(terms)) return false;
  const std::size_t width = 2 * vars.size();
  std::vector<Exponent>& shift = lifted_b_;
  shift.resize(width);
  bool aliased = false;
  for (const Piece& piece : pieces) aliased = aliased || piece.poly == &out;
  Poly temporary;
  Poly& result = aliased ? temporary : out;
  builder_.Start(result, vars, options_.max_terms, 64 * options_.max_terms);
  for (const Piece& piece : pieces) {
    std::fill(shift.begin(), shift.end(), 0);
    for (const Power& power : piece.shift) {
      const std::size_t k =
          std::lower_bound(vars.begin(), vars.end(), power.var) - vars.begin();
      shift[2 * k] += power.up;
      shift[2 * k + 1] += power.down;
    }
    if (piece.poly == nullptr) {
      if (!builder_.Add(shift.data(), piece.scale)) return TooManyTerms();
      continue;
    }
    Lift(*piece.poly, vars, lifted_a_);
    for (std::size_t t = 0; t < piece.poly->terms(); ++t) {
      Exponent* row = lifted_a_.data() + t * width;
      for (std::size_t k = 0; k < width; ++k) row[k] += shift[k];
      if (!builder_.Add(row, piece.scale * piece.poly->coefs[t])) return TooManyTerms();
    }
  }
  if (aliased) out = std::move(result);
  return Compact(out);
}

bool Engine::Geometric(const Poly& x, int n, const Poly& y, Poly& out, Poly* x_to_n) {
  if (x.terms() <= 1) {  // x = c m: the pieces c^j m^j y, in one pass
    std::vector<Piece> pieces;
    double scale = 1.0;
    for (int j = 0; j < n && (j == 0 || x.terms() == 1);
         ++j, scale *= x.terms() == 1 ? x.coefs[0] : 0.0) {
      Piece& piece = pieces.emplace_back(Piece{&y, {}, scale});
      for (std::size_t l = 0; l < x.vars.size(); ++l) {
        const Exponent times = static_cast<Exponent>(j);
        piece.shift.push_back(
            {x.vars[l], x.exps[2 * l] * times, x.exps[2 * l + 1] * times});
      }
    }
    return (x_to_n == nullptr || PowerOf(x, n, *x_to_n)) && Sum(pieces, out);
  }
  std::vector<Poly> powers(1, Constant(1.0));
  powers.reserve(n + 1);
  for (int j = 1; j < n + (x_to_n != nullptr ? 1 : 0); ++j) {
    powers.emplace_back();
    if (!Multiply(powers[j - 1], x, powers[j])) return false;
  }
  std::vector<Piece> pieces;
  for (int j = 0; j < n; ++j) pieces.push_back(Piece{&powers[j], {}, 1.0});
  Poly sum;
  if (!Sum(pieces, sum) || !Multiply(y, sum, out)) return false;
  if (x_to_n != nullptr) *x_to_n = std::move(powers[n]);
  return true;
}

// The basis p^i (1-p)^j is redundant (p + (1 - p) = 1): sums of different degrees in a
// variable multiply out into ever more (i, j) pairs. For each variable whose degree
// varies over the terms that hold it, re-express them in the Bernstein basis of the
// largest degree D, p^i (1-p)^j = sum_{r<=D-d} C(D-d, r) p^{i+r} (1-p)^{j+D-d-r}
// (positive: still no cancellation); keep the result unless it has more terms. In
// one variable the constant is raised too, making the polynomial canonical (at most
// D + 1 terms) for the convolution path of Multiply.
bool Engine::Compact(Poly& poly) {
  const std::size_t width = poly.width();
  const bool univariate = poly.vars.size() == 1;
  for (std::size_t l = 0; l < poly.vars.size(); ++l) {
    Exponent low = std::numeric_limits<Exponent>::max(), high = 0;
    for (std::size_t t = 0; t < poly.terms(); ++t) {
      const Exponent degree = poly.row(t)[2 * l] + poly.row(t)[2 * l + 1];
      if (degree > 0 || univariate)
        low = std::min(low, degree), high = std::max(high, degree);
    }
    if (low >= high) continue;
    builder_.Start(compacted_, poly.vars, poly.terms(), poly.exps.size());
    bool smaller = true;
    for (std::size_t t = 0; t < poly.terms() && smaller; ++t) {
      row_.assign(poly.row(t), poly.row(t) + width);
      const Exponent degree = row_[2 * l] + row_[2 * l + 1];
      const Exponent raise = degree == 0 && !univariate ? 0 : high - degree;
      if (!Spend(raise + 1)) return false;
      row_[2 * l + 1] += raise;
      double binomial = 1.0;
      for (Exponent r = 0; r <= raise && smaller; ++r, ++row_[2 * l], --row_[2 * l + 1]) {
        smaller = builder_.Add(row_.data(), poly.coefs[t] * binomial);
        binomial = binomial * (raise - r) / (r + 1);
      }
    }
    if (smaller) std::swap(poly, compacted_);
  }
  return true;
}

bool Engine::PowerOf(const Poly& a, int n, Poly& out) {
  if (n <= 1) {
    out = n == 1 ? a : Constant(1.0);
    return true;
  }
  Poly half;  // a^n = (a^{n/2})^2 a^{n mod 2}
  return PowerOf(a, n / 2, half) && Multiply(half, half, out) &&
         (n % 2 == 0 || Multiply(out, a, out));
}

bool Engine::Expand(const Value& value, Poly& out) {
  Poly result = Constant(value.coefficient);
  for (const Power& power : value.monomial) {
    result.vars.push_back(power.var);
    result.exps.push_back(power.up);
    result.exps.push_back(power.down);
  }
  for (const Poly& factor : value.factors) {
    if (!Multiply(result, factor, result)) return false;
  }
  out = std::move(result);
  return true;
}

// A success polynomial as a Value: variables whose exponents are all zero dropped; a
// single term becomes the coefficient and the monomial.
void Engine::ToValue(Poly poly, Value& value) const {
  small_vector<std::size_t, 4> kept;
  for (std::size_t l = 0; l < poly.vars.size(); ++l) {
    for (std::size_t t = 0; t < poly.terms(); ++t) {
      if (poly.row(t)[2 * l] != 0 || poly.row(t)[2 * l + 1] != 0) {
        kept.push_back(l);
        break;
      }
    }
  }
  if (kept.size() < poly.vars.size()) {
    Poly pruned;
    for (std::size_t l : kept) pruned.vars.push_back(poly.vars[l]);
    for (std::size_t t = 0; t < poly.terms(); ++t) {
      for (std::size_t l : kept) {
        pruned.exps.push_back(poly.row(t)[2 * l]);
        pruned.exps.push_back(poly.row(t)[2 * l + 1]);
      }
    }
    pruned.coefs = std::move(poly.coefs);
    poly = std::move(pruned);
  }
  value = Value{};
  if (poly.terms() != 1) {
    value.factors.push_back(std::move(poly));
    return;
  }
  value.coefficient = poly.coefs[0];
  for (std::size_t l = 0; l < poly.vars.size(); ++l) {
    value.monomial.push_back({poly.vars[l], poly.exps[2 * l], poly.exps[2 * l + 1]});
  }
}

Value Engine::LeafValue(int var, bool need_failure) const {
  Value value;
  value.monomial.push_back({var, 1, 0});
  if (need_failure) value.failure = Monomial(var, 0, 1);
  return value;
}

// The product of the children's successes: lone exponents add up per variable;
// factors that share a variable, directly or through others, are multiplied; lone
// exponents of a variable inside a factor are absorbed into it.
bool Engine::CombineProduct(std::vector<Value>::iterator begin,
                            std::vector<Value>::iterator end, const int* leaf_begin,
                            const int* leaf_end, Value& out) {
  ++stamp_;
  touched_.clear();
  pending_.clear();
  out = Value{};
  for (const int* leaf = leaf_begin; leaf != leaf_end; ++leaf) {
    Touch(*leaf);
    ++up_[*leaf];
  }
  for (auto child = begin; child != end; ++child) {
    out.coefficient *= child->coefficient;
    for (const Power& power : child->monomial) {
      Touch(power.var);
      up_[power.var] += power.up;
      down_[power.var] += power.down;
    }
    for (Poly& factor : child->factors) {
      for (int var : factor.vars) {
        Touch(var);
        in_factor_[var] = stamp_;
        union_find_[Find(var)] = Find(factor.vars.front());
      }
      pending_.push_back(std::move(factor));
    }
  }
  std::vector<Poly>& groups = out.factors;
  groups.reserve(pending_.size());
  for (Poly& factor : pending_) {
    int& group = group_[Find(factor.vars.front())];
    if (group < 0) {
      group = static_cast<int>(groups.size());
      groups.push_back(std::move(factor));
    } else if (!Multiply(groups[group], factor, groups[group])) {
      return false;
    }
  }
  std::sort(touched_.begin(), touched_.end());
  for (int var : touched_) {
    if (up_[var] == 0 && down_[var] == 0) continue;
    if (in_factor_[var] != stamp_) {
      out.monomial.push_back({var, up_[var], down_[var]});
      continue;
    }
    Poly& factor = groups[group_[Find(var)]];
    const std::size_t l = std::lower_bound(factor.vars.begin(), factor.vars.end(), var) -
                          factor.vars.begin();
    for (std::size_t t = 0; t < factor.terms(); ++t) {
      factor.exps[t * factor.width() + 2 * l] += up_[var];
      factor.exps[t * factor.width() + 2 * l + 1] += down_[var];
    }
  }
  return true;
}

// The value of node `id` from its children's, values_[value_base...] (and, for a
// sequence, the leaves leaf_vars_[leaf_base...]).
bool Engine::Complete(PlanNodeId id, bool need_failure, std::size_t value_base,
                      std::size_t leaf_base, Value& out) {
  current_ = id;
  const PlanNode& node = plan_.nodes[id];
  const auto children = values_.begin() + static_cast<std::ptrdiff_t>(value_base);
  switch (node.kind) {
    case PlanNode::Kind::kLeaf:
      out = LeafValue(node.variable, need_failure);
      return true;
    case PlanNode::Kind::kChoose:
      out = std::move(*children);
      return true;
    case PlanNode::Kind::kSequence: {
      Poly failure;  // F = F1 + S1 F2 + S1 S2 F3 + ...
      if (need_failure) {
        std::vector<Poly> products;
        products.reserve(values_.end() - children);
        std::vector<Piece> pieces;
        Poly prefix = Constant(1.0), success;
        for (auto child = children; child != values_.end(); ++child) {
          if (!Multiply(prefix, child->failure, products.emplace_back()) ||
              (child + 1 != values_.end() &&
               (!Expand(*child, success) || !Multiply(prefix, success, prefix)))) {
            return false;
          }
          pieces.push_back(Piece{&products.back(), {}, 1.0});
        }
        if (!Sum(pieces, failure)) return false;
      }
      if (!CombineProduct(children, values_.end(), leaf_vars_.data() + leaf_base,
                          leaf_vars_.data() + leaf_vars_.size(), out)) {
        return false;
      }
      out.failure = std::move(failure);
      return true;
    }
    case PlanNode::Kind::kIf: {
      if (node.decided) {
        out = std::move(*children);
        return true;
      }
      // S = q S_then + (1 - q) S_else; F alike.
      const Power holds{node.condition, 1, 0}, fails{node.condition, 0, 1};
      Poly then_part, else_part, success;
      if (!Expand(children[0], then_part) || !Expand(children[1], else_part) ||
          !Sum({{&then_part, {holds}, 1.0}, {&else_part, {fails}, 1.0}}, success)) {
        return false;
      }
      ToValue(std::move(success), out);
      return !need_failure || Sum({{&children[0].failure, {holds}, 1.0},
                                   {&children[1].failure, {fails}, 1.0}},
                                  out.failure);
    }
    case PlanNode::Kind::kRetry: {
      // S = S_b sum_{j<k} F_b^j, F = F_b^k.
      Poly body, success;
      if (!Expand(*children, body) ||
          !Geometric(children->failure, node.count, body, success,
                     need_failure ? &out.failure : nullptr)) {
        return false;
      }
      Poly failure = std::move(out.failure);
      ToValue(std::move(success), out);
      out.failure = std::move(failure);
      return true;
    }
    case PlanNode::Kind::kRepeat: {
      // S = S_b^n, factor by factor; F = F_b sum_{j<n} S_b^j.
      const Value& body = *children;
      const int n = node.count;
      out = Value{};  // n = 0: S = 1, F = 0 (and no factor may be a bare constant)
      if (n == 0) return true;
      out.coefficient = std::pow(body.coefficient, n);
      for (const Power& power : body.monomial) {
        out.monomial.push_back({power.var, power.up * static_cast<Exponent>(n),
                                power.down * static_cast<Exponent>(n)});
      }
      for (const Poly& factor : body.factors) {
        if (!PowerOf(factor, n, out.factors.emplace_back())) return false;
      }
      Poly success;
      return !need_failure || (Expand(body, success) &&
                               Geometric(success, n, body.failure, out.failure, nullptr));
    }
  }
  return GiveUp("an unknown node kind");
}

double Engine::LonePowerLog(int var, Exponent up, Exponent down) const {
  if (var == pinned_) {  // a point mass; 0 * log(0) = 0
    return (up == 0 ? 0.0 : up * std::log(pinned_p_)) +
           (down == 0 ? 0.0 : down * std::log1p(-pinned_p_));
  }
  const BetaBernoulli& beta = plan_.variables[var].beta;
  return LogBetaMoment(beta.alpha(), beta.beta(), up, down);
}

void Engine::MultiplyMoment(Scaled& x, int var, Exponent up, Exponent down) const {
  if (var == pinned_ || up + down > kSmallMoment) {
    x.MultiplyLog(LonePowerLog(var, up, down));
    return;
  }
  const BetaBernoulli& beta = plan_.variables[var].beta;
  const double a = beta.alpha(), b = beta.beta(), s = beta.strength();
  for (Exponent l = 0; l < up; ++l) x.Multiply((a + l) / (s + l));
  for (Exponent l = 0; l < down; ++l) x.Multiply((b + l) / (s + up + l));
}

// log E[poly] (-infinity for zero), summed in the scaled domain. A canonical
// polynomial in one variable by M(i + 1, D - i - 1) = M(i, D - i) (a + i) / (b + D - i -
// 1).
double Engine::LogExpectation(const Poly& poly) {
  scaled_.clear();
  if (poly.vars.size() == 1 && poly.vars[0] != pinned_ && Canonical(poly)) {
    const BetaBernoulli& beta = plan_.variables[poly.vars[0]].beta;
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

// log E[poly^2]: small polynomials pair by pair, without forming the square.
bool Engine::LogSquareExpectation(const Poly& poly, double& log_second) {
  if (poly.terms() > 64 || (poly.vars.size() == 1 && Canonical(poly))) {
    Poly square;
    if (!Multiply(poly, poly, square)) return false;
    log_second = LogExpectation(square);
    return true;
  }
  if (!Spend(poly.terms() * (poly.terms() + 1) / 2)) return false;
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

double Engine::LogSum() const {
  long largest = std::numeric_limits<long>::min();
  for (const Scaled& term : scaled_) {
    if (term.mantissa > 0.0) largest = std::max(largest, term.exponent);
  }
  if (largest == std::numeric_limits<long>::min())
    return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const Scaled& term : scaled_) {
    sum += std::ldexp(term.mantissa,
                      static_cast<int>(std::max(term.exponent - largest, -2000L)));
  }
  return std::log(sum) + static_cast<double>(largest) * kLn2;
}

// The node kinds' running children [first, last): both branches of an uncertain if,
// the chosen alternative, the decided branch, all children otherwise.
std::pair<std::size_t, std::size_t> Running(const PlanNode& node) {
  if (node.kind == PlanNode::Kind::kIf && node.decided)
    return {*node.decided ? 0 : 1, *node.decided ? 1 : 2};
  if (node.kind == PlanNode::Kind::kChoose) {
    return {static_cast<std::size_t>(node.chosen),
            static_cast<std::size_t>(node.chosen) + 1};
  }
  return {0, node.children.size()};
}

bool Engine::Evaluate(ExactSuccess& result) {
  struct Frame {  // post-order with an explicit stack: no recursion
    PlanNodeId id;
    std::size_t next;
    bool need_failure;
    std::size_t value_base, leaf_base;
  };
  std::vector<Frame> frames = {
      {plan_.root, Running(plan_.nodes[plan_.root]).first, false, 0, 0}};
  while (!frames.empty()) {
    Frame& frame = frames.back();
    const PlanNode& node = plan_.nodes[frame.id];
    if (frame.next < Running(node).second) {
      const PlanNodeId child = node.children[frame.next++];
      const PlanNode& child_node = plan_.nodes[child];
      const bool need = node.kind == PlanNode::Kind::kRetry || frame.need_failure;
      if (child_node.kind != PlanNode::Kind::kLeaf) {
        frames.push_back(
            {child, Running(child_node).first, need, values_.size(), leaf_vars_.size()});
      } else if (node.kind == PlanNode::Kind::kSequence && !need) {
        leaf_vars_.push_back(child_node.variable);
      } else {
        values_.push_back(LeafValue(child_node.variable, need));
      }
      continue;
    }
    Value value;
    if (!Complete(frame.id, frame.need_failure, frame.value_base, frame.leaf_base,
                  value)) {
      return false;
    }
    values_.resize(frame.value_base);
    leaf_vars_.resize(frame.leaf_base);
    frames.pop_back();
    values_.push_back(std::move(value));
  }
  // E[S] = c prod E[lone powers] prod E[F]; E[S^2] = c^2 prod E[lone powers^2] prod
  // E[F^2].
  const Value& root = values_.back();
  current_ = plan_.root;
  double log_mean = std::log(root.coefficient), log_second = 2.0 * log_mean;
  for (const Power& power : root.monomial) {
    log_mean += LonePowerLog(power.var, power.up, power.down);
    log_second += LonePowerLog(power.var, 2 * power.up, 2 * power.down);
  }
  result.factors = root.monomial.size() + root.factors.size();
  result.terms = root.monomial.size();
  for (const Poly& factor : root.factors) {
    double log_square = 0.0;
    if (!LogSquareExpectation(factor, log_square)) return false;
    result.terms += factor.terms();
    log_mean += LogExpectation(factor);
    log_second += log_square;
  }
  result.mean = std::exp(log_mean);
  result.second_moment = std::exp(log_second);
  return true;
}

// Counts node occurrences (every child, running or not) and the depth; bounds the
// degree of S (sum of exponents over the running branches).
Result<double> CheckSize(const Plan& plan, const ExactOptions& options) {
  struct Frame {
    PlanNodeId id;
    std::size_t next;
    double degree;
  };
  std::vector<Frame> frames = {{plan.root, 0, 0.0}};
  std::size_t occurrences = 1, depth = 1;
  while (true) {
    Frame& frame = frames.back();
    const PlanNode& node = plan.nodes[frame.id];
    if (frame.next < node.children.size()) {
      if (++occurrences > options.max_nodes) {
        return MakeError(
            ErrorCode::kLimitExceeded,
            fmt::format("the plan has more than {} node occurrences (its {} nodes, "
                        "each use of a shared node counted), the limit "
                        "ExactOptions::max_nodes",
                        options.max_nodes, plan.nodes.size()));
      }
      frames.push_back({node.children[frame.next++], 0, 0.0});
      depth = std::max(depth, frames.size());
      continue;
    }
    double degree = frame.degree;
    if (node.kind == PlanNode::Kind::kLeaf) degree = 1.0;
    if (node.kind == PlanNode::Kind::kIf && !node.decided) degree += 1.0;
    if (node.kind == PlanNode::Kind::kRetry || node.kind == PlanNode::Kind::kRepeat)
      degree *= node.count;
    frames.pop_back();
    if (frames.empty()) {
      if (depth > static_cast<std::size_t>(options.max_depth)) {
        return MakeError(ErrorCode::kLimitExceeded,
                         fmt::format("the plan is {} nodes deep, deeper than the limit "
                                     "ExactOptions::max_depth = {}",
                                     depth, options.max_depth));
      }
      return degree;
    }
    Frame& parent = frames.back();
    const PlanNode& parent_node = plan.nodes[parent.id];
    const auto [first, last] = Running(parent_node);
    if (parent.next - 1 < first || parent.next - 1 >= last) continue;
    const bool sum = parent_node.kind == PlanNode::Kind::kSequence;
    const bool max = parent_node.kind == PlanNode::Kind::kIf && !parent_node.decided;
    parent.degree = sum   ? parent.degree + degree
                    : max ? std::max(parent.degree, degree)
                          : degree;
  }
}

Result<ExactSuccess> Compute(const Plan& plan, int pinned, double pinned_p,
                             const ExactOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = plan.Validate(); !valid) return std::unexpected(valid.error());
  Result<double> degree = CheckSize(plan, options);
  if (!degree) return std::unexpected(degree.error());
  ExactSuccess result;
  if (2.0 * *degree > kMaxDegree) {
    result.reason = fmt::format(
        "the success polynomial has degree up to {:g}, beyond the "
        "exact engine's {:g}",
        *degree, kMaxDegree / 2.0);
    return result;
  }
  Engine engine(plan, options, pinned, pinned_p);
  if (!engine.Evaluate(result)) {
    result = ExactSuccess{};
    result.reason = engine.reason();
    return result;
  }
  // Sums of positive terms: only rounding can carry the moments past their bounds
  // 0 <= E[S]^2 <= E[S^2] <= E[S] <= 1; more than a tiny tolerance would be a bug.
  constexpr double kTolerance = 1e-9;
  const double mean = result.mean, second = result.second_moment;
  if (!std::isfinite(mean) || !std::isfinite(second) || mean > 1.0 + kTolerance ||
      second > mean + kTolerance || second < mean * mean - kTolerance) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("exact plan moments out of range: E[S] = {}, E[S^2] = {}", mean,
                    second));
  }
  result.mean = std::clamp(mean, 0.0, 1.0);
  result.second_moment = std::clamp(second, result.mean * result.mean, result.mean);
  result.exact = true;
  return result;
}

}  // namespace

Result<void> ExactOptions::Validate() const {
  if (max_terms < 1 || max_depth < 1 || max_nodes < 1 || max_work < 1) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("exact options: max_terms {}, max_depth {}, max_nodes {} and "
                    "max_work {} must all be at least 1",
                    max_terms, max_depth, max_nodes, max_work));
  }
  return Ok();
}

double ExactSuccess::variance() const {
  return std::max(0.0, second_moment - mean * mean);
}

BetaBernoulli ExactSuccess::MomentMatched() const {
  constexpr double kEdge = 1e-12;
  return BetaBernoulli::MomentMatched(std::clamp(mean, kEdge, 1.0 - kEdge), variance());
}

Result<ExactSuccess> ComputeExactSuccess(const Plan& plan, const ExactOptions& options) {
  return Compute(plan, -1, 0.0, options);
}

Result<ExactSuccess> ComputeExactSuccessWith(const Plan& plan, int variable,
                                             double pinned_p,
                                             const ExactOptions& options) {
  if (variable < 0 || variable >= static_cast<int>(plan.variables.size())) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("pinned variable {} out of range: the plan has {} variables",
                    variable, plan.variables.size()));
  }
  if (auto valid =
          ValidateProbability(pinned_p, fmt::format("pinned p of variable {}", variable));
      !valid) {
    return std::unexpected(valid.error());
  }
  return Compute(plan, variable, pinned_p, options);
}

}  // namespace selfassess
