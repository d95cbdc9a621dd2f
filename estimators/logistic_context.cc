#include "estimators/logistic_context.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <utility>

#include <Eigen/Dense>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "model/golden_section.h"
#include "model/number_format.h"
#include "estimators/gradient_solver.h"

namespace selfassess {
namespace {

// σ(η) = 1 / (1 + e^-η), without overflow at either end.
double Sigmoid(double eta) {
  if (eta >= 0.0) return 1.0 / (1.0 + std::exp(-eta));
  double e = std::exp(eta);
  return e / (1.0 + e);
}

// log(1 + e^x) = -log σ(-x), without overflow.
double Softplus(double x) {
  return std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x)));
}

bool Finite(double x) { return std::isfinite(x); }

// The columns of one feature name.
struct FeatureColumns {
  bool numeric = false;
  std::map<std::string, int, std::less<>> levels;  // categorical: value -> column
  int column = -1;                                 // numeric: its column
  double centre = 0.0;                             // numeric: trial-weighted data mean
};

struct Encoding {
  std::map<std::string, FeatureColumns, std::less<>> features;
  std::vector<std::string> names;  // column names, "intercept" first
};

// A context as a row of the design: x, plus the unseen parts, each a key ("F=v" for a
// categorical value, "F" for a numeric feature) with its multiplier (1, or the value),
// whose coefficients are a priori N(0, coefficient_sd²) and untouched by the data.
struct EncodedContext {
  Eigen::VectorXd x;
  std::map<std::string, double> unseen;
};

// The prior variance the unseen parts add to the linear predictor: Σ multiplier² τ².
double UnseenVariance(const std::map<std::string, double>& unseen,
                      double coefficient_sd) {
  double variance = 0.0;
  for (const auto& [key, multiplier] : unseen) variance += multiplier * multiplier;
  return variance * coefficient_sd * coefficient_sd;
}

EncodedContext Encode(const Encoding& encoding, const Context& context) {
  EncodedContext encoded;
  encoded.x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(encoding.names.size()));
  encoded.x[0] = 1.0;
  for (const auto& [name, columns] : encoding.features) {
    std::optional<FeatureValue> value = context.Get(name);
    if (columns.numeric) {
      // Absent, non-finite or categorical: at the centre (a category is unseen, below).
      if (value && value->is_numeric() && Finite(value->number())) {
        encoded.x[columns.column] = value->number() - columns.centre;
      } else if (value && value->is_numeric()) {
        encoded.unseen.emplace(name, 0.0);  // unknown value: flagged, no effect
      }
      continue;
    }
    if (value && !value->is_numeric()) {
      auto level = columns.levels.find(value->category());
      if (level != columns.levels.end()) {
        encoded.x[level->second] = 1.0;
        continue;
      }
      encoded.unseen.emplace(name + "=" + value->category(), 1.0);  // a new level
      continue;
    }
    // Absent (or given as a number): the average over its levels.
    double weight = 1.0 / static_cast<double>(columns.levels.size());
    for (const auto& [category, column] : columns.levels) encoded.x[column] = weight;
  }
  for (const Feature& feature : context.features()) {
    auto known = encoding.features.find(feature.name);
    bool numeric = feature.value.is_numeric();
    if (known != encoding.features.end() && known->second.numeric == numeric) continue;
    if (numeric) {
      double number = feature.value.number();
      encoded.unseen.emplace(feature.name, Finite(number) ? number : 0.0);
    } else {
      encoded.unseen.emplace(feature.name + "=" + feature.value.category(), 1.0);
    }
  }
  return encoded;
}

// Grouped binomial data on the encoding, with the Gaussian prior.
struct Design {
  Eigen::MatrixXd x;  // one row per entry with trials
  Eigen::VectorXd successes;
  Eigen::VectorXd failures;
  Eigen::VectorXd prior_mean;
  Eigen::VectorXd prior_precision;  // 1 / prior variance, per column
  double trials = 0.0;
};

Result<void> ValidateData(std::span<const ContextCounts> data) {
  std::map<std::string, bool, std::less<>> kinds;  // name -> numeric
  for (std::size_t i = 0; i < data.size(); ++i) {
    const ContextCounts& entry = data[i];
    auto where = [&] {
      return fmt::format("logistic fit, entry {} ('{}')", i, entry.context.ToString());
    };
    if (!Finite(entry.successes) || !Finite(entry.failures) || entry.successes < 0.0 ||
        entry.failures < 0.0) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("{}: counts must be finite and >= 0, got {} successes and "
                      "{} failures",
                      where(), entry.successes, entry.failures));
    }
    for (const Feature& feature : entry.context.features()) {
      bool numeric = feature.value.is_numeric();
      if (numeric && !Finite(feature.value.number())) {
        return MakeError(
            ErrorCode::kInvalidArgument,
            fmt::format("{}: feature '{}' is not finite", where(), feature.name));
      }
      auto [kind, inserted] = kinds.emplace(feature.name, numeric);
      if (!inserted && kind->second != numeric) {
        return MakeError(ErrorCode::kInvalidArgument,
                         fmt::format("{}: feature '{}' is numeric in some entries and "
                                     "categorical in others",
                                     where(), feature.name));
      }
    }
  }
  return Ok();
}

// REQUIRES: ValidateData(data) and options.Validate() succeeded.
std::pair<Encoding, Design> BuildDesign(std::span<const ContextCounts> data,
                                        const LogisticOptions& options) {
  Encoding encoding;
  std::map<std::string, std::pair<double, double>> numeric_sums;  // name -> (Σ n·x, Σ n)
  std::vector<const ContextCounts*> rows;
  for (const ContextCounts& entry : data) {
    double trials = entry.successes + entry.failures;
    if (trials <= 0.0) continue;
    rows.push_back(&entry);
    for (const Feature& feature : entry.context.features()) {
      FeatureColumns& columns = encoding.features[feature.name];
      columns.numeric = feature.value.is_numeric();
      if (columns.numeric) {
        auto& [weighted_sum, weight] = numeric_sums[feature.name];
        weighted_sum += trials * feature.value.number();
        weight += trials;
      } else {
        columns.levels.emplace(feature.value.category(), -1);
      }
    }
  }
  encoding.names.push_back("intercept");
  for (auto& [name, columns] : encoding.features) {
    if (columns.numeric) {
      const auto& [weighted_sum, weight] = numeric_sums[name];
      columns.centre = weighted_sum / weight;
      columns.column = static_cast<int>(encoding.names.size());
      encoding.names.push_back(name);
      continue;
    }
    for (auto& [category, column] : columns.levels) {
      column = static_cast<int>(encoding.names.size());
      encoding.names.push_back(name + "=" + category);
    }
  }
  const auto parameters = static_cast<Eigen::Index>(encoding.names.size());
  const auto row_count = static_cast<Eigen::Index>(rows.size());
  Design design;
  design.x.resize(row_count, parameters);
  design.successes.resize(row_count);
  design.failures.resize(row_count);
  for (Eigen::Index i = 0; i < row_count; ++i) {
    const ContextCounts& entry = *rows[static_cast<std::size_t>(i)];
    design.x.row(i) = Encode(encoding, entry.context).x.transpose();
    design.successes[i] = entry.successes;
    design.failures[i] = entry.failures;
    design.trials += entry.successes + entry.failures;
  }
  design.prior_mean = Eigen::VectorXd::Zero(parameters);
  design.prior_mean[0] = options.base_log_odds_mean;
  design.prior_precision = Eigen::VectorXd::Constant(
      parameters, 1.0 / (options.coefficient_sd * options.coefficient_sd));
  design.prior_precision[0] = 1.0 / (options.base_log_odds_sd * options.base_log_odds_sd);
  return {std::move(encoding), std::move(design)};
}

// −log p(θ | data) up to a constant:
//   Σ_i [s_i softplus(−η_i) + f_i softplus(η_i)] + ½ Σ_j τ_j⁻² (θ_j − μ_j)²,  η = Xθ,
// since −log σ(η) = softplus(−η) and −log(1 − σ(η)) = softplus(η). Gradient:
//   Xᵀ (f ∘ σ(η) − s ∘ σ(−η)) + τ⁻² ∘ (θ − μ),
// which is Xᵀ (n σ(η) − s) + ... written without cancellation at extreme η.
double NegativeLogPosterior(const Design& design, const Eigen::VectorXd& theta,
                            Eigen::VectorXd* gradient) {
  Eigen::VectorXd eta = design.x * theta;
  Eigen::VectorXd offset = theta - design.prior_mean;
  double cost = 0.5 * offset.dot(design.prior_precision.cwiseProduct(offset));
  Eigen::VectorXd residual(eta.size());
  for (Eigen::Index i = 0; i < eta.size(); ++i) {
    cost +=
        design.successes[i] * Softplus(-eta[i]) + design.failures[i] * Softplus(eta[i]);
    residual[i] =
        design.failures[i] * Sigmoid(eta[i]) - design.successes[i] * Sigmoid(-eta[i]);
  }
  if (gradient != nullptr) {
    *gradient =
        design.x.transpose() * residual + design.prior_precision.cwiseProduct(offset);
  }
  return cost;
}

// H = Xᵀ diag(n_i σ(η_i) σ(−η_i)) X + diag(τ⁻²): the Hessian of NegativeLogPosterior.
Eigen::MatrixXd Hessian(const Design& design, const Eigen::VectorXd& theta) {
  Eigen::VectorXd eta = design.x * theta;
  Eigen::VectorXd weight(eta.size());
  for (Eigen::Index i = 0; i < eta.size(); ++i) {
    weight[i] =
        (design.successes[i] + design.failures[i]) * Sigmoid(eta[i]) * Sigmoid(-eta[i]);
  }
  Eigen::MatrixXd hessian = design.x.transpose() * weight.asDiagonal() * design.x;
  hessian.diagonal() += design.prior_precision;
  return hessian;
}

// The objective in whitened coordinates z, θ = θ_0 + L⁻ᵀ z with L Lᵀ = H(θ_0): one-hot
// columns and the intercept are collinear up to the prior, so H(θ) has a condition number
// ~ trials / 4; whitened, it is near 1 around θ_0 and L-BFGS converges in few iterations.
// The gradient by the chain rule: ∇_z = L⁻¹ ∇_θ.
class WhitenedObjective final : public ceres::FirstOrderFunction {
 public:
  WhitenedObjective(const Design& design, Eigen::VectorXd start, Eigen::MatrixXd cholesky)
      : design_(design), start_(std::move(start)), cholesky_(std::move(cholesky)) {}

  Eigen::VectorXd Theta(const double* z) const {
    Eigen::Map<const Eigen::VectorXd> whitened(z, start_.size());
    return start_ + cholesky_.transpose().triangularView<Eigen::Upper>().solve(whitened);
  }

  bool Evaluate(const double* z, double* cost, double* gradient) const override {
    Eigen::VectorXd theta = Theta(z);
    if (!theta.allFinite()) return false;
    Eigen::VectorXd gradient_theta;
    *cost = NegativeLogPosterior(design_, theta,
                                 gradient != nullptr ? &gradient_theta : nullptr);
    if (!Finite(*cost)) return false;
    if (gradient != nullptr) {
      Eigen::Map<Eigen::VectorXd>(gradient, start_.size()) =
          cholesky_.triangularView<Eigen::Lower>().solve(gradient_theta);
    }
    return true;
  }
  int NumParameters() const override { return static_cast<int>(start_.size()); }

 private:
  const Design& design_;
  Eigen::VectorXd start_;
  Eigen::MatrixXd cholesky_;
};

// Gauss–Hermite rule for E[f(Z)], Z ~ N(0, 1): nodes and weights (summing to 1) by
// Golub–Welsch, the eigen-decomposition of the Hermite Jacobi matrix. Immutable.
struct GaussHermite {
  static constexpr int kNodes = 32;
  Eigen::VectorXd nodes;
  Eigen::VectorXd weights;
  GaussHermite() {
    Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(kNodes, kNodes);
    for (int k = 1; k < kNodes; ++k)
      jacobi(k, k - 1) = jacobi(k - 1, k) = std::sqrt(k / 2.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi);
    nodes = solver.eigenvalues() * std::sqrt(2.0);  // physicists' nodes → standard normal
    weights = solver.eigenvectors().row(0).transpose().array().square();
    weights /= weights.sum();
  }
};

const GaussHermite& GaussHermiteRule() {
  static const GaussHermite rule;
  return rule;
}

// (E[σ(η)], E[σ(η)²]) for η ~ N(m, s²).
std::pair<double, double> SigmoidMoments(double m, double s) {
  constexpr double kGaussHermiteMaxSd = 1.5;  // 32 nodes: error below 2e-9 up to here
  auto gauss_hermite = [&] {
    const GaussHermite& rule = GaussHermiteRule();
    double first = 0.0, second = 0.0;
    for (int i = 0; i < GaussHermite::kNodes; ++i) {
      double p = Sigmoid(m + s * rule.nodes[i]);
      first += rule.weights[i] * p;
      second += rule.weights[i] * p * p;
    }
    return std::pair{first, second};
  };
  if (s <= kGaussHermiteMaxSd) return gauss_hermite();
  // Wide: σ(m + s t) is nearly a step at t = −m/s. Integrate each side of it against the
  // standard normal density on [−10, 10] (the mass outside is 2e-23).
  try {
    constexpr double kLimit = 10.0;
    double kink = std::clamp(-m / s, -kLimit, kLimit);
    auto integrate = [&](int power) {
      auto integrand = [&](double t) {
        double p = Sigmoid(m + s * t);
        return (power == 1 ? p : p * p) * std::exp(-0.5 * t * t) /
               std::sqrt(2.0 * std::numbers::pi);
      };
      using Rule = boost::math::quadrature::gauss_kronrod<double, 61>;
      return Rule::integrate(integrand, -kLimit, kink, 12, 1e-12) +
             Rule::integrate(integrand, kink, kLimit, 12, 1e-12);
    };
    return {integrate(1), integrate(2)};
  } catch (...) {
    return gauss_hermite();
  }
}

}  // namespace

Result<void> LogisticOptions::Validate() const {
  auto fail = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "logistic options: " + std::move(what));
  };
  if (!Finite(base_log_odds_mean)) return fail("base_log_odds_mean must be finite");
  if (!Finite(base_log_odds_sd) || base_log_odds_sd <= 0.0) {
    return fail(
        fmt::format("base_log_odds_sd must be finite and > 0, got {}", base_log_odds_sd));
  }
  if (!Finite(coefficient_sd) || coefficient_sd <= 0.0) {
    return fail(
        fmt::format("coefficient_sd must be finite and > 0, got {}", coefficient_sd));
  }
  if (max_iterations < 1) {
    return fail(fmt::format("max_iterations must be >= 1, got {}", max_iterations));
  }
  return Ok();
}

struct LogisticContextModel::Impl {
  Encoding encoding;
  Eigen::VectorXd theta;
  Eigen::MatrixXd covariance;
  double coefficient_sd = 1.0;
  double trials = 0.0;
  bool converged = false;
  std::string message;
  int iterations = 0;

  // The linear predictor's mean and variance for an encoded difference.
  std::pair<double, double> Linear(const Eigen::VectorXd& x,
                                   double unseen_variance) const {
    double variance = x.dot(covariance * x) + unseen_variance;
    return {x.dot(theta), std::max(variance, 0.0)};
  }
};

Result<LogisticContextModel> LogisticContextModel::Fit(
    std::span<const ContextCounts> data, const LogisticOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = ValidateData(data); !valid) return std::unexpected(valid.error());
  auto [encoding, design] = BuildDesign(data, options);
  const Eigen::Index parameters = design.prior_mean.size();

  // Start at the prior mean, whitened by the Hessian there.
  Eigen::VectorXd start = design.prior_mean;
  Eigen::LLT<Eigen::MatrixXd> start_factor(Hessian(design, start));
  Eigen::MatrixXd cholesky = start_factor.info() == Eigen::Success
                                 ? Eigen::MatrixXd(start_factor.matrixL())
                                 : Eigen::MatrixXd::Identity(parameters, parameters);
  auto* objective = new WhitenedObjective(design, start, cholesky);
  ceres::GradientProblem problem(objective);  // takes ownership
  // Tight: convergence is judged below by the Newton decrement, not by these.
  const ceres::GradientProblemSolver::Options solver_options = internal::SilentGradientSolver(
      options.max_iterations, {.function = 1e-14, .gradient = 1e-10, .parameter = 1e-14});
  std::vector<double> z(static_cast<std::size_t>(parameters), 0.0);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, problem, z.data(), &summary);

  auto impl = std::make_shared<Impl>();
  impl->coefficient_sd = options.coefficient_sd;
  impl->trials = design.trials;
  impl->iterations = summary.iterations.empty() ? 0 : summary.iterations.back().iteration;
  impl->theta = objective->Theta(z.data());
  std::string problem_note;
  if (!impl->theta.allFinite()) {
    impl->theta = start;
    problem_note = "; the solver returned non-finite coefficients, kept the prior mean";
  }
  // Laplace: Σ = H(θ̂)⁻¹. H is the data term (positive semi-definite) plus the positive
  // diagonal prior precision, so positive definite; LDLT checks it anyway.
  Eigen::MatrixXd hessian = Hessian(design, impl->theta);
  Eigen::LDLT<Eigen::MatrixXd> factor(hessian);
  bool positive = factor.info() == Eigen::Success && factor.isPositive() &&
                  (factor.vectorD().array() > 0.0).all();
  if (positive) {
    impl->covariance = factor.solve(Eigen::MatrixXd::Identity(parameters, parameters));
    impl->covariance = 0.5 * (impl->covariance + impl->covariance.transpose()).eval();
  }
  if (!positive || !impl->covariance.allFinite()) {
    // Unreachable for finite θ̂; keep the answer finite: the prior covariance.
    impl->covariance = design.prior_precision.cwiseInverse().asDiagonal();
    problem_note += "; the Hessian is not positive definite, kept the prior covariance";
  }
  Eigen::VectorXd gradient;
  double cost = NegativeLogPosterior(design, impl->theta, &gradient);
  double decrement = 0.5 * gradient.dot(impl->covariance * gradient);
  constexpr double kDecrementTolerance = 1e-8;
  impl->converged = problem_note.empty() && Finite(cost) && Finite(decrement) &&
                    decrement <= kDecrementTolerance;
  impl->message = fmt::format(
      "{} after {} L-BFGS iterations (Newton decrement {}{} 1e-8): {}{}",
      impl->converged ? "converged" : "did not converge", impl->iterations,
      FormatNumber(decrement, {.significant_digits = 3, .exponent_for_tiny = true}),
      impl->converged ? " <=" : " >", summary.message, problem_note);
  impl->encoding = std::move(encoding);
  return LogisticContextModel(std::move(impl));
}

Interval LogitNormalHighestDensity(double m, double s, double level) {
  SELFASSESS_CHECK(level > 0.0 && level < 1.0 && s >= 0.0);
  if (s == 0.0) return {Sigmoid(m), Sigmoid(m)};
  const boost::math::normal_distribution<double> normal;
  // The interval whose lower tail holds probability u.
  auto at = [&](double u) {
    return Interval{Sigmoid(m + s * boost::math::quantile(normal, u)),
                    Sigmoid(m + s * boost::math::quantile(normal, u + level))};
  };
  auto width = [&](double u) {
    Interval interval = at(u);
    return interval.upper - interval.lower;
  };
  constexpr double kEdge = 1e-12;  // Φ⁻¹ of 0 or 1 is infinite
  const double low = kEdge;
  const double high = 1.0 - level - kEdge;
  constexpr int kGrid = 64;
  const double step = (high - low) / kGrid;
  int best = 0;
  double best_width = width(low);
  for (int i = 1; i <= kGrid; ++i) {
    const double w = width(low + i * step);
    if (w < best_width) {
      best_width = w;
      best = i;
    }
  }
  // Golden-section search in the grid cells either side of the best point.
  const double u = GoldenSectionMinimum(width, low + std::max(best - 1, 0) * step,
                                        low + std::min(best + 1, kGrid) * step, 40, 0.0);
  Interval interval = width(u) <= best_width ? at(u) : at(low + best * step);
  interval.lower = std::clamp(interval.lower, 0.0, 1.0);
  interval.upper = std::clamp(interval.upper, 0.0, 1.0);
  return interval;
}

LogisticContextModel::Prediction LogisticContextModel::Predict(const Context& context,
                                                               double level) const {
  SELFASSESS_CHECK(level > 0.0 && level < 1.0);
  EncodedContext encoded = Encode(impl_->encoding, context);
  auto [m, v] =
      impl_->Linear(encoded.x, UnseenVariance(encoded.unseen, impl_->coefficient_sd));
  Prediction prediction;
  prediction.extrapolated = !encoded.unseen.empty();
  prediction.linear_mean = m;
  prediction.linear_sd = std::sqrt(v);
  auto [first, second] = SigmoidMoments(m, prediction.linear_sd);
  prediction.mean = std::clamp(first, 0.0, 1.0);
  double variance = std::max(0.0, second - prediction.mean * prediction.mean);
  prediction.sd = std::sqrt(variance);
  double z = boost::math::quantile(boost::math::normal_distribution<double>(),
                                   0.5 * (1.0 + level));
  prediction.interval.lower = std::clamp(Sigmoid(m - z * prediction.linear_sd), 0.0, 1.0);
  prediction.interval.upper = std::clamp(Sigmoid(m + z * prediction.linear_sd), 0.0, 1.0);
  BetaBernoulli matched = BetaBernoulli::MomentMatched(
      std::clamp(prediction.mean, 1e-12, 1.0 - 1e-12), variance);
  prediction.alpha = matched.alpha();
  prediction.beta = matched.beta();
  return prediction;
}

LogisticContextModel::LinearContrast LogisticContextModel::Contrast(
    const Context& a, const Context& b) const {
  EncodedContext first = Encode(impl_->encoding, a);
  EncodedContext second = Encode(impl_->encoding, b);
  // An unseen part shared by a and b has one coefficient: their multipliers subtract.
  std::map<std::string, double> unseen = first.unseen;
  for (const auto& [key, multiplier] : second.unseen) unseen[key] -= multiplier;
  auto [mean, variance] =
      impl_->Linear(first.x - second.x, UnseenVariance(unseen, impl_->coefficient_sd));
  return {mean, std::sqrt(variance)};
}

bool LogisticContextModel::converged() const { return impl_->converged; }
const std::string& LogisticContextModel::message() const { return impl_->message; }
int LogisticContextModel::iterations() const { return impl_->iterations; }
double LogisticContextModel::observations() const { return impl_->trials; }

std::vector<LogisticContextModel::Coefficient> LogisticContextModel::coefficients()
    const {
  std::vector<Coefficient> result;
  for (std::size_t j = 0; j < impl_->encoding.names.size(); ++j) {
    auto index = static_cast<Eigen::Index>(j);
    result.push_back({impl_->encoding.names[j], impl_->theta[index],
                      std::sqrt(std::max(impl_->covariance(index, index), 0.0))});
  }
  return result;
}

std::vector<double> LogisticContextModel::covariance() const {
  const Eigen::Index size = impl_->covariance.rows();
  std::vector<double> result(static_cast<std::size_t>(size * size));
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>(result.data(), size, size) = impl_->covariance;
  return result;
}

namespace internal {

Result<double> LogisticNegativeLogPosterior(std::span<const ContextCounts> data,
                                            const LogisticOptions& options,
                                            std::span<const double> theta,
                                            std::vector<double>* gradient) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = ValidateData(data); !valid) return std::unexpected(valid.error());
  auto [encoding, design] = BuildDesign(data, options);
  if (theta.size() != encoding.names.size()) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("logistic objective: {} coefficients given, the fit has {}",
                    theta.size(), encoding.names.size()));
  }
  Eigen::VectorXd point = Eigen::Map<const Eigen::VectorXd>(
      theta.data(), static_cast<Eigen::Index>(theta.size()));
  Eigen::VectorXd gradient_vector;
  double cost = NegativeLogPosterior(design, point,
                                     gradient != nullptr ? &gradient_vector : nullptr);
  if (gradient != nullptr)
    gradient->assign(gradient_vector.begin(), gradient_vector.end());
  return cost;
}

}  // namespace internal
}  // namespace selfassess
