// Statistical tests of the logistic context model against a known truth: a simulated
// signature whose log-odds depend on clutter, light and battery. Fixed seeds; every
// tolerance is derived where it is asserted.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "estimators/logistic_context.h"

namespace selfassess {
namespace {

const char* const kClutter[] = {"low", "medium", "high"};
const char* const kLight[] = {"bright", "dim", "dark"};

// The truth: η = b0 + clutter effect + light effect + slope · battery.
constexpr double kB0 = 0.4;
constexpr double kClutterEffect[] = {0.6, 0.0, -0.8};
constexpr double kLightEffect[] = {0.3, 0.0, -0.7};
constexpr double kBatterySlope = 1.5;

struct Situation {
  int clutter = 0;
  int light = 0;
  double battery = 0.5;

  double TrueLogOdds() const {
    return kB0 + kClutterEffect[clutter] + kLightEffect[light] + kBatterySlope * battery;
  }
  Context ToContext() const {
    Context context;
    context.Set("clutter", FeatureValue::Categorical(kClutter[clutter]));
    context.Set("light", FeatureValue::Categorical(kLight[light]));
    context.Set("battery", FeatureValue::Numeric(battery));
    return context;
  }
};

double Sigmoid(double eta) { return 1.0 / (1.0 + std::exp(-eta)); }

Situation RandomSituation(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> level(0, 2);
  std::uniform_real_distribution<double> battery(0.1, 1.0);
  Situation situation;
  situation.clutter = level(rng);
  situation.light = level(rng);
  situation.battery = battery(rng);
  return situation;
}

// `trials` single attempts in random situations, outcomes from the truth. Battery is
// continuous, so every attempt is its own entry (grouped counts of one trial).
std::vector<ContextCounts> Simulate(int trials, std::mt19937_64& rng) {
  std::vector<ContextCounts> data;
  data.reserve(static_cast<std::size_t>(trials));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < trials; ++i) {
    Situation situation = RandomSituation(rng);
    bool success = uniform(rng) < Sigmoid(situation.TrueLogOdds());
    data.push_back({situation.ToContext(), success ? 1.0 : 0.0, success ? 0.0 : 1.0});
  }
  return data;
}

Context One(const std::string& name, FeatureValue value) {
  Context context;
  context.Set(name, std::move(value));
  return context;
}

// Over R = 100 independent replicates of 3,000 trials, five true contrasts per replicate
// (clutter high - low, medium - low, light dark - bright, dim - bright, the battery
// slope) are compared with the fitted posterior N(mean, sd²) from Contrast().
//
// Expected: if the Laplace posterior is right, each z = (fitted - true) / sd is ~N(0, 1),
// so 95.4% lie within 2 sd. Shrinkage by the N(0, 1) priors is small at this size: a
// clutter/light contrast has data sd ~ sqrt(2 / (1000 · 0.2)) = 0.1 against prior
// variance 2 (bias < 0.5% of the effect); the slope's data sd is
// 1 / sqrt(3000 · 0.2 · 0.9²/12) = 0.16 against prior variance 1 (bias ~2.5% of 1.5 =
// 0.04 = 0.25 sd, coverage 0.95 → 0.94).
//
// Bound: the 500 checks are independent across replicates but correlated within one
// (contrasts share a level). Even if the five were perfectly correlated, the covered
// fraction would have sd sqrt(0.95 · 0.05 / 100) = 0.022, so 0.85 is 4.5 sd below the
// expectation (false alarm < 1e-5), while an sd too small by half (coverage of 1 true sd,
// 0.68) or a biased fit fails it. The mean of z² (expected 1) has, perfectly correlated,
// sd sqrt(2 / 100) = 0.14: [0.6, 1.5] is ≥ 2.8 sd wide each way and also catches sds that
// are too *large* (by 1.5×: mean z² 0.44) or too small (by 1.25×: 1.56), which the
// fraction alone would not.
TEST(LogisticStatistical, RecoversKnownContrastsWithinTwoPosteriorSd) {
  auto start = std::chrono::steady_clock::now();
  constexpr int kReplicates = 100;
  constexpr int kTrials = 3000;
  std::mt19937_64 rng(20240611);
  struct Check {
    const char* name;
    Context a, b;
    double truth;
  };
  auto clutter = [](int level) {
    return One("clutter", FeatureValue::Categorical(kClutter[level]));
  };
  auto light = [](int level) {
    return One("light", FeatureValue::Categorical(kLight[level]));
  };
  const std::vector<Check> checks = {
      {"clutter high-low", clutter(2), clutter(0), kClutterEffect[2] - kClutterEffect[0]},
      {"clutter medium-low", clutter(1), clutter(0),
       kClutterEffect[1] - kClutterEffect[0]},
      {"light dark-bright", light(2), light(0), kLightEffect[2] - kLightEffect[0]},
      {"light dim-bright", light(1), light(0), kLightEffect[1] - kLightEffect[0]},
      {"battery slope", One("battery", FeatureValue::Numeric(1.0)),
       One("battery", FeatureValue::Numeric(0.0)), kBatterySlope},
  };
  int within = 0, total = 0, unconverged = 0;
  double sum_z2 = 0.0;
  std::vector<int> within_by_check(checks.size(), 0);
  for (int replicate = 0; replicate < kReplicates; ++replicate) {
    std::vector<ContextCounts> data = Simulate(kTrials, rng);
    auto model = LogisticContextModel::Fit(data);
    ASSERT_TRUE(model.has_value()) << model.error().message;
    if (!model->converged()) ++unconverged;
    for (std::size_t c = 0; c < checks.size(); ++c) {
      auto contrast = model->Contrast(checks[c].a, checks[c].b);
      ASSERT_GT(contrast.sd, 0.0);
      double z = (contrast.mean - checks[c].truth) / contrast.sd;
      sum_z2 += z * z;
      ++total;
      if (std::abs(z) <= 2.0) {
        ++within;
        ++within_by_check[c];
      }
    }
  }
  double fraction = static_cast<double>(within) / total;
  double mean_z2 = sum_z2 / total;
  for (std::size_t c = 0; c < checks.size(); ++c) {
    std::printf("  %-20s within 2 sd in %d / %d replicates\n", checks[c].name,
                within_by_check[c], kReplicates);
  }
  std::printf(
      "  all: %.3f within 2 sd (expected 0.95), mean z^2 %.3f (expected 1), %.2f s\n",
      fraction, mean_z2,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_EQ(unconverged, 0);
  EXPECT_GE(fraction, 0.85);
  EXPECT_GT(mean_z2, 0.6);
  EXPECT_LT(mean_z2, 1.5);
}

// The 90% predictive interval of p in a random context holds the true p. Over 100
// replicates of 3,000 trials, 5 contexts each: expected 0.90 (the Laplace interval is an
// approximation, and prior shrinkage costs a little, see above). Perfectly correlated
// within a replicate, the covered fraction has sd sqrt(0.9 · 0.1 / 100) = 0.03, so 0.80
// is 3.3 sd below; an interval half as wide (coverage ~0.59) fails it.
TEST(LogisticStatistical, PredictiveIntervalsCoverTheTrueProbability) {
  auto start = std::chrono::steady_clock::now();
  constexpr int kReplicates = 100;
  constexpr int kContexts = 5;
  std::mt19937_64 rng(77);
  int covered = 0, total = 0;
  for (int replicate = 0; replicate < kReplicates; ++replicate) {
    auto model = LogisticContextModel::Fit(Simulate(3000, rng));
    ASSERT_TRUE(model.has_value());
    for (int i = 0; i < kContexts; ++i) {
      Situation situation = RandomSituation(rng);
      auto prediction = model->Predict(situation.ToContext(), 0.9);
      EXPECT_FALSE(prediction.extrapolated);
      covered += prediction.interval.Contains(Sigmoid(situation.TrueLogOdds())) ? 1 : 0;
      ++total;
    }
  }
  double fraction = static_cast<double>(covered) / total;
  std::printf(
      "  90%% intervals cover the true p in %.3f of %d contexts, %.2f s\n", fraction,
      total,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_GE(fraction, 0.80);
  EXPECT_LE(fraction,
            0.98);  // too wide: expected 0.90, 0.98 is 2.7 (correlated) sd above
}

// Expected calibration error over 10 equal-width bins of the predicted mean:
//   ECE = Σ_b (n_b / N) |mean prediction_b - success rate_b|.
double ExpectedCalibrationError(const std::vector<double>& predictions,
                                const std::vector<int>& outcomes) {
  constexpr int kBins = 10;
  std::vector<double> count(kBins, 0.0), predicted(kBins, 0.0), observed(kBins, 0.0);
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    int bin = std::min(kBins - 1, static_cast<int>(predictions[i] * kBins));
    count[bin] += 1.0;
    predicted[bin] += predictions[i];
    observed[bin] += outcomes[i];
  }
  double ece = 0.0;
  for (int b = 0; b < kBins; ++b) {
    if (count[b] > 0) ece += std::abs(predicted[b] - observed[b]) / predictions.size();
  }
  return ece;
}

// Fit on 5,000 trials; predict 10,000 held-out attempts in new random contexts whose
// outcomes come from the truth. For a calibrated model, bin b's gap is sampling noise
// ~N(0, p_b (1 - p_b) / n_b), with E|gap| = sqrt(2/π) sqrt(p_b (1 - p_b) / n_b), so
//   E[ECE] ≈ sqrt(2/π) / N Σ_b sqrt(n_b p_b (1 - p_b))
//          <= sqrt(2/π) sqrt(10 · N/4) / N = 0.0126   (Cauchy–Schwarz over the 10 bins),
// plus the fit's own error, which is small and partly
// averages out in a bin (posterior sd of p ~0.02 per context). So a calibrated model
// lands near 0.01, well under 0.03; an overconfident one (log-odds doubled) does not,
// which the test checks too so the metric itself is known to be able to fail.
TEST(LogisticStatistical, CalibratedOnHeldOutData) {
  auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(4242);
  auto model = LogisticContextModel::Fit(Simulate(5000, rng));
  ASSERT_TRUE(model.has_value());
  ASSERT_TRUE(model->converged()) << model->message();
  constexpr int kHeldOut = 10000;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> predictions, truths, overconfident;
  std::vector<int> outcomes;
  for (int i = 0; i < kHeldOut; ++i) {
    Situation situation = RandomSituation(rng);
    double truth = Sigmoid(situation.TrueLogOdds());
    auto prediction = model->Predict(situation.ToContext(), 0.9);
    predictions.push_back(prediction.mean);
    overconfident.push_back(Sigmoid(2.0 * prediction.linear_mean));
    truths.push_back(truth);
    outcomes.push_back(uniform(rng) < truth ? 1 : 0);
  }
  double ece = ExpectedCalibrationError(predictions, outcomes);
  double oracle = ExpectedCalibrationError(truths, outcomes);
  double bad = ExpectedCalibrationError(overconfident, outcomes);
  std::printf(
      "  ECE %.4f (the truth itself: %.4f, overconfident: %.4f), %.2f s\n", ece, oracle,
      bad,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  EXPECT_LT(ece, 0.03);
  EXPECT_GT(bad, 0.03);
}

}  // namespace
}  // namespace selfassess
