// Query latency of one cell with data (the budget: median <= 20 us for the mean,
// the 90% interval and the duration quantiles 0.1/0.5/0.9). The Nao library
// (nao/library/nao.yaml) with a seeded session's worth of experience: 300 runs of
// raise(arms) on three floors, 40 each of raise(leftarm) and raise(rightarm) (so the
// action-level pooling of raise/1 is live), and lower(arms), look(...) alongside.
// `censored` adds a few time-outs and cancellations (right-censored durations), which
// turn the duration estimate into a censored fit. scripts/run-benchmarks reports the
// medians; nothing here asserts a timing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/nao_library_path.h"
#include "estimators/duration_estimator.h"
#include "estimators/success_estimator.h"
#include "model/action_library.h"
#include "model/context.h"
#include "model/performance_model.h"
#include "model/signature.h"
#include "model/term.h"

namespace selfassess {
namespace {

// One recorded kind of experience: `runs` of `signature` in `context`.
struct Stratum {
  const char* signature;
  const char* context;  // one "name=value" feature, or "" for the empty context
  int runs;
  double success_probability;
  double median_s;  // of successful runs; failures stop at about half way
};

constexpr Stratum kStrata[] = {
    {"raise(arms)", "floor=carpet", 120, 0.78, 1.45},
    {"raise(arms)", "floor=tile", 100, 0.93, 1.27},
    {"raise(arms)", "floor=wood", 60, 0.88, 1.30},
    {"raise(arms)", "", 20, 0.90, 1.30},
    {"raise(leftarm)", "floor=tile", 40, 0.95, 1.20},
    {"raise(rightarm)", "floor=tile", 40, 0.85, 1.22},
    {"lower(arms)", "floor=carpet", 120, 0.90, 1.30},
    {"lower(arms)", "floor=tile", 100, 0.96, 1.27},
    {"look(left)", "floor=tile", 80, 0.97, 0.60},
    {"look(right)", "floor=tile", 80, 0.97, 0.60},
    {"look(forward)", "floor=tile", 80, 0.98, 0.60},
};

// The library and a model filled from kStrata; with `censored`, 3% of runs time out
// (at 3 s) and 4% are canceled part way.
struct Session {
  ActionLibrary library;
  PerformanceModel model;
};

std::unique_ptr<Session> MakeSession(bool censored) {
  auto library = ActionLibrary::LoadFile(bench::NaoLibraryPath());
  if (!library) return nullptr;
  auto session = std::make_unique<Session>(Session{std::move(*library), {}});
  std::mt19937_64 rng(censored ? 2027 : 2026);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> log_noise(0.0, 0.12);
  for (const Stratum& stratum : kStrata) {
    auto signature = Signature::Parse(stratum.signature);
    auto context = stratum.context[0] == '\0' ? Result<Context>(Context())
                                              : Context::Parse({stratum.context});
    if (!signature || !context) return nullptr;
    for (int run = 0; run < stratum.runs; ++run) {
      Observation observation{*signature, *context, Outcome::kSuccess, std::nullopt};
      const double duration_s = stratum.median_s * std::exp(log_noise(rng));
      const double draw = uniform(rng);
      if (censored && draw < 0.03) {
        observation.outcome = Outcome::kTimeout;
        observation.duration_s = 3.0;
      } else if (censored && draw < 0.07) {
        observation.outcome = Outcome::kCanceled;
        observation.duration_s = duration_s * uniform(rng);
      } else if (uniform(rng) < stratum.success_probability) {
        observation.duration_s = duration_s;
      } else {
        observation.outcome = Outcome::kFailure;
        observation.duration_s = duration_s * 0.5;
      }
      if (!session->model.Record(observation)) return nullptr;
    }
  }
  return session;
}

// Built once per variant, shared by every benchmark (read-only after construction).
const Session* SessionFor(bool censored) {
  static const std::unique_ptr<Session> kSessions[2] = {MakeSession(false),
                                                        MakeSession(true)};
  return kSessions[censored ? 1 : 0].get();
}

const Term& RaiseArms() {
  static const Term kTerm = *Term::Parse("raise(arms)");
  return kTerm;
}

Context ContextOf(bool with_context) {
  return with_context ? *Context::Parse({"floor=carpet"}) : Context();
}

EstimatorOptions SuccessOptions(bool highest_density) {
  EstimatorOptions options;
  options.level = 0.9;
  options.highest_density = highest_density;
  return options;
}

// One query as a session answers "how likely, how sure, how long": the success estimate
// (mean, 90% interval) and the duration quantiles of the same cell. False on error.
bool Query(const SuccessEstimator& success, const DurationEstimator& duration,
           const Context& context, benchmark::State& state) {
  auto estimate = success.Estimate(RaiseArms(), context);
  auto quantiles = duration.Estimate(RaiseArms(), context);
  if (!estimate || !quantiles) {
    state.SkipWithError(
        (!estimate ? estimate.error() : quantiles.error()).message.c_str());
    return false;
  }
  benchmark::DoNotOptimize(estimate->interval);
  benchmark::DoNotOptimize(quantiles->quantiles.data());
  return true;
}

// Labels the run with the back-off levels that answered (success / duration), so a
// reader sees that the context cell really was used.
void LabelSources(const Session& session, const Context& context, bool highest_density,
                  benchmark::State& state) {
  SuccessEstimator success(session.library, session.model,
                           SuccessOptions(highest_density));
  DurationEstimator duration(session.library, session.model);
  auto estimate = success.Estimate(RaiseArms(), context);
  auto quantiles = duration.Estimate(RaiseArms(), context);
  if (estimate && quantiles) {
    state.SetLabel(std::string(ToString(estimate->source)) + "/" +
                   std::string(ToString(quantiles->source)) +
                   (quantiles->censored_fit ? "/censored-fit" : ""));
  }
}

// Warm: one pair of estimators for the whole run, as in a session (fits cached).
// Args: context (0 empty, 1 floor=carpet), highest_density, censored.
void BM_QueryWarm(benchmark::State& state) {
  const bool with_context = state.range(0) != 0;
  const bool highest_density = state.range(1) != 0;
  const Session* session = SessionFor(state.range(2) != 0);
  if (session == nullptr) {
    state.SkipWithError(("cannot load the Nao library " + bench::NaoLibraryPath()).c_str());
    return;
  }
  const Context context = ContextOf(with_context);
  SuccessEstimator success(session->library, session->model,
                           SuccessOptions(highest_density));
  DurationEstimator duration(session->library, session->model);
  if (!Query(success, duration, context, state)) return;  // fills the caches
  for (auto _ : state) {
    if (!Query(success, duration, context, state)) return;
  }
  LabelSources(*session, context, highest_density, state);
}
BENCHMARK(BM_QueryWarm)
    ->ArgNames({"context", "hdi", "censored"})
    ->Args({0, 0, 0})  // (a) the figure
    ->Args({1, 0, 0})  // (b) floor=carpet, warm
    ->Args({0, 1, 0})  // (c) highest-density interval
    ->Args({1, 1, 0})
    ->Args({0, 0, 1})  // (a) with time-outs and cancellations in the cell
    ->Args({1, 0, 1})
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

// Cold: fresh estimators every iteration, so every empirical-Bayes fit is redone (the
// first query after the model changed).
void BM_QueryCold(benchmark::State& state) {
  const bool with_context = state.range(0) != 0;
  const bool highest_density = state.range(1) != 0;
  const Session* session = SessionFor(state.range(2) != 0);
  if (session == nullptr) {
    state.SkipWithError(("cannot load the Nao library " + bench::NaoLibraryPath()).c_str());
    return;
  }
  const Context context = ContextOf(with_context);
  for (auto _ : state) {
    SuccessEstimator success(session->library, session->model,
                             SuccessOptions(highest_density));
    DurationEstimator duration(session->library, session->model);
    if (!Query(success, duration, context, state)) return;
  }
  LabelSources(*session, context, highest_density, state);
}
BENCHMARK(BM_QueryCold)
    ->ArgNames({"context", "hdi", "censored"})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})  // (b) floor=carpet, cold
    ->Args({0, 0, 1})  // (a) with time-outs: the censored fits of a first query
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

// The two halves of the warm query (a) apart, to show where its time goes.
void BM_SuccessOnlyWarm(benchmark::State& state) {
  const Session* session = SessionFor(state.range(1) != 0);
  if (session == nullptr) {
    state.SkipWithError(("cannot load the Nao library " + bench::NaoLibraryPath()).c_str());
    return;
  }
  const Context context = ContextOf(state.range(0) != 0);
  SuccessEstimator success(session->library, session->model, SuccessOptions(false));
  if (!success.Estimate(RaiseArms(), context)) {
    state.SkipWithError("success estimate failed");
    return;
  }
  for (auto _ : state) {
    auto estimate = success.Estimate(RaiseArms(), context);
    benchmark::DoNotOptimize(estimate);
  }
}
BENCHMARK(BM_SuccessOnlyWarm)
    ->ArgNames({"context", "censored"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

void BM_DurationOnly(benchmark::State& state) {
  const Session* session = SessionFor(state.range(1) != 0);
  if (session == nullptr) {
    state.SkipWithError(("cannot load the Nao library " + bench::NaoLibraryPath()).c_str());
    return;
  }
  const Context context = ContextOf(state.range(0) != 0);
  DurationEstimator duration(session->library, session->model);
  if (!duration.Estimate(RaiseArms(), context)) {
    state.SkipWithError("duration estimate failed");
    return;
  }
  for (auto _ : state) {
    auto estimate = duration.Estimate(RaiseArms(), context);
    benchmark::DoNotOptimize(estimate);
  }
}
BENCHMARK(BM_DurationOnly)
    ->ArgNames({"context", "censored"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace selfassess

BENCHMARK_MAIN();
