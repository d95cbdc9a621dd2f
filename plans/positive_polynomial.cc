#include "plans/positive_polynomial.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <utility>
#include <vector>

namespace selfassess::internal {
namespace {

// The convolution paths hold a dense array of degree + 1 coefficients; beyond this
// degree (a few sparse terms of a huge degree) the hashed builder is used instead.
constexpr Exponent kMaxDenseDegree = Exponent{1} << 22;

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

}  // namespace

bool Poly::IsCanonical() const {
  for (std::size_t t = 1; t < terms(); ++t) {
    for (std::size_t k = 0; k < width(); k += 2) {
      if (row(t)[k] + row(t)[k + 1] != row(0)[k] + row(0)[k + 1]) return false;
    }
  }
  return true;
}

void DropUnusedVariables(Poly& poly) {
  SmallPodVector<std::size_t, 4> kept;
  for (std::size_t l = 0; l < poly.vars.size(); ++l) {
    for (std::size_t t = 0; t < poly.terms(); ++t) {
      if (poly.row(t)[2 * l] != 0 || poly.row(t)[2 * l + 1] != 0) {
        kept.push_back(l);
        break;
      }
    }
  }
  if (kept.size() == poly.vars.size()) return;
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

void MultiplyByPower(Poly& poly, const Power& power) {
  const std::size_t l =
      std::lower_bound(poly.vars.begin(), poly.vars.end(), power.var) - poly.vars.begin();
  for (std::size_t t = 0; t < poly.terms(); ++t) {
    poly.exps[t * poly.width() + 2 * l] += power.up;
    poly.exps[t * poly.width() + 2 * l + 1] += power.down;
  }
}


void PolyBuilder::Start(Poly& target, const Vars& vars, std::size_t max_terms,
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

bool PolyBuilder::Add(const Exponent* row, double coefficient) {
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

bool PolyArithmetic::Multiply(const Poly& a, const Poly& b, Poly& out) {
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
  } else if (width == 2 && a.vars == b.vars && a.IsCanonical() && b.IsCanonical() &&
             a.exps[0] + a.exps[1] + b.exps[0] + b.exps[1] < kMaxDenseDegree) {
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
      if (result.terms() == max_terms_) return TooManyTerms();
      result.exps.push_back(up);
      result.exps.push_back(degree - up);
      result.coefs.push_back(dense_[up]);
    }
  } else {
    Lift(a, vars, lifted_a_);
    Lift(b, vars, lifted_b_);
    builder_.Start(result, vars, max_terms_, 64 * max_terms_);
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

bool PolyArithmetic::CanMultiplyUnivariate(std::span<const Poly* const> factors) {
  if (factors.empty()) return false;
  std::uint64_t degree = 0;
  for (const Poly* factor : factors) {
    if (factor->vars.size() != 1 || factor->vars[0] != factors[0]->vars[0] ||
        factor->terms() == 0 || !factor->IsCanonical()) {
      return false;
    }
    degree += factor->exps[0] + factor->exps[1];
  }
  return degree < kMaxDenseDegree;
}

bool PolyArithmetic::MultiplyUnivariate(std::span<const Poly* const> factors, Poly& out) {
  Exponent degree = 0;
  for (const Poly* factor : factors) degree += factor->exps[0] + factor->exps[1];
  // The partial products' supports only grow, so the limit on terms is checked once,
  // on the last; the work is charged pair by pair as in Multiply.
  dense_.assign(degree + 1, 0.0);
  next_.assign(degree + 1, 0.0);
  Exponent current = factors[0]->exps[0] + factors[0]->exps[1];
  for (std::size_t t = 0; t < factors[0]->terms(); ++t)
    dense_[factors[0]->exps[2 * t]] = factors[0]->coefs[t];
  std::size_t support = factors[0]->terms();
  for (std::size_t f = 1; f < factors.size(); ++f) {
    const Poly& b = *factors[f];
    if (!Spend(support * b.terms())) return false;
    const Exponent added = b.exps[0] + b.exps[1];
    std::fill(next_.begin(), next_.begin() + current + added + 1, 0.0);
    for (Exponent up = 0; up <= current; ++up) {
      const double x = dense_[up];
      if (x == 0.0) continue;
      for (std::size_t j = 0; j < b.terms(); ++j)
        next_[up + b.exps[2 * j]] += x * b.coefs[j];
    }
    current += added;
    std::swap(dense_, next_);
    support = 0;
    for (Exponent up = 0; up <= current; ++up) support += dense_[up] != 0.0;
  }
  if (support > max_terms_) return TooManyTerms();
  out.vars = factors[0]->vars;
  out.exps.clear();
  out.coefs.clear();
  out.exps.reserve(2 * support);
  out.coefs.reserve(support);
  for (Exponent up = 0; up <= degree; ++up) {
    if (dense_[up] == 0.0) continue;
    out.exps.push_back(up);
    out.exps.push_back(degree - up);
    out.coefs.push_back(dense_[up]);
  }
  return true;
}

bool PolyArithmetic::Sum(std::span<const Piece> pieces, Poly& out) {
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
  builder_.Start(result, vars, max_terms_, 64 * max_terms_);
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

bool PolyArithmetic::Geometric(const Poly& x, int n, const Poly& y, Poly& out,
                               Poly* x_to_n) {
  std::vector<Piece>& pieces = pieces_;
  pieces.clear();
  if (x.terms() <= 1) {  // x = c m: the pieces c^j m^j y, in one pass
    double scale = 1.0;
    for (int j = 0; j < n && (j == 0 || x.terms() == 1);
         ++j, scale *= x.terms() == 1 ? x.coefs[0] : 0.0) {
      Piece& piece = pieces.emplace_back(Piece{&y, {}, scale});
      // A zero x (no terms) may still list variables but has no exponents to read:
      // only its j = 0 piece, y itself, is taken.
      if (x.terms() == 0) continue;
      for (std::size_t l = 0; l < x.vars.size(); ++l) {
        const Exponent times = static_cast<Exponent>(j);
        piece.shift.push_back(
            {x.vars[l], x.exps[2 * l] * times, x.exps[2 * l + 1] * times});
      }
    }
    return (x_to_n == nullptr || PowerOf(x, n, *x_to_n)) && Sum(pieces, out);
  }
  std::vector<Poly>& powers = powers_;
  const std::size_t count = static_cast<std::size_t>(n) + (x_to_n != nullptr ? 1 : 0);
  // Kept between calls: no reallocation. n >= 1 (a retry or a repeat count).
  if (powers.size() < std::max<std::size_t>(count, 1))
    powers.resize(std::max<std::size_t>(count, 1));
  powers[0] = Constant(1.0);
  for (std::size_t j = 1; j < count; ++j) {
    if (!Multiply(powers[j - 1], x, powers[j])) return false;
  }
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
bool PolyArithmetic::Compact(Poly& poly) {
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

bool PolyArithmetic::PowerOf(const Poly& a, int n, Poly& out) {
  if (n <= 1) {
    out = n == 1 ? a : Constant(1.0);
    return true;
  }
  Poly half;  // a^n = (a^{n/2})^2 a^{n mod 2}
  return PowerOf(a, n / 2, half) && Multiply(half, half, out) &&
         (n % 2 == 0 || Multiply(out, a, out));
}

bool PolyArithmetic::Spend(std::size_t work) {
  work_ += work;
  if (work_ <= max_work_) return true;
  failure_ = Failure::kTooMuchWork;
  return false;
}

}  // namespace selfassess::internal
