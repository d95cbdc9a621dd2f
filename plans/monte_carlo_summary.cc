#include "plans/monte_carlo_summary.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace selfassess::internal {
namespace {

// Puts the order statistics of the sorted `ranks` (offsets from `base`, all within
// [first, last)) in place: nth_element at the middle rank, then each side.
void SelectRanks(double* first, double* last, const std::size_t* rank_first,
                 const std::size_t* rank_last, double* base) {
  if (rank_first == rank_last) return;
  const std::size_t* middle = rank_first + (rank_last - rank_first) / 2;
  double* nth = base + *middle;
  std::nth_element(first, nth, last);
  SelectRanks(first, nth, rank_first, middle, base);
  SelectRanks(nth + 1, last, middle + 1, rank_last, base);
}

// The order statistics x_(r) at the sorted, distinct `ranks` (x is reordered). A large
// sample first brackets each rank between two order statistics of a stride subsample
// of n / 64, +-4 sd of the subsample rank (Floyd & Rivest 1975), collects the elements
// inside each bracket in one branch-free pass and selects among them; a bracket that
// misses or overflows (a chance near 1e-4) falls back to selecting in the whole sample.
std::vector<double> OrderStatistics(std::span<double> x,
                                    const std::vector<std::size_t>& ranks) {
  const std::size_t n = x.size();
  const std::size_t m = std::min<std::size_t>(n / 64, 16384);
  std::vector<double> values(ranks.size());
  const auto select = [&](std::span<double> v, const std::vector<std::size_t>& local,
                          std::size_t first_value) {
    SelectRanks(v.data(), v.data() + v.size(), local.data(), local.data() + local.size(),
                v.data());
    for (std::size_t t = 0; t < local.size(); ++t) values[first_value + t] = v[local[t]];
  };
  struct Bracket {
    double low, high;
    double lo_rank, hi_rank;           // in the subsample
    std::size_t first_rank, end_rank;  // indices into ranks
    std::size_t below = 0, count = 0;
    std::vector<double> inside = {};  // capacity + 1 slots (the last one is scratch)
  };
  std::vector<Bracket> brackets;
  bool bracketed = n >= 64 * 1024;
  if (bracketed) {
    std::vector<double> sample(m);
    for (std::size_t i = 0; i < m; ++i) sample[i] = x[i * (n / m)];
    std::sort(sample.begin(), sample.end());
    const double size = static_cast<double>(m);
    for (std::size_t t = 0; t < ranks.size(); ++t) {
      const double q = (static_cast<double>(ranks[t]) + 0.5) / static_cast<double>(n);
      const double margin = 4.0 * std::sqrt(size * q * (1.0 - q)) + 4.0;
      const double lo = std::max(-1.0, std::floor(q * size - margin));
      const double hi = std::min(size, std::ceil(q * size + margin));
      const double low = lo < 0 ? -HUGE_VAL : sample[static_cast<std::size_t>(lo)];
      const double high = hi >= size ? HUGE_VAL : sample[static_cast<std::size_t>(hi)];
      if (!brackets.empty() && low <= brackets.back().high) {
        brackets.back().high = std::max(brackets.back().high, high);
        brackets.back().hi_rank = hi;
        brackets.back().end_rank = t + 1;
      } else {
        brackets.push_back(Bracket{low, high, lo, hi, t, t + 1});
      }
    }
    for (Bracket& bracket : brackets) {  // the expected count and a generous margin
      const double expected = (bracket.hi_rank - bracket.lo_rank + 1) / size * n;
      bracket.inside.resize(static_cast<std::size_t>(1.25 * expected) + 4096 + 1);
    }
    for (std::size_t i = 0; i < n && bracketed; ++i) {
      const double v = x[i];
      for (Bracket& bracket : brackets) {
        bracket.below += v < bracket.low;
        bracket.inside[bracket.count] = v;
        bracket.count += (v >= bracket.low) & (v <= bracket.high);
        bracketed = bracketed && bracket.count + 1 < bracket.inside.size();
      }
    }
  }
  for (std::size_t b = 0; bracketed && b < brackets.size(); ++b) {
    Bracket& bracket = brackets[b];
    std::vector<std::size_t> local;
    for (std::size_t t = bracket.first_rank; t < bracket.end_rank && bracketed; ++t) {
      bracketed = ranks[t] >= bracket.below && ranks[t] - bracket.below < bracket.count;
      local.push_back(ranks[t] - bracket.below);
    }
    if (bracketed)
      select(std::span<double>(bracket.inside.data(), bracket.count), local,
             bracket.first_rank);
  }
  if (!bracketed) select(x, ranks, 0);
  return values;
}

}  // namespace

void Moments::Add(double nb, const ShiftedSums& sums) {
  if (nb == 0.0) return;
  const double d = sums.s1 / nb;  // block mean - shift
  const double b2 = std::max(0.0, sums.s2 - sums.s1 * d);
  const double b3 = sums.s3 - 3.0 * d * sums.s2 + 2.0 * nb * d * d * d;
  const double b4 =
      sums.s4 - 4.0 * d * sums.s3 + 6.0 * d * d * sums.s2 - 3.0 * nb * d * d * d * d;
  const double na = n;
  const double total = na + nb;
  const double delta = (sums.shift + d) - mean;
  const double delta2 = delta * delta;
  m4 += b4 +
        delta2 * delta2 * na * nb * (na * na - na * nb + nb * nb) /
            (total * total * total) +
        6.0 * delta2 * (na * na * b2 + nb * nb * m2) / (total * total) +
        4.0 * delta * (na * b3 - nb * m3) / total;
  m3 += b3 + delta2 * delta * na * nb * (na - nb) / (total * total) +
        3.0 * delta * (na * b2 - nb * m2) / total;
  m2 += b2 + delta2 * na * nb / total;
  mean += delta * nb / total;
  n = total;
}

MonteCarloFigure Moments::Mean() const {
  if (n == 0.0) return {};
  return {mean, n > 1.0 ? std::sqrt(m2 / (n - 1.0) / n) : 0.0};
}

MonteCarloFigure Moments::Variance() const {
  if (n < 2.0) return {};
  const double spread = m2 / n;
  return {m2 / (n - 1.0), std::sqrt(std::max(0.0, m4 / n - spread * spread) / n)};
}

MonteCarloFigure Proportion(uint64_t hits, std::size_t n) {
  const double p = static_cast<double>(hits) / static_cast<double>(n);
  return {p, std::sqrt(p * (1.0 - p) / static_cast<double>(n))};
}

// The quantile figures of `durations` (reordered by the selection).
std::vector<std::pair<double, MonteCarloFigure>> Quantiles(
    std::span<double> durations, const std::vector<double>& levels) {
  const std::size_t n = durations.size();
  std::vector<std::size_t> ranks;
  const auto ranks_of = [n](double q) {
    const double h = static_cast<double>(n - 1) * q;
    const auto lower = static_cast<std::size_t>(std::floor(h));
    const auto j = static_cast<std::size_t>(std::llround(h));
    const auto k = static_cast<std::size_t>(
        std::ceil(std::sqrt(static_cast<double>(n) * q * (1.0 - q))));
    return std::array<std::size_t, 4>{lower, std::min(lower + 1, n - 1),
                                      j > k ? j - k : 0, std::min(n - 1, j + k)};
  };
  for (double q : levels) {
    for (std::size_t rank : ranks_of(q)) ranks.push_back(rank);
  }
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  const std::vector<double> values = OrderStatistics(durations, ranks);
  const auto at = [&](std::size_t rank) {
    return values[std::lower_bound(ranks.begin(), ranks.end(), rank) - ranks.begin()];
  };
  std::vector<std::pair<double, MonteCarloFigure>> figures;
  for (double q : levels) {
    const auto [lower, upper, interval_low, interval_high] = ranks_of(q);
    const double fraction = static_cast<double>(n - 1) * q - static_cast<double>(lower);
    figures.emplace_back(q,
                         MonteCarloFigure{at(lower) + fraction * (at(upper) - at(lower)),
                                          0.5 * (at(interval_high) - at(interval_low))});
  }
  return figures;
}

}  // namespace selfassess::internal
