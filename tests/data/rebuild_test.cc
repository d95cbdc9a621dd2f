// RebuildModel and ForEachExecution: the model replayed from the store equals a
// PerformanceModel fed the same observations directly (counts, durations, censored
// durations), in recording order, across connections and after failed writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/sqlite_experience_store.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

using ::testing::HasSubstr;
using testing_support::Ctx;
using testing_support::Obs;
using testing_support::OpenOrDie;
using testing_support::Sig;
using testing_support::TempDir;

// Sums of logarithms are added in another order by the rebuild: they agree to
// rounding, far tighter than any estimate needs.
constexpr double kTolerance = 1e-9;

void ExpectLogStatsNear(const LogDurationStats& actual, const LogDurationStats& expected,
                        const std::string& where) {
  EXPECT_EQ(actual.count, expected.count) << where;
  EXPECT_NEAR(actual.sum, expected.sum, kTolerance * (1 + std::abs(expected.sum)))
      << where;
  EXPECT_NEAR(actual.sum_squares, expected.sum_squares,
              kTolerance * (1 + std::abs(expected.sum_squares)))
      << where;
}

void ExpectCellNear(const CellStats* actual, const CellStats* expected,
                    const std::string& where) {
  ASSERT_EQ(actual == nullptr, expected == nullptr) << where;
  if (actual == nullptr) return;
  EXPECT_EQ(actual->successes, expected->successes) << where;
  EXPECT_EQ(actual->failures, expected->failures) << where;
  EXPECT_EQ(actual->timeouts, expected->timeouts) << where;
  EXPECT_EQ(actual->canceled, expected->canceled) << where;
  ExpectLogStatsNear(actual->success_log_durations, expected->success_log_durations,
                     where + " success durations");
  ExpectLogStatsNear(actual->failure_log_durations, expected->failure_log_durations,
                     where + " failure durations");
  std::vector<double> actual_censored = actual->censored_log_durations;
  std::vector<double> expected_censored = expected->censored_log_durations;
  std::sort(actual_censored.begin(), actual_censored.end());
  std::sort(expected_censored.begin(), expected_censored.end());
  ASSERT_EQ(actual_censored.size(), expected_censored.size()) << where;
  for (std::size_t i = 0; i < actual_censored.size(); ++i) {
    EXPECT_DOUBLE_EQ(actual_censored[i], expected_censored[i]) << where;
  }
}

// Every cell of `expected` (totals, exact contexts, features, actions) is in `actual`
// with the same statistics, and `actual` has no other signature.
void ExpectModelsEqual(const PerformanceModel& actual, const PerformanceModel& expected) {
  EXPECT_EQ(actual.size(), expected.size());
  ASSERT_EQ(actual.Signatures(), expected.Signatures());
  for (const Signature& signature : expected.Signatures()) {
    const SignatureCells* want = expected.Find(signature);
    const SignatureCells* got = actual.Find(signature);
    ASSERT_NE(got, nullptr) << signature.key();
    ExpectCellNear(&got->total, &want->total, signature.key() + " total");
    ASSERT_EQ(got->by_context.size(), want->by_context.size()) << signature.key();
    for (const auto& [context, cell] : want->by_context) {
      ExpectCellNear(actual.FindCell(signature, context), &cell,
                     signature.key() + " in " + context.ToString());
    }
    ASSERT_EQ(got->by_feature.size(), want->by_feature.size()) << signature.key();
    for (const auto& [feature, cell] : want->by_feature) {
      ExpectCellNear(actual.FindFeatureCell(signature, feature), &cell,
                     signature.key() + " with " + feature.ToString());
    }
    ExpectCellNear(actual.FindAction(signature.action()),
                   expected.FindAction(signature.action()),
                   "action " + signature.action());
  }
}

// Observations over a few signatures and contexts, every outcome, durations present,
// absent and zero; fixed seed.
std::vector<Observation> RandomObservations(int count, uint64_t seed) {
  const std::vector<std::string> signatures = {"raise(arms)", "raise(leg)", "look(left)",
                                               "dance"};
  const std::vector<Context> contexts = {Ctx(), Ctx({"floor=carpet"}),
                                         Ctx({"floor=tile", "battery=0.4"})};
  const std::vector<Outcome> outcomes = {Outcome::kSuccess, Outcome::kFailure,
                                         Outcome::kTimeout, Outcome::kCanceled};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> duration(0.0, 12.0);
  std::vector<Observation> observations;
  for (int i = 0; i < count; ++i) {
    std::optional<double> duration_s;
    switch (rng() % 4) {
      case 0:
        break;  // not measured
      case 1:
        duration_s = 0.0;
        break;
      default:
        duration_s = duration(rng);
    }
    observations.push_back(Observation{Sig(signatures[rng() % signatures.size()]),
                                       contexts[rng() % contexts.size()],
                                       outcomes[rng() % outcomes.size()], duration_s});
  }
  return observations;
}

class RebuildTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = OpenOrDie(dir_.File("experience.db"));
    ASSERT_NE(store_, nullptr);
  }
  TempDir dir_;
  std::unique_ptr<SqliteExperienceStore> store_;
};

TEST_F(RebuildTest, EmptyStoreRebuildsAnEmptyModel) {
  auto model = store_->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 0u);
  EXPECT_TRUE(model->Signatures().empty());
}

TEST_F(RebuildTest, EqualsAModelFedTheSameObservations) {
  const std::vector<Observation> observations = RandomObservations(600, 20261212);
  PerformanceModel expected;
  std::vector<ExecutionRecord> batch;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    ASSERT_OK(expected.Record(observations[i]));
    if (i < 50) {
      ASSERT_OK(store_->RecordExecution(ExecutionRecord(observations[i])));
    } else {
      batch.emplace_back(observations[i]);
    }
  }
  ASSERT_OK(store_->RecordExecutions(batch));

  auto rebuilt = store_->RebuildModel();
  ASSERT_OK(rebuilt);
  ExpectModelsEqual(*rebuilt, expected);
  // A censored duration must survive: some timeout or canceled run was timed.
  const CellStats* dance = rebuilt->FindAction("dance");
  ASSERT_NE(dance, nullptr);
  EXPECT_FALSE(dance->censored_log_durations.empty());
}

TEST_F(RebuildTest, SmallHandCheckedCell) {
  const std::vector<ExecutionRecord> executions = {
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 2.0, {"floor=carpet"})),
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 4.0, {"floor=carpet"})),
      ExecutionRecord(Obs("raise(arms)", Outcome::kTimeout, 10.0, {"floor=carpet"})),
      ExecutionRecord(
          Obs("raise(arms)", Outcome::kCanceled, std::nullopt, {"floor=carpet"})),
  };
  ASSERT_OK(store_->RecordExecutions(executions));
  auto model = store_->RebuildModel();
  ASSERT_OK(model);
  const CellStats* cell = model->FindCell(Sig("raise(arms)"), Ctx({"floor=carpet"}));
  ASSERT_NE(cell, nullptr);
  EXPECT_EQ(cell->successes, 2);
  EXPECT_EQ(cell->failures, 1);
  EXPECT_EQ(cell->timeouts, 1);
  EXPECT_EQ(cell->canceled, 1);
  EXPECT_EQ(cell->success_log_durations.count, 2);
  EXPECT_NEAR(cell->success_log_durations.sum, std::log(2.0) + std::log(4.0), 1e-12);
  ASSERT_EQ(cell->censored_log_durations.size(), 1u);
  EXPECT_NEAR(cell->censored_log_durations[0], std::log(10.0), 1e-12);
  EXPECT_EQ(model->size(), 4u);
}

TEST_F(RebuildTest, ForEachExecutionVisitsEveryRowInRecordingOrder) {
  const std::vector<Observation> observations = RandomObservations(40, 7);
  std::vector<ExecutionRecord> batch;
  for (const Observation& observation : observations) batch.emplace_back(observation);
  ASSERT_OK(store_->RecordExecutions(batch));

  std::vector<Observation> visited;
  ASSERT_OK(store_->ForEachExecution(
      [&](const Observation& observation) { visited.push_back(observation); }));
  ASSERT_EQ(visited.size(), observations.size());
  for (std::size_t i = 0; i < observations.size(); ++i) {
    EXPECT_EQ(visited[i].signature, observations[i].signature) << i;
    EXPECT_EQ(visited[i].context, observations[i].context) << i;
    EXPECT_EQ(visited[i].outcome, observations[i].outcome) << i;
    EXPECT_EQ(visited[i].duration_s, observations[i].duration_s) << i;
  }
}

TEST_F(RebuildTest, AThrowingVisitorIsAnErrorAndTheStoreGoesOn) {
  ASSERT_OK(
      store_->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
  auto visited = store_->ForEachExecution(
      [](const Observation&) { throw std::runtime_error("visitor gave up"); });
  ASSERT_FALSE(visited.has_value());
  EXPECT_EQ(visited.error().code, ErrorCode::kInternal);
  EXPECT_THAT(visited.error().message, HasSubstr("visitor gave up"));
  ASSERT_OK(
      store_->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kFailure))));
  auto model = store_->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 2u);
}

TEST_F(RebuildTest, SeesSignaturesAddedByAnotherConnection) {
  ASSERT_OK(
      store_->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
  auto first = store_->RebuildModel();  // fills this store's id caches
  ASSERT_OK(first);
  {
    auto other = OpenOrDie(store_->path());
    ASSERT_NE(other, nullptr);
    ASSERT_OK(other->RecordExecution(
        ExecutionRecord(Obs("wave(hand)", Outcome::kFailure, 3.0, {"light=dim"}))));
  }
  auto model = store_->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 2u);
  const CellStats* wave = model->FindCell(Sig("wave(hand)"), Ctx({"light=dim"}));
  ASSERT_NE(wave, nullptr);
  EXPECT_EQ(wave->failures, 1);
}

TEST_F(RebuildTest, ManyContextsUseTheSparseIndex) {
  // More signature x context pairs than the dense id table holds (4M cells).
  std::vector<ExecutionRecord> batch;
  for (int i = 0; i < 2100; ++i) {
    batch.emplace_back(Obs("step(s" + std::to_string(i) + ")", Outcome::kSuccess, 1.0,
                           {"spot=p" + std::to_string(i)}));
  }
  ASSERT_OK(store_->RecordExecutions(batch));
  PerformanceModel expected;
  for (const ExecutionRecord& execution : batch)
    ASSERT_OK(expected.Record(execution.observation));
  auto model = store_->RebuildModel();
  ASSERT_OK(model);
  ExpectModelsEqual(*model, expected);
}

// Regression (found by tests/fuzz store harness): ids near INT64_MAX, which a file may
// hold, overflowed the cell index's hash and sizes (signed overflow; UBSan reports it).
TEST_F(RebuildTest, IdsUpToTheLargestInt64Rebuild) {
  const Observation observation =
      Obs("wave(hand)", Outcome::kSuccess, 2.0, {"light=dim"});
  ASSERT_OK(store_->RecordExecution(ExecutionRecord(observation)));
  store_.reset();
  {
    testing_support::RawDb raw(dir_.File("experience.db"));
    ASSERT_EQ(raw.Exec("PRAGMA foreign_keys = OFF"), SQLITE_OK);
    ASSERT_EQ(raw.Exec("UPDATE signatures SET id = 9223372036854775807"), SQLITE_OK);
    ASSERT_EQ(raw.Exec("UPDATE contexts SET id = 9223372036854775806"), SQLITE_OK);
    ASSERT_EQ(raw.Exec("UPDATE executions SET signature_id = 9223372036854775807, "
                       "context_id = 9223372036854775806"),
              SQLITE_OK);
  }
  store_ = OpenOrDie(dir_.File("experience.db"));
  ASSERT_NE(store_, nullptr);
  auto model = store_->RebuildModel();
  ASSERT_OK(model);
  PerformanceModel expected;
  ASSERT_OK(expected.Record(observation));
  ExpectModelsEqual(*model, expected);
}

}  // namespace
}  // namespace selfassess
