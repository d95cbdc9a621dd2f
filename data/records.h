// The plain records the experience store reads and writes: missions, goals,
// execution-tree nodes, predictions, executions and model snapshots. Strings appear
// only where they are the stored form (statuses, kinds, JSON text, timestamps).
#ifndef SELFASSESS_DATA_RECORDS_H_
#define SELFASSESS_DATA_RECORDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "model/context.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

// How a mission ended: closed by its program (kCompleted), or found open after its
// program had died (a crash, kill -9, a lost power supply) or with events it could
// not record, and closed by the store (kInterrupted). Stored as "completed" /
// "interrupted" in missions.end_status.
enum class MissionEnd { kCompleted, kInterrupted };
std::string_view ToString(MissionEnd end);
[[nodiscard]] Result<MissionEnd> ParseMissionEnd(std::string_view text);

// One run of the program that touched the store: a demo, a chat session, a
// simulation, a single `record` or an import.
struct MissionRecord {
  int64_t id = 0;                // assigned by the store
  std::string kind;              // demo | chat | simulate | record | import
  std::string robot;             // e.g. "nao (simulated)"
  std::string library_path;      // the action library file used, "" when none
  Context context;               // the situation of the whole mission
  std::optional<uint64_t> seed;  // the RNG seed, when the mission was random
  // ISO-8601 UTC wall time with milliseconds ("2026-12-12T10:07:55.123Z"), written by
  // the store; ended_at is "" while the mission is open.
  std::string started_at;
  std::string ended_at;
  // How it ended; absent while the mission is open. Written by the store.
  std::optional<MissionEnd> end;

  // Errors (kInvalidArgument) for an unknown kind, naming it.
  [[nodiscard]] Result<void> Validate() const;
};

// A goal submitted during a mission, with its final or current status.
struct GoalRecord {
  int64_t id = 0;  // assigned by the store
  int64_t mission_id = 0;
  std::string goal;  // term text, e.g. "dance"
  int priority = 0;
  std::string status = "pending";  // pending|active|suspended|canceled|satisfied|failed
  double submitted_s = 0.0;        // mission clock (seconds)
  std::optional<double> started_s;
  std::optional<double> ended_s;
  std::string justification;  // why it ended as it did; "" while open

  // Errors (kInvalidArgument) for an empty goal, an unknown status or a non-finite
  // time.
  [[nodiscard]] Result<void> Validate() const;
};

// One node of a goal's action execution tree: an action step, a condition check or a
// control node (sequence, fallback, ...).
struct NodeRecord {
  int64_t id = 0;  // assigned by the store
  int64_t goal_id = 0;
  std::optional<int64_t> parent_id;  // absent for the root of the goal's tree
  int ordinal = 0;                   // position among its siblings
  std::string kind;                  // action | condition | control
  std::string signature;             // "raise(arms)", or the condition's text
  // JSON object text of the bound arguments, e.g. {"part":"arms"}; "" means {}.
  std::string arguments;
  Context context;
  // pending|checking-preconditions|running|paused|succeeded|failed|canceled
  std::string status = "pending";
  std::optional<Outcome> outcome;  // set once an action node has ended
  std::optional<double> start_s;   // mission clock (seconds)
  std::optional<double> end_s;
  std::optional<double> duration_s;
  std::string justification;  // which condition or step decided the status

  // Errors (kInvalidArgument) for an unknown kind or status, an empty signature,
  // arguments that are not a JSON object, a non-finite time or a negative duration.
  [[nodiscard]] Result<void> Validate() const;
};

// A success prediction shown or used before a goal or step ran: the estimate and what
// was behind it, so that every number can be traced to its data and prior.
struct PredictionRecord {
  int64_t id = 0;  // assigned by the store
  std::optional<int64_t> mission_id;
  std::optional<int64_t> goal_id;
  std::optional<int64_t> node_id;
  std::string signature;  // the action or plan predicted, "dance"
  Context context;
  double clock_s = 0.0;  // mission clock when it was made
  std::string made_at;   // ISO-8601 UTC wall time, written by the store
  double mean = 0.0;
  double sd = 0.0;
  double level = 0.9;  // credible level of [lower, upper]
  double lower = 0.0;
  double upper = 1.0;
  double alpha = 1.0;  // Beta parameters (exact or moment-matched)
  double beta = 1.0;
  std::string source;  // which level of the back-off chain answered
  double n = 0.0;      // effective number of observations behind it
  // JSON text: what was behind the estimate (prior, counts, level of the back-off
  // chain). "" when nothing was recorded.
  std::string model_state;

  // Errors (kInvalidArgument) for an empty signature, a non-finite number, a
  // probability outside [0, 1], a level outside (0, 1), a negative sd, n, alpha or
  // beta, or model_state that is not JSON.
  [[nodiscard]] Result<void> Validate() const;
};

// One recorded execution outcome: the unit the performance model is rebuilt from.
// Observation has no default, hence the constructor: ExecutionRecord record(observation).
struct ExecutionRecord {
  explicit ExecutionRecord(Observation observation_in)
      : observation(std::move(observation_in)) {}

  Observation observation;
  int64_t id = 0;                     // assigned by the store
  std::optional<int64_t> mission_id;  // absent for executions recorded outside a mission
  std::optional<int64_t> node_id;
  std::string recorded_at;  // ISO-8601 UTC wall time, written by the store

  // Observation::Validate().
  [[nodiscard]] Result<void> Validate() const { return observation.Validate(); }
};

// One cell of the model as it stood before or after a mission (for the report's
// "what did you learn").
struct ModelSnapshotRow {
  int64_t mission_id = 0;
  std::string phase;  // before | after
  std::string signature;
  Context context;
  double mean = 0.0;
  double sd = 0.0;
  double lower = 0.0;
  double upper = 1.0;
  double level = 0.9;
  double alpha = 1.0;
  double beta = 1.0;
  double n = 0.0;
  std::string source;

  // Errors (kInvalidArgument) for an unknown phase, an empty signature, or numbers
  // that break the rules of PredictionRecord::Validate().
  [[nodiscard]] Result<void> Validate() const;
};

// True for the stored forms listed above.
bool IsMissionKind(std::string_view kind);
bool IsGoalStatus(std::string_view status);
bool IsNodeKind(std::string_view kind);
bool IsNodeStatus(std::string_view status);
bool IsSnapshotPhase(std::string_view phase);

}  // namespace selfassess

#endif  // SELFASSESS_DATA_RECORDS_H_
