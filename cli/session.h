// A robot session of the command line: the library, the experience store, the
// performance model rebuilt from it, the simulated Nao on a virtual or real clock,
// the goal manager and the store observer, wired for one mission (demo or chat).
#ifndef SELFASSESS_CLI_SESSION_H_
#define SELFASSESS_CLI_SESSION_H_

#include <cstdint>
#include <memory>
#include <string>

#include "cli/store_observer.h"
#include "data/sqlite_experience_store.h"
#include "dialogue/chat_script.h"
#include "goalmgr/clock.h"
#include "goalmgr/goal_manager.h"
#include "goalmgr/self_assessment.h"
#include "model/action_library.h"
#include "model/context.h"
#include "model/performance_model.h"
#include "nao/sim_nao.h"

namespace selfassess::cli {

struct SessionOptions {
  std::string database_path;
  std::string library_path;
  LibraryLimits library_limits;
  // When set, checked against the library before the mission begins
  // (CheckScriptSteps): a script that names no action starts no mission.
  const ChatScript* script = nullptr;
  // When set, created (with its parents) before the mission begins, so that a report
  // directory that cannot be made is refused before anything is written.
  std::string report_dir;
  std::string mission_kind = "chat";  // demo | chat | simulate
  bool real_time = false;             // real clock and a worker thread (interactive chat)
  uint64_t seed = 1;                  // the simulated Nao's seed
  Context context;                    // the situation of the mission
};

// One mission of the robot under the command line, from Open to Finish: it owns the
// library, the store, the model rebuilt from the store, the clock, the simulated Nao,
// the goal manager and the self-assessment over it, and the observer that records
// every event into the store as it happens. The mission is begun by Open (with its
// "before" model snapshot) and ended by Finish (cancels what still runs, saves the
// "after" snapshot, writes the report); a session destroyed without Finish stops its
// worker and leaves the mission open in the store. Not copyable; one thread drives it
// (the goal manager's worker, in real time, runs beside it).
class Session {
 public:
  // Loads the library, opens the store, rebuilds the model, begins the mission (with
  // its "before" model snapshot) and builds the robot and the goal manager.
  [[nodiscard]] static Result<std::unique_ptr<Session>> Open(const SessionOptions& options);
  ~Session();

  GoalManager& manager() { return *manager_; }
  SelfAssessment& assessment() { return *assessment_; }
  // The virtual clock, or nullptr in real time.
  VirtualClock* virtual_clock() { return virtual_clock_; }
  const ActionLibrary& library() const { return library_; }
  SqliteExperienceStore& store() { return *store_; }
  int64_t mission_id() const { return mission_id_; }

  // Without real time (a played script), the observer commits the mission's events in
  // batches (StoreObserver::GroupCommits, every kGroupCommitInterval): Checkpoint()
  // commits the open batch when it is due, CommitEvents() at once (before the
  // transcript is shown, so that nothing shown can be lost).
  void Checkpoint() { observer_->Checkpoint(); }
  void CommitEvents() { observer_->Flush(); }

  // Cancels goals still running, saves the "after" snapshot, ends the mission and
  // writes its Markdown report into `report_dir`; returns the report's path. Errors
  // (kDatabase) when any event of the mission could not be recorded.
  [[nodiscard]] Result<std::string> Finish(const std::string& report_dir);

 private:
  Session() = default;

  SessionOptions options_;
  ActionLibrary library_;
  std::unique_ptr<SqliteExperienceStore> store_;
  PerformanceModel model_;
  int64_t mission_id_ = 0;
  std::unique_ptr<Clock> clock_;
  VirtualClock* virtual_clock_ = nullptr;
  std::unique_ptr<SimulatedNao> robot_;
  std::unique_ptr<StoreObserver> observer_;
  std::unique_ptr<GoalManager> manager_;        // destroyed before what it uses
  std::unique_ptr<SelfAssessment> assessment_;  // last: destroyed first
  bool finished_ = false;
};

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_SESSION_H_
