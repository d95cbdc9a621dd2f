// The paper's estimator beside ours (issue 14, item 2): on simulated missions of the Nao
// whose true success probabilities are the simulator's, how far each method's
// P(success) of a plan is from the truth, how often our 90% interval holds it, and
// what a query costs, for plans of 7, 70 and 700 steps after the first 10, 50 and 500
// missions. Prints one Markdown table. Fixed seeds: the same flags print the same
// errors (the times are the machine's).
//
// The study. For each plan length L and each seed s:
//  - the plan: a script of L primitive steps drawn uniformly (seeded by L and s) from
//    the Nao's arm, head, gesture and speech primitives (raise, lower and wave of each
//    arm, look in five directions, speak: 15 signatures, true p 0.99 to 0.998), added
//    to nao/library/nao.yaml without a prior; with --dance also the library's own
//    dance (Table 1: 7 steps, prior mean 0.9, strength 5) for every seed;
//  - the truth: the product of the simulator's true success probabilities of its steps
//    (GroundTruth::SuccessProbability; the empty context, the demo's): a primitive's
//    outcome depends on nothing else, and a plan succeeds when every step does;
//  - experience: missions of that plan on the simulated Nao (seeded robot, virtual
//    clock), run by our goal manager exactly as `selfassess simulate` runs them, into
//    one in-memory PerformanceModel, with the DIARC re-implementation
//    (bench/diarc_assessment.h) observing the same executions;
//  - after the first 10, 50 and 500 missions, both are asked P(success) of the plan.
//    Ours: PlanAssessor::Assess, the code behind `selfassess query`, with the CLI's
//    defaults (100,000 Monte Carlo samples, seed 1, 90% level) but one thread (the
//    CLI uses every core), on a fresh assessor each time (the CLI starts cold).
//    DIARC: 50 Monte Carlo samples over the plan's steps.
// Errors are over the seeds: mean absolute error and root mean square error of each
// method's P(success) against the truth; coverage is the share of seeds whose 90%
// equal-tailed interval holds the truth. Times are medians of repeated queries on one
// core, wall clock (ours: the whole answer, durations included, as the CLI gives it).
//
// Usage: paper_estimator_study [--seeds N] [--lengths 7,70,700] [--missions 10,50,500]
//                              [--no-dance] [--verbose] [--self-test]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/nao_library_path.h"
#include "bench/diarc_assessment.h"
#include "goalmgr/clock.h"
#include "goalmgr/goal_manager.h"
#include "model/action_library.h"
#include "model/context.h"
#include "model/performance_model.h"
#include "model/signature.h"
#include "model/term.h"
#include "nao/ground_truth.h"
#include "nao/sim_nao.h"
#include "plans/plan_assessor.h"

namespace selfassess::bench {
namespace {

// The primitives the generated plans are made of: every one that needs no posture and
// no object, so any order of them runs, each succeeding with its own true p (0.995 arm
// and head, 0.99 wave, 0.998 speak in the empty context). Over 700 steps that leaves
// a plan a true P(success) of a few percent; the less reliable primitives (detect,
// turn, walk, kick, grasp) would leave it none to measure.
constexpr const char* kVocabulary[] = {
    "raise(arms)",    "raise(leftarm)",  "raise(rightarm)", "lower(arms)",
    "lower(leftarm)", "lower(rightarm)", "look(left)",      "look(right)",
    "look(forward)",  "look(up)",        "look(down)",      "wave(leftarm)",
    "wave(rightarm)", "speak(greeting)", "speak(name)",
};

struct StudyPlan {
  std::string kind;  // "7 steps", "dance (Table 1)"
  int length = 0;
  int seed = 0;      // of the plan's draw and of its missions' robots
  std::string name;  // the script's name in the library
  std::vector<Signature> steps;
};

std::vector<Signature> DrawSteps(int length, int seed) {
  std::mt19937_64 rng(static_cast<uint64_t>(length) * 1000003u +
                      static_cast<uint64_t>(seed));
  std::uniform_int_distribution<std::size_t> pick(0, std::size(kVocabulary) - 1);
  std::vector<Signature> steps;
  for (int i = 0; i < length; ++i)
    steps.push_back(*Signature::Parse(kVocabulary[pick(rng)]));
  return steps;
}

// The YAML of a generated script (appended under nao.yaml's `actions:`, its last key).
std::string ScriptYaml(const StudyPlan& plan) {
  std::string steps;
  for (const Signature& step : plan.steps) {
    if (!steps.empty()) steps += ", ";
    steps += step.key();
  }
  return fmt::format(
      "\n  - name: {0}\n    args: []\n    steps: [{1}]\n    post: [done_{0}(?actor)]\n"
      "    say: run study plan {0}\n",
      plan.name, steps);
}

double TrueSuccess(const GroundTruth& truth, const std::vector<Signature>& steps,
                   const Context& context) {
  double p = 1.0;
  for (const Signature& step : steps) p *= truth.SuccessProbability(step, context);
  return p;
}

// What one method answered at one checkpoint.
struct Answer {
  double truth = 0.0;
  double diarc = 0.0;
  double ours = 0.0;
  double ours_lower = 0.0;
  double ours_upper = 0.0;
  std::string ours_method;
  double diarc_time_s = 0.0;
  double ours_time_s = 0.0;
};

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

using SteadyClock = std::chrono::steady_clock;
double SecondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// Runs `query` repeatedly (at least `min_runs` times, at most `max_runs`, until about
// `budget_s` of wall time has gone) and returns the median time of one run.
template <typename Query>
double TimeQuery(Query&& query, int min_runs, int max_runs, double budget_s) {
  std::vector<double> times;
  const auto start = SteadyClock::now();
  while (static_cast<int>(times.size()) < max_runs &&
         (static_cast<int>(times.size()) < min_runs || SecondsSince(start) < budget_s)) {
    const auto one = SteadyClock::now();
    query();
    times.push_back(SecondsSince(one));
  }
  return Median(times);
}

struct StudyOptions {
  int seeds = 10;
  std::vector<int> lengths = {7, 70, 700};
  std::vector<int> missions = {10, 50, 500};
  bool dance = true;
  bool verbose = false;  // each answer on stderr
  int diarc_samples = 50;
};

// The query options of `selfassess query` (cli/commands.h defaults), on one thread.
AssessorOptions QueryOptions() {
  AssessorOptions options;
  options.monte_carlo.samples = 100000;
  options.monte_carlo.seed = 1;
  options.monte_carlo.threads = 1;
  return options;
}

// The goal manager's own predictions (made before every step, recorded, never used to
// decide anything in a one-goal mission): success only and no highest-density
// interval (a third of the missions' time went to it), so that missions stay quick.
// The robot's draws do not depend on them: the missions are the same either way.
GoalManagerOptions MissionOptions() {
  GoalManagerOptions options;
  options.estimator.highest_density = false;
  options.assessment.durations = false;
  options.assessment.monte_carlo.samples = 1000;
  options.assessment.monte_carlo.threads = 1;
  return options;
}

// Runs the missions of one plan and asks both methods at each checkpoint.
Result<std::vector<Answer>> RunPlan(const ActionLibrary& library, const StudyPlan& plan,
                                    const StudyOptions& options) {
  const Context context;  // the empty context: the demo's
  const GroundTruth truth{SimulatedNaoOptions{}};
  const double true_p = TrueSuccess(truth, plan.steps, context);
  const Term goal = Term::Constant(plan.name);
  PerformanceModel model;
  DiarcPerformanceMeasures diarc;
  auto query_beliefs = library.MakeInitialBeliefs();
  if (!query_beliefs) return std::unexpected(query_beliefs.error());
  std::vector<Answer> answers;
  const int last = *std::max_element(options.missions.begin(), options.missions.end());
  for (int mission = 0; mission < last; ++mission) {
    auto beliefs = library.MakeInitialBeliefs();
    if (!beliefs) return std::unexpected(beliefs.error());
    VirtualClock clock;
    SimulatedNaoOptions robot_options;
    // Distinct for every plan kind, seed and mission: the dance's robots are not the
    // 7-step plans'.
    robot_options.seed = (static_cast<uint64_t>(plan.name == "dance") << 60) +
                         (static_cast<uint64_t>(plan.length) << 40) +
                         (static_cast<uint64_t>(plan.seed) << 20) +
                         static_cast<uint64_t>(mission) + 1;
    SimulatedNao robot(clock, robot_options, context);
    {
      GoalManager manager(library, std::move(*beliefs), model, robot, clock,
                          MissionOptions());
      manager.AddObserver(&diarc);
      auto id = manager.Submit(goal);
      if (!id) return std::unexpected(id.error());
      manager.RunUntilIdle();
    }
    if (std::find(options.missions.begin(), options.missions.end(), mission + 1) ==
        options.missions.end()) {
      continue;
    }
    Answer answer;
    answer.truth = true_p;
    // DIARC: one seeded query for the error, repeated for the time.
    const DiarcAssessor diarc_assessor(diarc, options.diarc_samples);
    std::mt19937_64 diarc_rng(robot_options.seed);
    answer.diarc = diarc_assessor.Assess(plan.steps, diarc_rng).success;
    answer.diarc_time_s = TimeQuery(
        [&] { (void)diarc_assessor.Assess(plan.steps, diarc_rng); }, 5, 2001, 0.05);
    // Ours: a fresh assessor per query, as `selfassess query` answers.
    Result<PlanAssessment> assessment = MakeError(ErrorCode::kInternal, "not assessed");
    answer.ours_time_s = TimeQuery(
        [&] {
          const PlanAssessor assessor(library, model, &*query_beliefs, QueryOptions());
          assessment = assessor.Assess(goal, context);
        },
        1, 21, 0.2);
    if (!assessment) return std::unexpected(assessment.error());
    answer.ours = assessment->success.mean;
    answer.ours_lower = assessment->success.interval.lower;
    answer.ours_upper = assessment->success.interval.upper;
    answer.ours_method = fmt::format("{}; alpha {:.3g}, beta {:.3g}, n {:.0f}; prior {}",
                                     ToString(assessment->method),
                                     assessment->success.alpha, assessment->success.beta,
                                     assessment->success.n, assessment->success.prior);
    answers.push_back(answer);
  }
  return answers;
}

// "12.3 us", "4.56 ms", "1.23 s": three significant digits.
std::string TimeText(double seconds) {
  auto digits = [](double x) {
    return x >= 100  ? fmt::format("{:.0f}", x)
           : x >= 10 ? fmt::format("{:.1f}", x)
                     : fmt::format("{:.2f}", x);
  };
  if (seconds < 1e-3) return digits(seconds * 1e6) + " µs";
  if (seconds < 1.0) return digits(seconds * 1e3) + " ms";
  return digits(seconds) + " s";
}

int RunStudy(const StudyOptions& options) {
  const auto started = SteadyClock::now();
  std::vector<StudyPlan> plans;
  for (int length : options.lengths) {
    for (int seed = 1; seed <= options.seeds; ++seed) {
      StudyPlan plan{fmt::format("{} steps", length), length, seed,
                     fmt::format("study_{}_{}", length, seed), DrawSteps(length, seed)};
      plans.push_back(std::move(plan));
    }
  }
  std::ifstream file(bench::NaoLibraryPath());
  if (!file) {
    std::fprintf(stderr, "paper_estimator_study: cannot read %s\n",
                 bench::NaoLibraryPath().c_str());
    return 1;
  }
  std::stringstream text;
  text << file.rdbuf();
  std::string yaml = text.str();
  for (const StudyPlan& plan : plans) yaml += ScriptYaml(plan);
  auto library = ActionLibrary::LoadString(yaml, "nao.yaml + study plans");
  if (!library) {
    std::fprintf(stderr, "paper_estimator_study: %s\n", library.error().message.c_str());
    return 1;
  }
  if (options.dance) {
    const ActionScript* dance = library->FindByName("dance", 0);
    std::vector<Signature> steps;
    for (const Step& step : dance->steps)
      steps.push_back(*Signature::FromTerm(step.action));
    for (int seed = 1; seed <= options.seeds; ++seed) {
      plans.push_back(StudyPlan{"dance (Table 1, prior 0.9)",
                                static_cast<int>(steps.size()), seed, "dance", steps});
    }
  }

  // kind -> missions -> answers over the seeds, in the order the kinds were added.
  std::vector<std::string> kinds;
  std::map<std::string, std::map<int, std::vector<Answer>>> results;
  for (const StudyPlan& plan : plans) {
    auto answers = RunPlan(*library, plan, options);
    if (!answers) {
      std::fprintf(stderr, "paper_estimator_study: %s: %s\n", plan.name.c_str(),
                   answers.error().message.c_str());
      return 1;
    }
    if (std::find(kinds.begin(), kinds.end(), plan.kind) == kinds.end()) {
      kinds.push_back(plan.kind);
    }
    std::vector<int> checkpoints = options.missions;
    std::sort(checkpoints.begin(), checkpoints.end());
    checkpoints.erase(std::unique(checkpoints.begin(), checkpoints.end()),
                      checkpoints.end());
    for (std::size_t i = 0; i < answers->size(); ++i) {
      const Answer& answer = (*answers)[i];
      results[plan.kind][checkpoints[i]].push_back(answer);
      if (options.verbose) {
        std::fprintf(stderr,
                     "  %s seed %d, %d missions: truth %.4f, DIARC %.4f, ours %.4f "
                     "[%.4f, %.4f] (%s)\n",
                     plan.kind.c_str(), plan.seed, checkpoints[i], answer.truth,
                     answer.diarc, answer.ours, answer.ours_lower, answer.ours_upper,
                     answer.ours_method.c_str());
      }
    }
    std::fprintf(stderr, "  %s seed %d done (%.0f s)\n", plan.kind.c_str(), plan.seed,
                 SecondsSince(started));
  }

  fmt::print(
      "| plan | missions | true P (mean over seeds) | DIARC MAE | DIARC RMSE | ours MAE "
      "| "
      "ours RMSE | ours 90% interval holds the truth | DIARC time/query | ours "
      "time/query |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& kind : kinds) {
    for (const auto& [missions, answers] : results[kind]) {
      double truth = 0.0, diarc_abs = 0.0, diarc_sq = 0.0, ours_abs = 0.0, ours_sq = 0.0;
      int covered = 0;
      std::vector<double> diarc_times, ours_times;
      for (const Answer& answer : answers) {
        truth += answer.truth;
        diarc_abs += std::abs(answer.diarc - answer.truth);
        diarc_sq += (answer.diarc - answer.truth) * (answer.diarc - answer.truth);
        ours_abs += std::abs(answer.ours - answer.truth);
        ours_sq += (answer.ours - answer.truth) * (answer.ours - answer.truth);
        covered += answer.ours_lower <= answer.truth && answer.truth <= answer.ours_upper;
        diarc_times.push_back(answer.diarc_time_s);
        ours_times.push_back(answer.ours_time_s);
      }
      const double n = static_cast<double>(answers.size());
      fmt::print(
          "| {} | {} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {}/{} | {} | {} |\n",
          kind, missions, truth / n, diarc_abs / n, std::sqrt(diarc_sq / n), ours_abs / n,
          std::sqrt(ours_sq / n), covered, answers.size(), TimeText(Median(diarc_times)),
          TimeText(Median(ours_times)));
    }
  }
  fmt::print(
      "\n{} seeds per plan kind; DIARC {} samples per query; ours 100,000 samples, "
      "one thread; ran in {:.0f} s\n",
      options.seeds, options.diarc_samples, SecondsSince(started));
  return 0;
}

// --self-test: the facts of DIARC's estimator the re-implementation must keep.
int SelfTest() {
  int failures = 0;
  auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "self-test failed: %s\n", what);
      ++failures;
    }
  };
  const Signature raise_arms = *Signature::Parse("raise(arms)");
  const Signature raise_left = *Signature::Parse("raise(leftarm)");
  const Signature look_left = *Signature::Parse("look(left)");
  DiarcPerformanceMeasures measures;
  std::mt19937_64 rng(7);
  {
    const DiarcAssessment none =
        DiarcAssessor(measures).Assess({raise_arms, look_left}, rng);
    check(none.success == 1.0, "no experience counts as success");
    check(none.mean_duration_s == 2.0, "no experience: 1 s a step");
    check(none.samples == 50, "50 samples by default");
  }
  measures.Record(raise_arms, true, 1.0);
  measures.Record(raise_arms, true, 2.0);
  measures.Record(raise_arms, true, 3.0);
  measures.Record(raise_arms, false, 0.5);
  const DiarcNode* node = measures.Find(raise_arms);
  check(node != nullptr && node->experience == 4 && node->successes == 3, "raw counts");
  check(node != nullptr && node->success_time_mean_s == 2.0, "raw mean of success times");
  check(node != nullptr && std::abs(node->SuccessTimeVariance() - 2.0 / 3.0) < 1e-12,
        "population variance of success times");
  check(node != nullptr && node->failure_time_mean_s == 0.5 &&
            node->FailureTimeVariance() == 0,
        "first failure sets the failure mean");
  check(measures.Find(raise_left) == measures.Find(*Signature::Parse("raise(head)")) &&
            measures.Find(raise_left) != nullptr &&
            measures.Find(raise_left)->experience == 4,
        "an untried argument falls back to the action's pooled node");
  check(measures.Find(look_left) == nullptr, "an untried action has no node");
  const DiarcAssessment many = DiarcAssessor(measures, 200000).Assess({raise_arms}, rng);
  // 3 binomial standard deviations of 200,000 draws at p = 0.75: 0.0029.
  check(std::abs(many.success - 0.75) < 0.003, "success drawn with the raw frequency");
  check(std::abs(many.mean_duration_s - 2.0) < 0.02,
        "success time drawn around its mean");
  const DiarcAssessment two =
      DiarcAssessor(measures, 200000).Assess({raise_arms, raise_left}, rng);
  check(std::abs(two.success - 0.5625) < 0.0034,
        "a sequence succeeds when every step does");
  if (failures == 0) std::printf("paper_estimator_study self-test: ok\n");
  return failures == 0 ? 0 : 1;
}

}  // namespace
}  // namespace selfassess::bench

int main(int argc, char** argv) {
  selfassess::bench::StudyOptions options;
  bool self_test = false;
  bool no_dance = false;
  CLI::App app{"The paper's (DIARC's) estimator beside ours on simulated missions"};
  app.add_option("--seeds", options.seeds, "Plans (seeds) per plan length")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--lengths", options.lengths, "Plan lengths in steps")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_option("--missions", options.missions, "Missions of experience at each query")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-dance", no_dance, "Leave out the library's dance");
  app.add_flag("--verbose", options.verbose, "Print every answer on stderr");
  app.add_flag("--self-test", self_test, "Check the DIARC re-implementation, then exit");
  CLI11_PARSE(app, argc, argv);
  options.dance = !no_dance;
  if (self_test) return selfassess::bench::SelfTest();
  return selfassess::bench::RunStudy(options);
}
