#include "estimators/censored_log_posterior.h"

#include <algorithm>
#include <cmath>

namespace selfassess {
namespace internal {

SurvivalTerms NormalSurvival(double z) {
  if (z > kAsymptoticZ) {
    // Q(z) = phi(z) / z (1 - 1/z^2 + 3/z^4 - 15/z^6 + 105/z^8 - ...)
    const double r = 1.0 / (z * z);
    const double series = 1.0 - r * (1.0 - r * (3.0 - r * (15.0 - r * 105.0)));
    return {-0.5 * z * z - std::log(z) - kLogSqrtTwoPi + std::log(series), z / series};
  }
  const double log_q = std::log(0.5 * std::erfc(z * kSqrtHalf));
  return {log_q, std::exp(-0.5 * z * z - kLogSqrtTwoPi - log_q)};
}

PosteriorData MakeData(const NormalInverseGamma& prior,
                       const LogDurationStats& uncensored,
                       std::span<const double> censored) {
  PosteriorData data;
  data.prior = prior;
  data.n = uncensored.count;
  if (data.n > 0.0) {
    data.xbar = uncensored.sum / data.n;
    data.squares = std::max(0.0, uncensored.sum_squares - uncensored.sum * data.xbar);
  }
  std::vector<double> sorted(censored.begin(), censored.end());
  std::sort(sorted.begin(), sorted.end());
  for (double c : sorted) {
    if (!data.censored.empty() && data.censored.back().log_duration == c) {
      data.censored.back().count += 1.0;
    } else {
      data.censored.push_back({c, 1.0});
    }
  }
  return data;
}

Evaluation Evaluate(const PosteriorData& data, double mu, double tau) {
  const NormalInverseGamma& p = data.prior;
  const double inverse_sigma = std::exp(-tau);
  const double v = inverse_sigma * inverse_sigma;
  const double from_prior = mu - p.mean;
  const double from_data = data.xbar - mu;
  const double a = 2.0 * p.scale + p.kappa * from_prior * from_prior + data.squares +
                   data.n * from_data * from_data;
  const double g = p.kappa * from_prior - data.n * from_data;
  Evaluation e;
  e.value = -(2.0 * p.shape + 1.0 + data.n) * tau - 0.5 * a * v;
  e.d_mu = -g * v;
  e.d_tau = -(2.0 * p.shape + 1.0 + data.n) + a * v;
  e.d_mu_mu = -(p.kappa + data.n) * v;
  e.d_mu_tau = 2.0 * g * v;
  e.d_tau_tau = -2.0 * a * v;
  for (const auto& [c, count] : data.censored) {
    const double z = (c - mu) * inverse_sigma;
    const SurvivalTerms s = NormalSurvival(z);
    const double slope = s.mills * (s.mills - z);  // lambda'(z), in (0, 1)
    e.value += count * s.log_q;
    e.d_mu += count * s.mills * inverse_sigma;
    e.d_tau += count * s.mills * z;
    e.d_mu_mu -= count * slope * v;
    e.d_mu_tau -= count * (z * slope + s.mills) * inverse_sigma;
    e.d_tau_tau -= count * (z * z * slope + s.mills * z);
  }
  return e;
}

double LogSurvival(double z) {
  if (z > kAsymptoticZ) {
    const double r = 1.0 / (z * z);
    const double series = 1.0 - r * (1.0 - r * (3.0 - r * (15.0 - r * 105.0)));
    return -0.5 * z * z - std::log(z) - kLogSqrtTwoPi + std::log(series);
  }
  return std::log(0.5 * std::erfc(z * kSqrtHalf));
}

double EvaluateValue(const PosteriorData& data, double mu, double tau) {
  const NormalInverseGamma& p = data.prior;
  const double inverse_sigma = std::exp(-tau);
  const double v = inverse_sigma * inverse_sigma;
  const double from_prior = mu - p.mean;
  const double from_data = data.xbar - mu;
  const double a = 2.0 * p.scale + p.kappa * from_prior * from_prior + data.squares +
                   data.n * from_data * from_data;
  double value = -(2.0 * p.shape + 1.0 + data.n) * tau - 0.5 * a * v;
  for (const auto& [c, count] : data.censored) {
    value += count * LogSurvival((c - mu) * inverse_sigma);
  }
  return value;
}

}  // namespace internal

double LogNormalSurvival(double z) { return internal::NormalSurvival(z).log_q; }

double CensoredLogPosterior(const NormalInverseGamma& prior,
                            const LogDurationStats& uncensored,
                            std::span<const double> censored_log_durations, double mu,
                            double log_sigma, double* gradient, double* hessian) {
  const internal::Evaluation e = internal::Evaluate(
      internal::MakeData(prior, uncensored, censored_log_durations), mu, log_sigma);
  if (gradient != nullptr) {
    gradient[0] = e.d_mu;
    gradient[1] = e.d_tau;
  }
  if (hessian != nullptr) {
    hessian[0] = e.d_mu_mu;
    hessian[1] = e.d_mu_tau;
    hessian[2] = e.d_tau_tau;
  }
  return e.value;
}

}  // namespace selfassess
