// Empirical-Bayes fits over 1,000 sibling cells (target: <= 100 ms per fit; the issue's
// budget). Data are seeded: p_c ~ Beta(0.7 * 8, 0.3 * 8), n_c ~ Uniform{2, ..., 30}.
// Integer counts repeat, so the fit evaluates each distinct (s, f) once; the fractional
// variant (decayed experience, every cell distinct) is the worst case.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "estimators/empirical_bayes.h"

namespace selfassess {
namespace {

std::vector<BinomialCounts> SimulateCells(int cell_count, bool fractional) {
  std::mt19937_64 rng(4242);
  std::uniform_int_distribution<int> trials_distribution(2, 30);
  std::uniform_real_distribution<double> decay(0.5, 1.0);
  std::vector<BinomialCounts> cells;
  for (int c = 0; c < cell_count; ++c) {
    double x = std::gamma_distribution<double>(0.7 * 8.0, 1.0)(rng);
    double y = std::gamma_distribution<double>(0.3 * 8.0, 1.0)(rng);
    int trials = trials_distribution(rng);
    int successes = std::binomial_distribution<int>(trials, x / (x + y))(rng);
    double weight = fractional ? decay(rng) : 1.0;
    cells.push_back({weight * successes, weight * (trials - successes)});
  }
  return cells;
}

void BM_FitConcentration(benchmark::State& state) {
  const std::vector<BinomialCounts> cells =
      SimulateCells(static_cast<int>(state.range(0)), state.range(1) != 0);
  int iterations = 0;
  for (auto _ : state) {
    auto fit = FitConcentration(cells, 0.7);
    benchmark::DoNotOptimize(fit);
    iterations = fit->iterations;
  }
  state.counters["lbfgs_iterations"] = iterations;
}
BENCHMARK(BM_FitConcentration)
    ->ArgNames({"cells", "fractional"})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

void BM_FitMeanAndConcentration(benchmark::State& state) {
  const std::vector<BinomialCounts> cells =
      SimulateCells(static_cast<int>(state.range(0)), state.range(1) != 0);
  int iterations = 0;
  for (auto _ : state) {
    auto fit = FitMeanAndConcentration(cells, std::nullopt);
    benchmark::DoNotOptimize(fit);
    iterations = fit->iterations;
  }
  state.counters["lbfgs_iterations"] = iterations;
}
BENCHMARK(BM_FitMeanAndConcentration)
    ->ArgNames({"cells", "fractional"})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace selfassess

BENCHMARK_MAIN();
