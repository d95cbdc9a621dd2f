#include "estimators/plan_monte_carlo.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <new>
#include <span>
#include <system_error>
#include <thread>

#include "estimators/random.h"

namespace selfassess {
namespace {

constexpr std::size_t kMaxInstructions = std::size_t{1} << 20;
constexpr int kMaxDepth = 10000;
constexpr std::size_t kMaxSamples = std::size_t{1} << 32;

// The walk's instruction set. Jumps replace the recursion of the plan tree: a failing
// leaf jumps to the failure handler of its innermost retry, or to kFail at the end.
enum class Op : uint8_t {
  kLeaf,            // run leaf `node` of `variable`: success: next; failure: goto target
  kLeafInProgress,  // the same; its first run per sample is conditioned on elapsed_s
  kBranch,          // with probability q of condition `variable`: next, else goto target
  kJump,            // goto target
  kSetCounter,      // counters[slot] = count; next
  kRetryFailed,     // --counters[slot] > 0 ? goto target (the body) : goto fail_target
  kLoop,            // --counters[slot] > 0 ? goto target (the body) : next
  kSucceed,         // the sample ends in success
  kFail,            // the sample ends in failure
};

struct Instruction {
  Op op = Op::kSucceed;
  int variable = -1;
  int node = -1;
  int slot = -1;         // a counter slot, or the in-progress slot of kLeafInProgress
  int target = -1;       // a label while compiling, a pc afterwards
  int fail_target = -1;  // kRetryFailed
  int count = 0;         // kSetCounter
  double elapsed_s = 0.0;
  double log_elapsed = 0.0;
};

// The success probability given the sample's p and q, P(success | parameters), as a
// stack program: given the parameters, all runs are independent, so a sequence
// multiplies, retry k is 1 - (1 - x)^k, repeat k is x^k, an if mixes by q.
enum class ProbabilityOp : uint8_t {
  kPush,
  kMultiplyBy,
  kOne,
  kMultiply,
  kRetry,
  kPower,
  kMix
};
struct ProbabilityInstruction {
  ProbabilityOp op;
  int variable = -1;  // kPush, kMultiplyBy, kMix (the condition)
  int count = 0;      // kRetry, kPower
};

class Compiler {
 public:
  explicit Compiler(const Plan& plan) : plan_(plan) {}

  Result<void> Compile() {
    // Shared nodes expand at every use: bound the size first, without emitting.
    std::vector<std::size_t> memo(plan_.nodes.size(), kUnknown);
    if (Size(plan_.root, memo, 0) > kMaxInstructions) return TooLarge();
    const int fail = NewLabel();
    if (auto emitted = Emit(plan_.root, fail, 0); !emitted) return emitted;
    code_.push_back({.op = Op::kSucceed});
    Bind(fail);
    code_.push_back({.op = Op::kFail});
    if (code_.size() > kMaxInstructions) return TooLarge();
    for (Instruction& instruction : code_) {
      if (instruction.target >= 0) instruction.target = label_pc_[instruction.target];
      if (instruction.fail_target >= 0) {
        instruction.fail_target = label_pc_[instruction.fail_target];
      }
    }
    int depth = 0;
    for (const ProbabilityInstruction& instruction : probability_) {
      const ProbabilityOp op = instruction.op;
      depth += op == ProbabilityOp::kPush || op == ProbabilityOp::kOne       ? 1
               : op == ProbabilityOp::kMultiply || op == ProbabilityOp::kMix ? -1
                                                                             : 0;
      stack_depth_ = std::max(stack_depth_, depth);
    }
    return Ok();
  }

  std::vector<Instruction> code_;
  std::vector<ProbabilityInstruction> probability_;
  int counter_slots_ = 0;
  int in_progress_slots_ = 0;
  int stack_depth_ = 0;

 private:
  static std::unexpected<Error> TooLarge() {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("the plan compiles to more than {} instructions (shared "
                                 "nodes expand at every use)",
                                 kMaxInstructions));
  }
  static constexpr std::size_t kUnknown = ~std::size_t{0};
  // The instructions Emit writes for node `id` (saturating at kMaxInstructions + 1).
  std::size_t Size(PlanNodeId id, std::vector<std::size_t>& memo, int depth) const {
    if (memo[id] != kUnknown) return memo[id];
    if (depth > kMaxDepth) return kMaxInstructions + 1;  // Emit reports the depth
    const PlanNode& node = plan_.nodes[id];
    const auto child = [&](std::size_t index) {
      return Size(node.children[index], memo, depth + 1);
    };
    std::size_t size = 0;
    switch (node.kind) {
      case PlanNode::Kind::kLeaf:
        size = 1;
        break;
      case PlanNode::Kind::kSequence:
        for (std::size_t i = 0; i < node.children.size(); ++i) size += child(i);
        break;
      case PlanNode::Kind::kChoose:
        size = child(static_cast<std::size_t>(node.chosen));
        break;
      case PlanNode::Kind::kIf:
        size = node.decided ? child(*node.decided ? 0 : 1) : 2 + child(0) + child(1);
        break;
      case PlanNode::Kind::kRetry:
        size = child(0) + (node.count == 1 ? 0 : 3);
        break;
      case PlanNode::Kind::kRepeat:
        size = node.count == 0 ? 0 : child(0) + (node.count == 1 ? 0 : 2);
        break;
    }
    return memo[id] = std::min(size, kMaxInstructions + 1);
  }
  int NewLabel() {
    label_pc_.push_back(-1);
    return static_cast<int>(label_pc_.size() - 1);
  }
  void Bind(int label) { label_pc_[label] = static_cast<int>(code_.size()); }
  void Probability(ProbabilityOp op, int variable = -1, int count = 0) {
    probability_.push_back({op, variable, count});
  }

  Result<void> Emit(PlanNodeId id, int fail, int depth) {
    if (depth > kMaxDepth) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("the plan nests deeper than {} nodes", kMaxDepth));
    }
    if (code_.size() > kMaxInstructions) return TooLarge();
    const PlanNode& node = plan_.nodes[id];
    const auto invalid = [id](std::string what) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("plan node {}: {}", id, what));
    };
    const auto child = [&](std::size_t index, int child_fail) {
      return Emit(node.children[index], child_fail, depth + 1);
    };
    switch (node.kind) {
      case PlanNode::Kind::kLeaf: {
        const PlanVariable& variable = plan_.variables[node.variable];
        if (variable.kind != PlanVariable::Kind::kAction) {
          return invalid(fmt::format("leaf of condition variable '{}'", variable.name));
        }
        if (!std::isfinite(node.elapsed_s) || node.elapsed_s < 0.0) {
          return invalid(
              fmt::format("elapsed_s {} must be finite and >= 0", node.elapsed_s));
        }
        Instruction leaf{
            .op = Op::kLeaf, .variable = node.variable, .node = id, .target = fail};
        if (node.elapsed_s > 0.0) {
          leaf.op = Op::kLeafInProgress;
          leaf.slot = in_progress_slots_++;
          leaf.elapsed_s = node.elapsed_s;
          leaf.log_elapsed = std::log(node.elapsed_s);
        }
        code_.push_back(leaf);
        Probability(ProbabilityOp::kPush, node.variable);
        return Ok();
      }
      case PlanNode::Kind::kSequence:
        if (node.children.empty()) Probability(ProbabilityOp::kOne);
        for (std::size_t i = 0; i < node.children.size(); ++i) {
          const std::size_t before = probability_.size();
          if (auto emitted = child(i, fail); !emitted) return emitted;
          if (i == 0) continue;
          if (probability_.size() == before + 1 &&
              probability_.back().op == ProbabilityOp::kPush) {
            probability_.back().op = ProbabilityOp::kMultiplyBy;  // fuse a leaf's push
          } else {
            Probability(ProbabilityOp::kMultiply);
          }
        }
        return Ok();
      case PlanNode::Kind::kChoose:
        return child(static_cast<std::size_t>(node.chosen), fail);
      case PlanNode::Kind::kIf: {
        if (node.decided) return child(*node.decided ? 0 : 1, fail);
        const PlanVariable& condition = plan_.variables[node.condition];
        if (condition.kind != PlanVariable::Kind::kCondition) {
          return invalid(fmt::format("if on action variable '{}'", condition.name));
        }
        const int otherwise = NewLabel();
        const int end = NewLabel();
        code_.push_back(
            {.op = Op::kBranch, .variable = node.condition, .target = otherwise});
        if (auto emitted = child(0, fail); !emitted) return emitted;
        code_.push_back({.op = Op::kJump, .target = end});
        Bind(otherwise);
        if (auto emitted = child(1, fail); !emitted) return emitted;
        Bind(end);
        Probability(ProbabilityOp::kMix, node.condition);
        return Ok();
      }
      case PlanNode::Kind::kRetry: {
        if (node.count == 1) return child(0, fail);
        const int slot = counter_slots_++;
        const int body = NewLabel();
        const int handler = NewLabel();
        const int end = NewLabel();
        code_.push_back({.op = Op::kSetCounter, .slot = slot, .count = node.count});
        Bind(body);
        if (auto emitted = child(0, handler); !emitted) return emitted;
        code_.push_back({.op = Op::kJump, .target = end});
        Bind(handler);
        code_.push_back(
            {.op = Op::kRetryFailed, .slot = slot, .target = body, .fail_target = fail});
        Bind(end);
        Probability(ProbabilityOp::kRetry, -1, node.count);
        return Ok();
      }
      case PlanNode::Kind::kRepeat: {
        if (node.count == 0) {
          Probability(ProbabilityOp::kOne);
          return Ok();
        }
        if (node.count == 1) return child(0, fail);
        const int slot = counter_slots_++;
        const int body = NewLabel();
        code_.push_back({.op = Op::kSetCounter, .slot = slot, .count = node.count});
        Bind(body);
        if (auto emitted = child(0, fail); !emitted) return emitted;
        code_.push_back({.op = Op::kLoop, .slot = slot, .target = body});
        Probability(ProbabilityOp::kPower, -1, node.count);
        return Ok();
      }
    }
    return invalid("unknown node kind");
  }

  const Plan& plan_;
  std::vector<int> label_pc_;
};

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

struct Program {
  std::vector<Instruction> code = {};
  std::vector<ProbabilityInstruction> probability = {};
  std::vector<VariableSampler> samplers = {};
  std::vector<int> drawn = {};  // the variables the compiled plan uses, in index order
  int counter_slots = 0, in_progress_slots = 0, stack_depth = 0;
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
  PaddedBuffer<double> stack;
  PaddedBuffer<uint64_t> failures;  // per plan node
};

// Sums of x - shift and its powers 2..4 (shift: the block's first value, for accuracy).
struct ShiftedSums {
  double shift = 0.0;
  double s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;
  SELFASSESS_HOT_INLINE void Add(double x) {
    const double d = x - shift;
    const double d2 = d * d;
    s1 += d;
    s2 += d2;
    s3 += d2 * d;
    s4 += d2 * d2;
  }
};

struct BlockStats {
  uint64_t count = 0, successes = 0, within = 0, success_within = 0;
  ShiftedSums time, success_time, probability;
};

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
        case Op::kLeaf:
        case Op::kLeafInProgress: {
          VariableState& state = variables[instruction.variable];
          const VariableSampler& sampler = samplers[instruction.variable];
          double mu;
          double sigma;
          if (rng.Uniform() < state.p) {
            if (state.success_epoch != epoch) {
              sampler.success.Draw(rng, state.success_mu, state.success_sigma);
              state.success_epoch = epoch;
            }
            mu = state.success_mu;
            sigma = state.success_sigma;
            ++pc;
          } else {
            if (state.failure_epoch != epoch) {
              sampler.failure.Draw(rng, state.failure_mu, state.failure_sigma);
              state.failure_epoch = epoch;
            }
            mu = state.failure_mu;
            sigma = state.failure_sigma;
            last_failure = instruction.node;
            pc = instruction.target;
          }
          if (instruction.op == Op::kLeafInProgress &&
              worker.in_progress_epoch[instruction.slot] != epoch) {
            worker.in_progress_epoch[instruction.slot] = epoch;
            const double z0 = (instruction.log_elapsed - mu) / sigma;
            const double z = internal::OnCopy(rng, [z0](Xoshiro256PlusPlus& copy) {
              return TruncatedStandardNormalAbove(copy, z0);
            });
            time_s += std::max(0.0, std::exp(mu + sigma * z) - instruction.elapsed_s);
          } else {
            pending[pending_count++] = mu + sigma * StandardNormal(rng);
            if (pending_count == kBatch) flush();
          }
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

  SELFASSESS_HOT_INLINE double SuccessProbability() {
    const VariableState* variables = worker.variables.data();
    double* top = worker.stack.data() - 1;
    for (const ProbabilityInstruction& instruction : program.probability) {
      switch (instruction.op) {
        case ProbabilityOp::kPush:
          *++top = variables[instruction.variable].p;
          break;
        case ProbabilityOp::kMultiplyBy:
          *top *= variables[instruction.variable].p;
          break;
        case ProbabilityOp::kOne:
          *++top = 1.0;
          break;
        case ProbabilityOp::kMultiply:
          top[-1] *= top[0];
          --top;
          break;
        case ProbabilityOp::kRetry:
          *top = 1.0 - IntegerPower(1.0 - *top, instruction.count);
          break;
        case ProbabilityOp::kPower:
          *top = IntegerPower(*top, instruction.count);
          break;
        case ProbabilityOp::kMix: {
          const double q = variables[instruction.variable].p;
          top[-1] = q * top[-1] + (1.0 - q) * top[0];
          --top;
          break;
        }
      }
    }
    return *top;
  }
};

void RunBlock(const Program& program, const MonteCarloOptions& options, std::size_t block,
              WorkerState& worker, BlockStats& out, double* durations) {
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
    const double probability = sampler.SuccessProbability();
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
    if (durations != nullptr) durations[begin + i] = time_s;
  }
  out = stats;
}

// Count, mean and central moments M2..M4 (sums of powers of deviations), combined
// pairwise in block order (Chan, Golub & LeVeque 1979; Pebay 2008 for M3, M4).
struct Moments {
  double n = 0.0, mean = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;

  void Add(double nb, const ShiftedSums& sums) {
    if (nb == 0.0) return;
    const double d = sums.s1 / nb;  // block mean - shift
    const double b2 = std::max(0.0, sums.s2 - sums.s1 * d);
    const double b3 = sums.s3 - 3.0 * d * sums.s2 + 2.0 * nb * d * d * d;
    const double b4 =
        sums.s4 - 4.0 * d * sums.s3 + 6.0 * d * d * sums.s2 - 3.0 * nb * d * d * d * d;
    const double na = n;
    const double total = na + nb;
    const double delta = (sums.shift + d) - mean;
    const double delta2 = delta * delta;
    m4 += b4 +
          delta2 * delta2 * na * nb * (na * na - na * nb + nb * nb) /
              (total * total * total) +
          6.0 * delta2 * (na * na * b2 + nb * nb * m2) / (total * total) +
          4.0 * delta * (na * b3 - nb * m3) / total;
    m3 += b3 + delta2 * delta * na * nb * (na - nb) / (total * total) +
          3.0 * delta * (na * b2 - nb * m2) / total;
    m2 += b2 + delta2 * na * nb / total;
    mean += delta * nb / total;
    n = total;
  }
  // The mean and s / sqrt(n).
  MonteCarloFigure Mean() const {
    if (n == 0.0) return {};
    return {mean, n > 1.0 ? std::sqrt(m2 / (n - 1.0) / n) : 0.0};
  }
  // The sample variance and its SE sqrt((m4 - m2^2) / n) with the moments over n.
  MonteCarloFigure Variance() const {
    if (n < 2.0) return {};
    const double spread = m2 / n;
    return {m2 / (n - 1.0), std::sqrt(std::max(0.0, m4 / n - spread * spread) / n)};
  }
};

MonteCarloFigure Proportion(uint64_t hits, std::size_t n) {
  const double p = static_cast<double>(hits) / static_cast<double>(n);
  return {p, std::sqrt(p * (1.0 - p) / static_cast<double>(n))};
}

// Puts the order statistics of the sorted `ranks` (offsets from `base`, all within
// [first, last)) in place: nth_element at the middle rank, then each side.
void SelectRanks(double* first, double* last, const std::size_t* rank_first,
                 const std::size_t* rank_last, double* base) {
  if (rank_first == rank_last) return;
  const std::size_t* middle = rank_first + (rank_last - rank_first) / 2;
  double* nth = base + *middle;
  std::nth_element(first, nth, last);
  SelectRanks(first, nth, rank_first, middle, base);
  SelectRanks(nth + 1, last, middle + 1, rank_last, base);
}

// The order statistics x_(r) at the sorted, distinct `ranks` (x is reordered). A large
// sample first brackets each rank between two order statistics of a stride subsample
// of n / 64, +-4 sd of the subsample rank (Floyd & Rivest 1975), collects the elements
// inside each bracket in one branch-free pass and selects among them; a bracket that
// misses or overflows (a chance near 1e-4) falls back to selecting in the whole sample.
std::vector<double> OrderStatistics(std::span<double> x,
                                    const std::vector<std::size_t>& ranks) {
  const std::size_t n = x.size();
  const std::size_t m = std::min<std::size_t>(n / 64, 16384);
  std::vector<double> values(ranks.size());
  const auto select = [&](std::span<double> v, const std::vector<std::size_t>& local,
                          std::size_t first_value) {
    SelectRanks(v.data(), v.data() + v.size(), local.data(), local.data() + local.size(),
                v.data());
    for (std::size_t t = 0; t < local.size(); ++t) values[first_value + t] = v[local[t]];
  };
  struct Bracket {
    double low, high;
    double lo_rank, hi_rank;           // in the subsample
    std::size_t first_rank, end_rank;  // indices into ranks
    std::size_t below = 0, count = 0;
    std::vector<double> inside = {};  // capacity + 1 slots (the last one is scratch)
  };
  std::vector<Bracket> brackets;
  bool bracketed = n >= 64 * 1024;
  if (bracketed) {
    std::vector<double> sample(m);
    for (std::size_t i = 0; i < m; ++i) sample[i] = x[i * (n / m)];
    std::sort(sample.begin(), sample.end());
    const double size = static_cast<double>(m);
    for (std::size_t t = 0; t < ranks.size(); ++t) {
      const double q = (static_cast<double>(ranks[t]) + 0.5) / static_cast<double>(n);
      const double margin = 4.0 * std::sqrt(size * q * (1.0 - q)) + 4.0;
      const double lo = std::max(-1.0, std::floor(q * size - margin));
      const double hi = std::min(size, std::ceil(q * size + margin));
      const double low = lo < 0 ? -HUGE_VAL : sample[static_cast<std::size_t>(lo)];
      const double high = hi >= size ? HUGE_VAL : sample[static_cast<std::size_t>(hi)];
      if (!brackets.empty() && low <= brackets.back().high) {
        brackets.back().high = std::max(brackets.back().high, high);
        brackets.back().hi_rank = hi;
        brackets.back().end_rank = t + 1;
      } else {
        brackets.push_back(Bracket{low, high, lo, hi, t, t + 1});
      }
    }
    for (Bracket& bracket : brackets) {  // the expected count and a generous margin
      const double expected = (bracket.hi_rank - bracket.lo_rank + 1) / size * n;
      bracket.inside.resize(static_cast<std::size_t>(1.25 * expected) + 4096 + 1);
    }
    for (std::size_t i = 0; i < n && bracketed; ++i) {
      const double v = x[i];
      for (Bracket& bracket : brackets) {
        bracket.below += v < bracket.low;
        bracket.inside[bracket.count] = v;
        bracket.count += (v >= bracket.low) & (v <= bracket.high);
        bracketed = bracketed && bracket.count + 1 < bracket.inside.size();
      }
    }
  }
  for (std::size_t b = 0; bracketed && b < brackets.size(); ++b) {
    Bracket& bracket = brackets[b];
    std::vector<std::size_t> local;
    for (std::size_t t = bracket.first_rank; t < bracket.end_rank && bracketed; ++t) {
      bracketed = ranks[t] >= bracket.below && ranks[t] - bracket.below < bracket.count;
      local.push_back(ranks[t] - bracket.below);
    }
    if (bracketed)
      select(std::span<double>(bracket.inside.data(), bracket.count), local,
             bracket.first_rank);
  }
  if (!bracketed) select(x, ranks, 0);
  return values;
}

// The quantile figures of `durations` (reordered by the selection).
std::vector<std::pair<double, MonteCarloFigure>> Quantiles(
    std::span<double> durations, const std::vector<double>& levels) {
  const std::size_t n = durations.size();
  std::vector<std::size_t> ranks;
  const auto ranks_of = [n](double q) {
    const double h = static_cast<double>(n - 1) * q;
    const auto lower = static_cast<std::size_t>(std::floor(h));
    const auto j = static_cast<std::size_t>(std::llround(h));
    const auto k = static_cast<std::size_t>(
        std::ceil(std::sqrt(static_cast<double>(n) * q * (1.0 - q))));
    return std::array<std::size_t, 4>{lower, std::min(lower + 1, n - 1),
                                      j > k ? j - k : 0, std::min(n - 1, j + k)};
  };
  for (double q : levels) {
    for (std::size_t rank : ranks_of(q)) ranks.push_back(rank);
  }
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  const std::vector<double> values = OrderStatistics(durations, ranks);
  const auto at = [&](std::size_t rank) {
    return values[std::lower_bound(ranks.begin(), ranks.end(), rank) - ranks.begin()];
  };
  std::vector<std::pair<double, MonteCarloFigure>> figures;
  for (double q : levels) {
    const auto [lower, upper, interval_low, interval_high] = ranks_of(q);
    const double fraction = static_cast<double>(n - 1) * q - static_cast<double>(lower);
    figures.emplace_back(q,
                         MonteCarloFigure{at(lower) + fraction * (at(upper) - at(lower)),
                                          0.5 * (at(interval_high) - at(interval_low))});
  }
  return figures;
}

}  // namespace

Result<void> MonteCarloOptions::Validate() const {
  const auto invalid = [](std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, "Monte Carlo options: " + what);
  };
  if (samples < 1 || samples > kMaxSamples) {
    return invalid(fmt::format("samples {} must be in [1, 2^32]", samples));
  }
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

Result<MonteCarloResult> SimulatePlan(const Plan& plan,
                                      const MonteCarloOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = plan.Validate(); !valid) return std::unexpected(valid.error());
  Compiler compiler(plan);
  if (auto compiled = compiler.Compile(); !compiled)
    return std::unexpected(compiled.error());

  Program program{.code = std::move(compiler.code_),
                  .probability = std::move(compiler.probability_),
                  .counter_slots = compiler.counter_slots_,
                  .in_progress_slots = compiler.in_progress_slots_,
                  .stack_depth = compiler.stack_depth_};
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
    NormalInverseGamma success_nig;  // placeholders for variables no leaf times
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

  const std::size_t blocks =
      (options.samples + options.block_size - 1) / options.block_size;
  std::size_t threads = options.threads == 0
                            ? std::max(1u, std::thread::hardware_concurrency())
                            : static_cast<std::size_t>(options.threads);
  threads = std::min(threads, blocks);
  std::unique_ptr<double[]> durations;  // uninitialised: every sample writes its own
  std::vector<BlockStats> block_stats;
  std::vector<WorkerState> workers;
  try {
    if (!options.quantiles.empty()) durations.reset(new double[options.samples]);
    block_stats.resize(blocks);
    workers.resize(threads);
    for (WorkerState& worker : workers) {
      worker.variables.Assign(plan.variables.size(), VariableState{});
      worker.counters.Assign(static_cast<std::size_t>(program.counter_slots), 0);
      worker.in_progress_epoch.Assign(static_cast<std::size_t>(program.in_progress_slots),
                                      0);
      worker.stack.Assign(static_cast<std::size_t>(program.stack_depth) + 1, 0.0);
      worker.failures.Assign(plan.nodes.size(), 0);
    }
  } catch (const std::bad_alloc&) {
    return MakeError(
        ErrorCode::kLimitExceeded,
        fmt::format("cannot allocate the buffers of {} samples", options.samples));
  }

  std::atomic<std::size_t> next_block{0};
  const auto work = [&](WorkerState& worker) {
    for (std::size_t block;
         (block = next_block.fetch_add(1, std::memory_order_relaxed)) < blocks;) {
      RunBlock(program, options, block, worker, block_stats[block], durations.get());
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t w = 1; w < threads; ++w) {
      try {
        pool.emplace_back(work, std::ref(workers[w]));
      } catch (const std::system_error&) {
        break;  // fewer threads: the blocks left are pulled by those running
      }
    }
    work(workers[0]);
  }  // joins

  MonteCarloResult result;
  result.samples = options.samples;
  Moments time, success_time, probability;
  uint64_t successes = 0, within = 0, success_within = 0;
  for (const BlockStats& stats : block_stats) {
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
  if (durations) {
    result.duration_quantiles_s =
        Quantiles(std::span<double>(durations.get(), options.samples), options.quantiles);
  }
  result.failure_share.assign(plan.nodes.size(), 0.0);
  for (std::size_t node = 0; node < plan.nodes.size(); ++node) {
    uint64_t failures = 0;
    for (const WorkerState& worker : workers) failures += worker.failures[node];
    result.failure_share[node] =
        static_cast<double>(failures) / static_cast<double>(options.samples);
  }
  return result;
}

}  // namespace selfassess
