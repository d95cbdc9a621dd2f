// Latency of one dialogue turn (the budget for a turn that needs no Monte
// Carlo: median <= 1 ms, 99th percentile <= 5 ms). The questions of the paper's
// demonstration (nao/demo.script) go through the real Conversation over a session
// wired as the CLI's chat wires it (cli/session.cc, without the store): the Nao
// library, the simulated Nao on a virtual clock, a GoalManager and its SelfAssessment,
// after kPrimingDances dances have filled the performance model with real runs.
//
// Each benchmark is one question kind, answered kTurns times; every turn is timed on
// its own and the median and the 99th percentile of those turns are reported as the
// counters median_us and p99_us (Google Benchmark's statistics work over repetitions,
// not over the turns inside one). Two settings per question:
//   steady   the model has not changed since the previous turn (the estimators' fits
//            and caches are warm), as when several questions follow one another;
//   changed  a new run of look(left) is recorded before every turn (untimed), so the
//            model's version moves and every turn is the first after a change (the
//            self-assessment copies the model; fits of cells that did not change are
//            kept, the rest are refitted).
// Questions asked while a goal runs (in situ) are answered with Monte Carlo over the
// remaining steps (plans/plan_assessor.h), and so is the weakest step; they are listed
// apart ("monte_carlo" in the name, fewer turns) and are not part of the
// no-Monte-Carlo budget. Nothing here asserts a timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "bench/nao_library_path.h"
#include "dialogue/conversation.h"
#include "goalmgr/clock.h"
#include "goalmgr/goal_manager.h"
#include "goalmgr/self_assessment.h"
#include "model/action_library.h"
#include "model/performance_model.h"
#include "model/signature.h"
#include "model/term.h"
#include "nao/sim_nao.h"

namespace selfassess {
namespace {

constexpr int kPrimingDances = 40;
constexpr int kTurns = 400;
// Questions answered by Monte Carlo take tens of milliseconds: fewer turns.
constexpr int kMonteCarloTurns = 30;

// A chat session as the CLI builds one, without the experience store.
struct ChatSession {
  ActionLibrary library;
  PerformanceModel model;
  VirtualClock clock;
  std::unique_ptr<SimulatedNao> robot;
  std::unique_ptr<GoalManager> manager;
  std::unique_ptr<SelfAssessment> assessment;
  std::unique_ptr<Conversation> conversation;
};

std::unique_ptr<ChatSession> MakeChatSession(std::string* error) {
  auto library = ActionLibrary::LoadFile(bench::NaoLibraryPath());
  if (!library) {
    *error = "cannot load the Nao library: " + library.error().message;
    return nullptr;
  }
  auto session = std::make_unique<ChatSession>();
  session->library = std::move(*library);
  auto beliefs = session->library.MakeInitialBeliefs();
  if (!beliefs) {
    *error = beliefs.error().message;
    return nullptr;
  }
  SimulatedNao::Options robot_options;
  robot_options.seed = 1;
  session->robot = std::make_unique<SimulatedNao>(session->clock, robot_options);
  session->manager = std::make_unique<GoalManager>(session->library, std::move(*beliefs),
                                                   session->model, *session->robot,
                                                   session->clock);
  session->assessment = std::make_unique<SelfAssessment>(*session->manager);
  session->conversation =
      std::make_unique<Conversation>(*session->manager, *session->assessment, "Tyler");
  for (int dance = 0; dance < kPrimingDances; ++dance) {
    session->conversation->Respond("Please dance.");
    session->manager->RunUntilIdle();
    // A failed dance can leave the arms up or the head turned: back to the rest
    // posture the dance starts from (its pre-conditions down(arms), looking(forward)).
    for (int attempt = 0; attempt < 10; ++attempt) {
      const std::string answer =
          session->conversation->Respond("What is the probability that you can dance?");
      if (answer.rfind("I cannot", 0) != 0) break;
      session->conversation->Respond("Please lower your arms.");
      session->manager->RunUntilIdle();
      session->conversation->Respond("Please look forward.");
      session->manager->RunUntilIdle();
    }
  }
  return session;
}

// The turn's setting: see the file comment.
enum class Setting { kSteady, kChanged, kDuringGoal };

// Leaves a dance paused after look(left), as in the demonstration, so that the step
// questions have a goal to talk about.
bool PauseDanceAfterLookLeft(ChatSession& session) {
  session.conversation->Respond("Please dance.");
  auto done = session.manager->RunUntilFinished(*Term::Parse("look(left)"));
  if (!done) return false;
  session.conversation->Respond("Pause.");
  return true;
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(position);
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

void RunTurns(benchmark::State& state, const char* utterance, Setting setting,
              int turns) {
  std::string error;
  auto session = MakeChatSession(&error);
  if (!session) {
    state.SkipWithError(error.c_str());
    return;
  }
  if (setting == Setting::kDuringGoal && !PauseDanceAfterLookLeft(*session)) {
    state.SkipWithError("the dance did not reach look(left)");
    return;
  }
  // The change between turns of kChanged: one more run of look(left) recorded into the
  // manager's model (as the executor records one), which bumps its version, without
  // moving the robot out of the posture the questions are about.
  const Observation new_run{*Signature::Parse("look(left)"), Context(), Outcome::kSuccess,
                            0.6};
  std::string answer = session->conversation->Respond(utterance);  // not timed: warms up
  std::vector<double> turns_us;
  turns_us.reserve(turns);
  for (auto _ : state) {
    for (int turn = 0; turn < turns; ++turn) {
      if (setting == Setting::kChanged && !session->model.Record(new_run)) {
        state.SkipWithError("the new run was not recorded");
        return;
      }
      const auto start = std::chrono::steady_clock::now();
      answer = session->conversation->Respond(utterance);
      const auto end = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(answer.data());
      turns_us.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    }
  }
  state.counters["median_us"] = Percentile(turns_us, 0.5);
  state.counters["p99_us"] = Percentile(turns_us, 0.99);
  state.counters["turns"] = static_cast<double>(turns_us.size());
  state.SetLabel(answer.substr(0, 60));
}

struct Question {
  const char* name;
  const char* utterance;
};

// The questions of the demonstration and the paper's dialogue, a priori.
constexpr Question kQuestions[] = {
    {"know_how", "Do you know how to dance?"},
    {"describe", "How would you dance?"},
    {"probability_dance", "What is the probability that you can dance?"},
    {"probability_primitive", "How likely are you to raise your arms?"},
    {"confidence", "How sure are you that you can dance?"},
    {"duration_dance", "How long will it take you to dance?"},
    {"duration_primitive", "How long will it take you to raise your arms?"},
};

// Asked while a dance is paused after look(left).
constexpr Question kStepQuestions[] = {
    {"current_step", "What is the current step of dance?"},
    {"previous_step", "What is the previous step of dance?"},
    {"next_step", "What is the next step of dance?"},
};

// Answered by Monte Carlo: the weakest step (the plan's explanation simulates it) and,
// while a goal runs, the in situ answers (the remaining steps are simulated).
constexpr Question kMonteCarloQuestions[] = {
    {"weakest_step", "Which step of dance is most likely to fail?"},
};
constexpr Question kInSituQuestions[] = {
    {"probability_in_situ", "What is the probability that you can dance?"},
    {"duration_in_situ", "How long will it take you to dance?"},
};

void Register() {
  for (const Question& question : kQuestions) {
    for (Setting setting : {Setting::kSteady, Setting::kChanged}) {
      const std::string name = std::string("BM_DialogueTurn/") + question.name +
                               (setting == Setting::kSteady ? "/steady" : "/changed");
      benchmark::RegisterBenchmark(name.c_str(), RunTurns, question.utterance, setting,
                                   kTurns)
          ->Iterations(1)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (const Question& question : kStepQuestions) {
    const std::string name = std::string("BM_DialogueTurn/") + question.name + "/during_goal";
    benchmark::RegisterBenchmark(name.c_str(), RunTurns, question.utterance,
                                 Setting::kDuringGoal, kTurns)
        ->Iterations(1)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const Question& question : kMonteCarloQuestions) {
    const std::string name =
        std::string("BM_DialogueTurn/monte_carlo/") + question.name + "/steady";
    benchmark::RegisterBenchmark(name.c_str(), RunTurns, question.utterance, Setting::kSteady,
                                 kMonteCarloTurns)
        ->Iterations(1)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const Question& question : kInSituQuestions) {
    const std::string name =
        std::string("BM_DialogueTurn/monte_carlo/") + question.name + "/during_goal";
    benchmark::RegisterBenchmark(name.c_str(), RunTurns, question.utterance,
                                 Setting::kDuringGoal, kMonteCarloTurns)
        ->Iterations(1)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace selfassess

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  selfassess::Register();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
