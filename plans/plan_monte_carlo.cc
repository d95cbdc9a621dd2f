#include "plans/plan_monte_carlo.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <new>
#include <span>
#include <system_error>
#include <thread>

#include "estimators/censored_duration_fit.h"  // LogNormalSurvival
#include "plans/monte_carlo_summary.h"
#include "plans/plan_program.h"
#include "plans/random.h"

namespace selfassess {
namespace {

using internal::Instruction;
using internal::Moments;
using internal::Op;
using internal::ProbabilityInstruction;
using internal::ProbabilityOp;
using internal::Proportion;
using internal::Quantiles;
using internal::ShiftedSums;

constexpr std::size_t kMaxSamples = std::size_t{1} << 32;

// Draws (mu, sigma) of log duration from a Normal-Inverse-Gamma.
struct NigSampler {
  explicit NigSampler(const NormalInverseGamma& nig)
      : gamma(nig.shape),
        scale(nig.scale),
        mean(nig.mean),
        inverse_sqrt_kappa(1.0 / std::sqrt(nig.kappa)) {}
  SELFASSESS_HOT_INLINE void Draw(Xoshiro256PlusPlus& rng, double& mu,
                                  double& sigma) const {
    sigma = std::sqrt(scale / gamma(rng));
    mu = mean + sigma * inverse_sqrt_kappa * StandardNormal(rng);
  }
  GammaDistribution gamma;
  double scale;
  double mean;
  double inverse_sqrt_kappa;
};

struct VariableSampler {
  BetaDistribution p;
  NigSampler success;
  NigSampler failure;
};

// One sample's draws for a variable; the epoch stamps say whether the current sample
// has drawn its duration parameters yet (lazy, with nothing to clear between samples).
struct VariableState {
  double p = 0.0;
  double success_mu = 0.0, success_sigma = 0.0, failure_mu = 0.0, failure_sigma = 0.0;
  uint64_t success_epoch = 0, failure_epoch = 0;
};

// The compiled plan with its variables' samplers.
struct Program : internal::PlanProgram {
  std::vector<VariableSampler> samplers = {};
  std::vector<int> drawn = {};  // the variables the compiled plan uses, in index order
};

// A buffer with a cache line of padding on either side, so that two workers' buffers
// never share a line (false sharing would bounce the line at every per-sample write).
template <typename T>
class PaddedBuffer {
 public:
  void Assign(std::size_t size, const T& value) {
    size_ = size;
    storage_.assign(size + 2 * kPad, value);
  }
  T* data() { return storage_.data() + kPad; }
  const T* data() const { return storage_.data() + kPad; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }

 private:
  static constexpr std::size_t kPad = (64 + sizeof(T) - 1) / sizeof(T);
  std::vector<T> storage_;
  std::size_t size_ = 0;
};

struct WorkerState {
  PaddedBuffer<VariableState> variables;
  PaddedBuffer<int> counters;
  PaddedBuffer<uint64_t> in_progress_epoch;
  PaddedBuffer<double> in_progress_success;  // per slot: P(success | elapsed, params)
  PaddedBuffer<double> stack;
  PaddedBuffer<uint64_t> failures;  // per plan node
};

struct BlockStats {
  uint64_t count = 0, successes = 0, within = 0, success_within = 0;
  ShiftedSums time, success_time, probability;
};

// P(success | the attempt has already run e seconds and the parameters):
// p Q_s / (p Q_s + (1 - p) Q_f), Q_o = Q((log e - mu_o) / sigma_o) the survival of the
// success and the failure durations at e (Bayes: the attempt is still running).
double InProgressSuccess(double p, double log_elapsed, double success_mu,
                         double success_sigma, double failure_mu, double failure_sigma) {
  if (p <= 0.0 || p >= 1.0) return p;
  const double log_success =
      std::log(p) + LogNormalSurvival((log_elapsed - success_mu) / success_sigma);
  const double log_failure =
      std::log1p(-p) + LogNormalSurvival((log_elapsed - failure_mu) / failure_sigma);
  if (!std::isfinite(log_success) && !std::isfinite(log_failure)) return p;
  return 1.0 / (1.0 + std::exp(log_failure - log_success));
}

SELFASSESS_HOT_INLINE double IntegerPower(double x, int k) {
  double result = 1.0;
  for (; k > 0; k >>= 1, x *= x) {
    if (k & 1) result *= x;
  }
  return result;
}

// One sample: the timed walk, then P(success | the sample's parameters).
struct Sampler {
  const Program& program;
  WorkerState& worker;

  // Draws the sample's duration parameters (mu, sigma) of one outcome of a variable from
  // `nig` when they have not been drawn in this sample (epoch) yet.
  SELFASSESS_HOT_INLINE static void DrawOnce(Xoshiro256PlusPlus& rng, uint64_t epoch,
                                             const NigSampler& nig, uint64_t& drawn_epoch,
                                             double& mu, double& sigma) {
    if (drawn_epoch == epoch) return;
    nig.Draw(rng, mu, sigma);
    drawn_epoch = epoch;
  }
  SELFASSESS_HOT_INLINE static void DrawSuccess(Xoshiro256PlusPlus& rng, uint64_t epoch,
                                                const VariableSampler& sampler,
                                                VariableState& state) {
    DrawOnce(rng, epoch, sampler.success, state.success_epoch, state.success_mu,
             state.success_sigma);
  }
  SELFASSESS_HOT_INLINE static void DrawFailure(Xoshiro256PlusPlus& rng, uint64_t epoch,
                                                const VariableSampler& sampler,
                                                VariableState& state) {
    DrawOnce(rng, epoch, sampler.failure, state.failure_epoch, state.failure_mu,
             state.failure_sigma);
  }
  void DrawBoth(Xoshiro256PlusPlus& rng, uint64_t epoch, int variable) {
    DrawSuccess(rng, epoch, program.samplers[variable], worker.variables[variable]);
    DrawFailure(rng, epoch, program.samplers[variable], worker.variables[variable]);
  }
  // P(success | elapsed, the sample's parameters) of in-progress slot `slot`, computed
  // once per sample.
  double InProgress(Xoshiro256PlusPlus& rng, uint64_t epoch, int slot, int variable,
                    double log_elapsed) {
    if (worker.in_progress_epoch[slot] != epoch) {
      worker.in_progress_epoch[slot] = epoch;
      DrawBoth(rng, epoch, variable);
      const VariableState& state = worker.variables[variable];
      worker.in_progress_success[slot] =
          InProgressSuccess(state.p, log_elapsed, state.success_mu, state.success_sigma,
                            state.failure_mu, state.failure_sigma);
    }
    return worker.in_progress_success[slot];
  }

  // One sample's walk through the program. Kept as one function on purpose, though it
  // is long: the interpreter's dispatch and its live state (pc, the time, the batched
  // log-durations, the pointers below) stay in registers across instructions, which a
  // call per instruction kind would spill: the hot path makes no calls.
  SELFASSESS_HOT_INLINE bool Walk(Xoshiro256PlusPlus& rng, uint64_t epoch, double& time_s,
                                  int& last_failure) {
    const Instruction* code = program.code.data();
    const VariableSampler* samplers = program.samplers.data();
    VariableState* variables = worker.variables.data();
    int* counters = worker.counters.data();
    // Log durations wait here and are exponentiated in batches: the exps do not steer
    // the walk, and independent exps pipeline where a chain of single ones would stall.
    constexpr int kBatch = 8;
    double pending[kBatch];
    int pending_count = 0;
    const auto flush = [&] {
      double sum = 0.0;
      for (int j = 0; j < pending_count; ++j) sum += internal::FastExp(pending[j]);
      time_s += sum;
      pending_count = 0;
    };
    for (int pc = 0;;) {
      const Instruction& instruction = code[pc];
      switch (instruction.op) {
        case Op::kLeafInProgress:
          if (worker.in_progress_epoch[instruction.slot] != epoch) {
            // The first run of the sample has been running elapsed_s: its outcome is
            // drawn with P(success | still running), then its duration given the
            // outcome and D > elapsed_s; only the remaining time counts.
            const double p = InProgress(rng, epoch, instruction.slot,
                                        instruction.variable, instruction.log_elapsed);
            const VariableState& state = variables[instruction.variable];
            double mu;
            double sigma;
            if (rng.Uniform() < p) {
              mu = state.success_mu;
              sigma = state.success_sigma;
              ++pc;
            } else {
              mu = state.failure_mu;
              sigma = state.failure_sigma;
              last_failure = instruction.node;
              pc = instruction.target;
            }
            const double z0 = (instruction.log_elapsed - mu) / sigma;
            const double z = internal::OnCopy(rng, [z0](Xoshiro256PlusPlus& copy) {
              return TruncatedStandardNormalAbove(copy, z0);
            });
            time_s += std::max(0.0, std::exp(mu + sigma * z) - instruction.elapsed_s);
            break;
          }
          [[fallthrough]];  // a later run (a retry) is a fresh attempt
        case Op::kLeaf: {
          VariableState& state = variables[instruction.variable];
          const VariableSampler& sampler = samplers[instruction.variable];
          double mu;
          double sigma;
          if (rng.Uniform() < state.p) {
            DrawSuccess(rng, epoch, sampler, state);
            mu = state.success_mu;
            sigma = state.success_sigma;
            ++pc;
          } else {
            DrawFailure(rng, epoch, sampler, state);
            mu = state.failure_mu;
            sigma = state.failure_sigma;
            last_failure = instruction.node;
            pc = instruction.target;
          }
          pending[pending_count++] = mu + sigma * StandardNormal(rng);
          if (pending_count == kBatch) flush();
          break;
        }
        case Op::kBranch:
          pc = rng.Uniform() < variables[instruction.variable].p ? pc + 1
                                                                 : instruction.target;
          break;
        case Op::kJump:
          pc = instruction.target;
          break;
        case Op::kSetCounter:
          counters[instruction.slot] = instruction.count;
          ++pc;
          break;
        case Op::kRetryFailed:
          pc = --counters[instruction.slot] > 0 ? instruction.target
                                                : instruction.fail_target;
          break;
        case Op::kLoop:
          pc = --counters[instruction.slot] > 0 ? instruction.target : pc + 1;
          break;
        case Op::kSucceed:
        case Op::kFail:
          flush();
          return instruction.op == Op::kSucceed;
      }
    }
  }

  // The stack program with its top cached in a register (`top`; the stack holds the
  // values below it): a chain of multiplications then waits on the multiplier alone,
  // not on a store and a reload of the stack slot at every step.
  SELFASSESS_HOT_INLINE double SuccessProbability(Xoshiro256PlusPlus& rng,
                                                  uint64_t epoch) {
    const VariableState* variables = worker.variables.data();
    double* below = worker.stack.data() - 1;  // the last value under the top
    double top = 0.0;
    for (const ProbabilityInstruction& instruction : program.probability) {
      switch (instruction.op) {
        case ProbabilityOp::kPush:
          *++below = top;
          top = variables[instruction.variable].p;
          break;
        case ProbabilityOp::kPushInProgress:
          *++below = top;
          top = InProgress(rng, epoch, instruction.slot, instruction.variable,
                           instruction.log_elapsed);
          break;
        case ProbabilityOp::kMultiplyBy:
          top *= variables[instruction.variable].p;
          break;
        case ProbabilityOp::kOne:
          *++below = top;
          top = 1.0;
          break;
        case ProbabilityOp::kMultiply:
          top *= *below--;
          break;
        case ProbabilityOp::kRetry:
          top = 1.0 - IntegerPower(1.0 - top, instruction.count);
          break;
        case ProbabilityOp::kPower:
          top = IntegerPower(top, instruction.count);
          break;
        case ProbabilityOp::kMix: {
          const double q = variables[instruction.variable].p;
          top = q * *below-- + (1.0 - q) * top;
          break;
        }
      }
    }
    return top;
  }
};

void RunBlock(const Program& program, const MonteCarloOptions& options, std::size_t block,
              WorkerState& worker, BlockStats& out, double* durations,
              uint8_t* outcomes) {
  const std::size_t begin = block * options.block_size;
  const std::size_t count = std::min(options.block_size, options.samples - begin);
  Xoshiro256PlusPlus rng = StreamFor(options.seed, block);
  for (VariableState& state : worker.variables) state = VariableState{};
  std::fill(worker.in_progress_epoch.begin(), worker.in_progress_epoch.end(), 0);
  Sampler sampler{program, worker};
  const double deadline_s = options.deadline_s.value_or(-1.0);  // -1: never within
  BlockStats stats;  // local: the neighbours in block_stats belong to other workers
  stats.count = count;
  for (std::size_t i = 0; i < count; ++i) {
    for (int v : program.drawn) worker.variables[v].p = program.samplers[v].p(rng);
    double time_s = 0.0;
    int last_failure = -1;
    const bool succeeded = sampler.Walk(rng, i + 1, time_s, last_failure);
    const double probability = sampler.SuccessProbability(rng, i + 1);
    if (i == 0) {
      stats.time.shift = stats.success_time.shift = time_s;
      stats.probability.shift = probability;
    }
    stats.time.Add(time_s);
    stats.probability.Add(probability);
    const bool within = time_s <= deadline_s;
    stats.within += within;
    if (succeeded) {
      ++stats.successes;
      stats.success_time.Add(time_s);
      stats.success_within += within;
    } else {
      ++worker.failures[last_failure];
    }
    if (durations != nullptr) {
      durations[begin + i] = time_s;
      outcomes[begin + i] = succeeded ? 1 : 0;
    }
  }
  out = stats;
}

}  // namespace

Result<void> MonteCarloOptions::Validate() const {
  const auto invalid = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "Monte Carlo options: " + what);
  };
  if (samples < 1 || samples > kMaxSamples) {
    return invalid(fmt::format("samples {} must be in [1, 2^32]", samples));
  }
  if (max_leaf_runs < 1) return invalid("max_leaf_runs 0 must be >= 1");
  if (threads < 0) return invalid(fmt::format("threads {} must be >= 0", threads));
  if (block_size < 1) return invalid("block_size 0 must be >= 1");
  for (double q : quantiles) {
    if (!(q > 0.0 && q < 1.0))
      return invalid(fmt::format("quantile {} must be in (0, 1)", q));
  }
  if (deadline_s && !(std::isfinite(*deadline_s) && *deadline_s >= 0.0)) {
    return invalid(fmt::format("deadline_s {} must be finite and >= 0", *deadline_s));
  }
  return Ok();
}

namespace {

// The compiled program of `plan` with one sampler per variable. Errors: the options',
// the plan's and the compiler's; kLimitExceeded for a plan whose worst case runs more
// than max_leaf_runs steps.
Result<Program> PrepareProgram(const Plan& plan, const MonteCarloOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = plan.Validate(); !valid) return std::unexpected(valid.error());
  Result<internal::PlanProgram> compiled = internal::CompilePlan(plan);
  if (!compiled) return std::unexpected(compiled.error());
  if (compiled->max_leaf_runs > options.max_leaf_runs) {
    return MakeError(
        ErrorCode::kLimitExceeded,
        fmt::format("one simulated execution of the plan may run {} steps, more "
                    "than max_leaf_runs {} (retries and repeats multiply)",
                    compiled->max_leaf_runs, options.max_leaf_runs));
  }
  Program program;
  static_cast<internal::PlanProgram&>(program) = std::move(*compiled);
  std::vector<bool> used(plan.variables.size(), false);
  std::vector<bool> timed(plan.variables.size(), false);
  for (const Instruction& instruction : program.code) {
    if (instruction.variable >= 0) used[instruction.variable] = true;
    if (instruction.op == Op::kLeaf || instruction.op == Op::kLeafInProgress) {
      timed[instruction.variable] = true;
    }
  }
  for (std::size_t v = 0; v < plan.variables.size(); ++v) {
    const PlanVariable& variable = plan.variables[v];
    // A variable no leaf times (a condition's q) never draws a duration; its samplers
    // hold the default NIG only so that the table stays indexed by variable.
    NormalInverseGamma success_nig;
    NormalInverseGamma failure_nig;
    if (timed[v]) {
      for (const auto& [nig, which] :
           {std::pair{&variable.success_duration, "success"},
            std::pair{&variable.failure_duration, "failure"}}) {
        if (auto valid = nig->Validate(); !valid) {
          return std::unexpected(valid.error().WithContext(
              fmt::format("plan variable '{}' {} duration", variable.name, which)));
        }
      }
      success_nig = variable.success_duration;
      failure_nig = variable.failure_duration;
    }
    program.samplers.push_back(
        VariableSampler{BetaDistribution(variable.beta.alpha(), variable.beta.beta()),
                        NigSampler(success_nig), NigSampler(failure_nig)});
    if (used[v]) program.drawn.push_back(static_cast<int>(v));
  }
  return program;
}

// What the blocks of one run write: each block its statistics, each worker its
// state, each sample its duration and outcome (when quantiles are asked).
struct RunBuffers {
  std::size_t blocks = 0;
  std::unique_ptr<double[]> durations;  // uninitialised: every sample writes its own
  std::unique_ptr<uint8_t[]> outcomes;  // 1: the sample succeeded
  std::vector<BlockStats> block_stats;
  std::vector<WorkerState> workers;     // one per thread
};

// The buffers of a run of `options` over `plan` on up to options.threads threads (never
// more than blocks). Errors: kLimitExceeded when they cannot be allocated.
Result<RunBuffers> AllocateBuffers(const Plan& plan, const Program& program,
                                   const MonteCarloOptions& options) {
  RunBuffers buffers;
  buffers.blocks = (options.samples + options.block_size - 1) / options.block_size;
  std::size_t threads = options.threads == 0
                            ? std::max(1u, std::thread::hardware_concurrency())
                            : static_cast<std::size_t>(options.threads);
  threads = std::min(threads, buffers.blocks);
  try {
    if (!options.quantiles.empty()) {
      buffers.durations.reset(new double[options.samples]);
      buffers.outcomes.reset(new uint8_t[options.samples]);
    }
    buffers.block_stats.resize(buffers.blocks);
    buffers.workers.resize(threads);
    for (WorkerState& worker : buffers.workers) {
      worker.variables.Assign(plan.variables.size(), VariableState{});
      worker.counters.Assign(static_cast<std::size_t>(program.counter_slots), 0);
      worker.in_progress_epoch.Assign(static_cast<std::size_t>(program.in_progress_slots),
                                      0);
      worker.in_progress_success.Assign(
          static_cast<std::size_t>(program.in_progress_slots), 0.0);
      worker.stack.Assign(static_cast<std::size_t>(program.stack_depth) + 1, 0.0);
      worker.failures.Assign(plan.nodes.size(), 0);
    }
  } catch (const std::bad_alloc&) {
    return MakeError(
        ErrorCode::kLimitExceeded,
        fmt::format("cannot allocate the buffers of {} samples", options.samples));
  }
  return buffers;
}

// Runs every block, the workers pulling the next block from a shared counter; the
// calling thread is the first worker. A thread that cannot be started leaves its
// blocks to the others (the result does not depend on who ran a block).
void RunBlocks(const Program& program, const MonteCarloOptions& options,
               RunBuffers& buffers) {
  std::atomic<std::size_t> next_block{0};
  const auto work = [&](WorkerState& worker) {
    for (std::size_t block;
         (block = next_block.fetch_add(1, std::memory_order_relaxed)) < buffers.blocks;) {
      RunBlock(program, options, block, worker, buffers.block_stats[block],
               buffers.durations.get(), buffers.outcomes.get());
    }
  };
  std::vector<std::jthread> pool;
  for (std::size_t w = 1; w < buffers.workers.size(); ++w) {
    try {
      pool.emplace_back(work, std::ref(buffers.workers[w]));
    } catch (const std::system_error&) {
      break;  // fewer threads: the blocks left are pulled by those running
    }
  }
  work(buffers.workers[0]);
  // The pool's threads join as it goes out of scope: every block has then run.
}

// The quantiles of the successful samples' durations and of all samples'. Errors:
// kLimitExceeded when the successful durations cannot be gathered.
Result<void> DurationQuantiles(const MonteCarloOptions& options, const RunBuffers& buffers,
                               uint64_t successes, MonteCarloResult& result) {
  std::unique_ptr<double[]> successful;  // successes + 1 slots: see the loop
  try {
    successful.reset(new double[successes + 1]);
  } catch (const std::bad_alloc&) {
    return MakeError(
        ErrorCode::kLimitExceeded,
        fmt::format("cannot allocate the durations of {} successful samples", successes));
  }
  // Branch-free: every duration is written at the next free slot, which only a
  // success claims (the outcomes are coin flips to a branch predictor).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < options.samples; ++i) {
    successful[kept] = buffers.durations[i];
    kept += buffers.outcomes[i];
  }
  // The two selections touch disjoint buffers: with a second worker, one runs beside
  // the other (they were the serial tail of a run, a tenth of it on two threads).
  const auto success_quantiles = [&] {
    if (kept > 0) {
      result.success_duration_quantiles_s =
          Quantiles(std::span<double>(successful.get(), kept), options.quantiles);
    }
  };
  std::jthread beside;
  if (buffers.workers.size() > 1 && kept > 0) {
    try {
      beside = std::jthread(success_quantiles);
    } catch (const std::system_error&) {
      // No thread: both selections run here, one after the other.
    }
  }
  result.duration_quantiles_s = Quantiles(
      std::span<double>(buffers.durations.get(), options.samples), options.quantiles);
  if (beside.joinable()) {
    beside.join();
  } else {
    success_quantiles();
  }
  return Ok();
}

// The figures of a run from its blocks, combined in block order.
Result<MonteCarloResult> CombineBlocks(const Plan& plan, const MonteCarloOptions& options,
                                       const RunBuffers& buffers) {
  MonteCarloResult result;
  result.samples = options.samples;
  Moments time, success_time, probability;
  uint64_t successes = 0, within = 0, success_within = 0;
  for (const BlockStats& stats : buffers.block_stats) {
    time.Add(static_cast<double>(stats.count), stats.time);
    success_time.Add(static_cast<double>(stats.successes), stats.success_time);
    probability.Add(static_cast<double>(stats.count), stats.probability);
    successes += stats.successes;
    within += stats.within;
    success_within += stats.success_within;
  }
  result.success = Proportion(successes, options.samples);
  result.success_variance = probability.Variance();
  result.duration_mean_s = time.Mean();
  result.success_duration_mean_s = success_time.Mean();
  if (options.deadline_s) {
    result.within_deadline = Proportion(within, options.samples);
    result.success_within_deadline = Proportion(success_within, options.samples);
  }
  if (buffers.durations) {
    if (auto gathered = DurationQuantiles(options, buffers, successes, result); !gathered) {
      return std::unexpected(gathered.error());
    }
  }
  result.failure_share.assign(plan.nodes.size(), 0.0);
  for (std::size_t node = 0; node < plan.nodes.size(); ++node) {
    uint64_t failures = 0;
    for (const WorkerState& worker : buffers.workers) failures += worker.failures[node];
    result.failure_share[node] =
        static_cast<double>(failures) / static_cast<double>(options.samples);
  }
  return result;
}

}  // namespace

Result<MonteCarloResult> SimulatePlan(const Plan& plan, const MonteCarloOptions& options) {
  auto program = PrepareProgram(plan, options);
  if (!program) return std::unexpected(program.error());
  auto buffers = AllocateBuffers(plan, *program, options);
  if (!buffers) return std::unexpected(buffers.error());
  RunBlocks(*program, options, *buffers);
  return CombineBlocks(plan, options, *buffers);
}

}  // namespace selfassess
