#include "plans/plan_composition.h"

#include <utility>

namespace selfassess {

PlanComposition::PlanComposition(const ActionLibrary& library,
                                 const PerformanceModel& model,
                                 const SuccessEstimator& success,
                                 const StepDurations& durations, PlanBuildOptions build,
                                 ExactOptions exact)
    : library_(library),
      model_(model),
      success_(success),
      durations_(durations),
      build_(build),
      exact_(exact) {
  build_.expand_root = true;  // the script's own model is what its prior is for
}

Result<Composition> PlanComposition::Compose(const Term& script, int depth) const {
  std::pair<std::string, int> key{script.ToString(), depth};
  {
    std::lock_guard lock(cache_mutex_);
    if (cache_version_ != model_.version()) {
      cache_.clear();
      cache_version_ = model_.version();
    }
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  }
  // Computed without the lock: the steps' priors ask this composition in turn.
  Result<Composition> composed = ComposeUncached(script, depth);
  std::lock_guard lock(cache_mutex_);
  if (cache_version_ == model_.version())
    cache_.insert_or_assign(std::move(key), composed);
  return composed;
}

Result<Composition> PlanComposition::ComposeUncached(const Term& script,
                                                     int depth) const {
  PlanBuildOptions build = build_;
  build.outer_depth = depth;
  PlanBuilder builder(library_, model_, /*beliefs=*/nullptr, success_, durations_, build);
  auto plan = builder.Build(script, Context());
  Composition composition;
  if (!plan) {
    if (plan.error().code != ErrorCode::kFailedPrecondition) {
      return std::unexpected(plan.error());
    }
    composition.why_not = plan.error().message;  // an `if` only beliefs decide
    return composition;
  }
  auto exact = ComputeExactSuccess(*plan, exact_);
  if (!exact) return std::unexpected(exact.error());
  if (!exact->exact) {
    composition.why_not = exact->reason;
    return composition;
  }
  composition.moments = ComposedMoments{exact->mean, exact->second_moment};
  return composition;
}

ComposingSuccessEstimator::ComposingSuccessEstimator(const ActionLibrary& library,
                                                     const PerformanceModel& model,
                                                     EstimatorOptions options,
                                                     PlanBuildOptions build,
                                                     ExactOptions exact)
    : durations_(library, model),
      composition_(library, model, estimator_, step_durations_, build, exact),
      estimator_(library, model, std::move(options), &composition_) {}

}  // namespace selfassess
