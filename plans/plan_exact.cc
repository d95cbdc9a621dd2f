#include "plans/plan_exact.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "plans/positive_polynomial.h"
#include "model/number_format.h"

namespace selfassess {
namespace {

using internal::Constant;
using internal::DropUnusedVariables;
using internal::Exponent;
using internal::kMaxDegree;
using internal::Monomial;
using internal::MultiplyByPower;
using internal::Piece;
using internal::Poly;
using internal::PolyArithmetic;
using internal::PolyMoments;
using internal::Power;
using internal::SmallPodVector;

// A node's success S = coefficient * prod(monomial) * prod(factors), the factors over
// pairwise disjoint variables, none in `monomial`; and its failure F when a retry
// above needs it (else zero).
struct Value {
  double coefficient = 1.0;
  SmallPodVector<Power, 2> monomial;  // sorted by var
  std::vector<Poly> factors;          // each with two or more terms
  Poly failure;
};

// The Beta posteriors of the plan's variables, by index.
std::vector<BetaBernoulli> Betas(const Plan& plan) {
  std::vector<BetaBernoulli> betas;
  betas.reserve(plan.variables.size());
  for (const PlanVariable& variable : plan.variables) betas.push_back(variable.beta);
  return betas;
}

// One evaluation of one plan. Operations return false when the expansion passes the
// limits (reason() says which); that is a fallback, not an error.
class Engine {
 public:
  Engine(const Plan& plan, const ExactOptions& options, int pinned, double pinned_p)
      : plan_(plan),
        options_(options),
        arithmetic_(options.max_terms, options.max_work),
        moments_(Betas(plan), pinned, pinned_p) {
    const std::size_t count = plan.variables.size();
    stamp_of_.assign(count, 0);
    in_factor_.assign(count, 0);
    up_.assign(count, 0);
    down_.assign(count, 0);
    union_find_.assign(count, 0);
    group_.assign(count, -1);
  }
  bool Evaluate(ExactSuccess& result);
  // Why Evaluate gave up, at which plan node. REQUIRES: Evaluate returned false.
  std::string reason() const;

 private:
  bool GiveUp(const std::string& why) {
    why_ = why;
    return false;
  }
  bool Expand(const Value& value, Poly& out);
  void ToValue(Poly poly, Value& value) const;
  Value LeafValue(int var, bool need_failure) const;
  bool CombineProduct(std::vector<Value>::iterator begin,
                      std::vector<Value>::iterator end, const int* leaf_begin,
                      const int* leaf_end, Value& out);
  bool Complete(PlanNodeId id, bool need_failure, std::size_t value_base,
                std::size_t leaf_base, Value& out);
  // Complete for one kind of node; `children` points at its children's values.
  using ValueIt = std::vector<Value>::iterator;
  bool CompleteSequence(ValueIt children, bool need_failure, std::size_t leaf_base,
                        Value& out);
  bool CompleteIf(const PlanNode& node, ValueIt children, bool need_failure, Value& out);
  bool CompleteRetry(const PlanNode& node, ValueIt children, bool need_failure, Value& out);
  bool CompleteRepeat(const PlanNode& node, ValueIt children, bool need_failure, Value& out);
  // Union-find over the variables stamped in this round.
  void Touch(int var) {
    if (stamp_of_[var] == stamp_) return;
    stamp_of_[var] = stamp_;
    up_[var] = down_[var] = 0;
    union_find_[var] = var;
    group_[var] = -1;
    touched_.push_back(var);
  }
  int Find(int var) {
    while (union_find_[var] != var)
      var = union_find_[var] = union_find_[union_find_[var]];
    return var;
  }

  const Plan& plan_;
  const ExactOptions& options_;
  PlanNodeId current_ = 0;
  std::string why_;  // GiveUp's reason; arithmetic_ keeps its own
  PolyArithmetic arithmetic_;
  PolyMoments moments_;
  std::vector<Value> values_;   // finished children of the open frames, in order
  // Leaf children of open sequences (success only): the first leaf_count_ entries of
  // leaf_vars_, which only grows (no zero-filling at every run of leaves).
  std::vector<int> leaf_vars_;
  std::size_t leaf_count_ = 0;
  std::vector<std::uint32_t> stamp_of_, in_factor_;
  std::uint32_t stamp_ = 0;
  std::vector<Exponent> up_, down_;
  std::vector<int> union_find_, group_, touched_;
  std::vector<Poly> pending_;
  std::vector<int> group_of_;  // CombineProduct: each pending factor's group
  std::vector<std::size_t> offsets_, cursor_;
  std::vector<const Poly*> members_;  // the pending factors, grouped
  std::vector<Poly> products_;        // a sequence's prefix products S1 ... S_{i-1} F_i
  std::vector<Piece> pieces_;
};

std::string Engine::reason() const {
  std::string why = why_;
  switch (arithmetic_.failure()) {
    case PolyArithmetic::Failure::kNone:
      break;
    case PolyArithmetic::Failure::kTooManyTerms:
      why = fmt::format("a factor would exceed {} terms (ExactOptions::max_terms)",
                        options_.max_terms);
      break;
    case PolyArithmetic::Failure::kTooMuchWork:
      why = fmt::format(
          "the expansion needs more than {} term operations (ExactOptions::max_work)",
          options_.max_work);
      break;
  }
  const PlanNode& node = plan_.nodes[current_];
  return fmt::format("{} at plan node {} ({})", why, current_,
                     node.label.empty() ? "unlabelled" : node.label);
}

bool Engine::Expand(const Value& value, Poly& out) {
  Poly result = Constant(value.coefficient);
  for (const Power& power : value.monomial) {
    result.vars.push_back(power.var);
    result.exps.push_back(power.up);
    result.exps.push_back(power.down);
  }
  for (const Poly& factor : value.factors) {
    if (!arithmetic_.Multiply(result, factor, result)) return false;
  }
  out = std::move(result);
  return true;
}

// A success polynomial as a Value: variables whose exponents are all zero dropped; a
// single term becomes the coefficient and the monomial.
void Engine::ToValue(Poly poly, Value& value) const {
  DropUnusedVariables(poly);
  value = Value{};
  if (poly.terms() != 1) {
    value.factors.push_back(std::move(poly));
    return;
  }
  value.coefficient = poly.coefs[0];
  for (std::size_t l = 0; l < poly.vars.size(); ++l) {
    value.monomial.push_back({poly.vars[l], poly.exps[2 * l], poly.exps[2 * l + 1]});
  }
}

Value Engine::LeafValue(int var, bool need_failure) const {
  Value value;
  value.monomial.push_back({var, 1, 0});
  if (need_failure) value.failure = Monomial(var, 0, 1);
  return value;
}

// The product of the children's successes: lone exponents add up per variable;
// factors that share a variable, directly or through others, are multiplied; lone
// exponents of a variable inside a factor are absorbed into it.
bool Engine::CombineProduct(std::vector<Value>::iterator begin,
                            std::vector<Value>::iterator end, const int* leaf_begin,
                            const int* leaf_end, Value& out) {
  ++stamp_;
  touched_.clear();
  pending_.clear();
  out = Value{};
  for (const int* leaf = leaf_begin; leaf != leaf_end; ++leaf) {
    Touch(*leaf);
    ++up_[*leaf];
  }
  for (auto child = begin; child != end; ++child) {
    out.coefficient *= child->coefficient;
    for (const Power& power : child->monomial) {
      Touch(power.var);
      up_[power.var] += power.up;
      down_[power.var] += power.down;
    }
    for (Poly& factor : child->factors) {
      for (int var : factor.vars) {
        Touch(var);
        in_factor_[var] = stamp_;
        union_find_[Find(var)] = Find(factor.vars.front());
      }
      pending_.push_back(std::move(factor));
    }
  }
  // Each group (factors linked by shared variables) becomes one factor, the groups in
  // the order of their first factor: members_ lists each group's factors in order.
  std::vector<Poly>& groups = out.factors;
  group_of_.clear();
  int group_count = 0;
  for (Poly& factor : pending_) {
    int& group = group_[Find(factor.vars.front())];
    if (group < 0) group = group_count++;
    group_of_.push_back(group);
  }
  offsets_.assign(group_count + 1, 0);
  for (int group : group_of_) ++offsets_[group + 1];
  for (int g = 0; g < group_count; ++g) offsets_[g + 1] += offsets_[g];
  members_.resize(pending_.size());
  cursor_.assign(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t f = 0; f < pending_.size(); ++f)
    members_[cursor_[group_of_[f]]++] = &pending_[f];
  groups.resize(group_count);
  for (int g = 0; g < group_count; ++g) {
    const std::span<const Poly* const> members(members_.data() + offsets_[g],
                                               offsets_[g + 1] - offsets_[g]);
    const auto take = [&](std::size_t m) -> Poly&& {  // members[m] is pending_'s
      return std::move(pending_[static_cast<std::size_t>(members[m] - pending_.data())]);
    };
    if (members.size() == 1) {
      groups[g] = take(0);
      continue;
    }
    // Shared signatures (retries of one action, say) give factors in one variable:
    // multiplied in one dense pass instead of one polynomial product each.
    if (PolyArithmetic::CanMultiplyUnivariate(members)) {
      if (!arithmetic_.MultiplyUnivariate(members, groups[g])) return false;
      continue;
    }
    groups[g] = take(0);
    for (std::size_t m = 1; m < members.size(); ++m) {
      if (!arithmetic_.Multiply(groups[g], *members[m], groups[g])) return false;
    }
  }
  std::sort(touched_.begin(), touched_.end());
  for (int var : touched_) {
    if (up_[var] == 0 && down_[var] == 0) continue;
    if (in_factor_[var] != stamp_) {
      out.monomial.push_back({var, up_[var], down_[var]});
      continue;
    }
    MultiplyByPower(groups[group_[Find(var)]], {var, up_[var], down_[var]});
  }
  return true;
}

// The value of node `id` from its children's, values_[value_base...] (and, for a
// sequence, the leaves leaf_vars_[leaf_base...]).
bool Engine::Complete(PlanNodeId id, bool need_failure, std::size_t value_base,
                      std::size_t leaf_base, Value& out) {
  current_ = id;
  const PlanNode& node = plan_.nodes[id];
  const auto children = values_.begin() + static_cast<std::ptrdiff_t>(value_base);
  switch (node.kind) {
    case PlanNode::Kind::kLeaf:
      out = LeafValue(node.variable, need_failure);
      return true;
    case PlanNode::Kind::kChoose:
      out = std::move(*children);
      return true;
    case PlanNode::Kind::kSequence:
      return CompleteSequence(children, need_failure, leaf_base, out);
    case PlanNode::Kind::kIf:
      return CompleteIf(node, children, need_failure, out);
    case PlanNode::Kind::kRetry:
      return CompleteRetry(node, children, need_failure, out);
    case PlanNode::Kind::kRepeat:
      return CompleteRepeat(node, children, need_failure, out);
  }
  return GiveUp("an unknown node kind");
}

bool Engine::CompleteSequence(ValueIt children, bool need_failure, std::size_t leaf_base,
                              Value& out) {
  Poly failure;  // F = F1 + S1 F2 + S1 S2 F3 + ...
  if (need_failure) {
    // Scratch kept between calls (Complete does not nest): no allocation per node.
    std::vector<Poly>& products = products_;
    std::vector<Piece>& pieces = pieces_;
    const auto count = static_cast<std::size_t>(values_.end() - children);
    if (products.size() < count) products.resize(count);
    pieces.clear();
    Poly prefix = Constant(1.0), success;
    for (auto child = children; child != values_.end(); ++child) {
      Poly& product = products[pieces.size()];
      if (!arithmetic_.Multiply(prefix, child->failure, product) ||
          (child + 1 != values_.end() &&
           (!Expand(*child, success) || !arithmetic_.Multiply(prefix, success, prefix)))) {
        return false;
      }
      pieces.push_back(Piece{&product, {}, 1.0});
    }
    if (!arithmetic_.Sum(pieces, failure)) return false;
  }
  if (!CombineProduct(children, values_.end(), leaf_vars_.data() + leaf_base,
                      leaf_vars_.data() + leaf_count_, out)) {
    return false;
  }
  out.failure = std::move(failure);
  return true;
}

bool Engine::CompleteIf(const PlanNode& node, ValueIt children, bool need_failure,
                        Value& out) {
  if (node.decided) {
    out = std::move(*children);
    return true;
  }
  // S = q S_then + (1 - q) S_else; F alike.
  const Power holds{node.condition, 1, 0}, fails{node.condition, 0, 1};
  Poly then_part, else_part, success;
  if (!Expand(children[0], then_part) || !Expand(children[1], else_part) ||
      !arithmetic_.Sum({{&then_part, {holds}, 1.0}, {&else_part, {fails}, 1.0}}, success)) {
    return false;
  }
  ToValue(std::move(success), out);
  return !need_failure || arithmetic_.Sum({{&children[0].failure, {holds}, 1.0},
                                           {&children[1].failure, {fails}, 1.0}},
                                          out.failure);
}

bool Engine::CompleteRetry(const PlanNode& node, ValueIt children, bool need_failure,
                           Value& out) {
  // S = S_b sum_{j<k} F_b^j, F = F_b^k.
  Poly body, success;
  if (!Expand(*children, body) ||
      !arithmetic_.Geometric(children->failure, node.count, body, success,
                             need_failure ? &out.failure : nullptr)) {
    return false;
  }
  Poly failure = std::move(out.failure);
  ToValue(std::move(success), out);
  out.failure = std::move(failure);
  return true;
}

bool Engine::CompleteRepeat(const PlanNode& node, ValueIt children, bool need_failure,
                            Value& out) {
  // S = S_b^n, factor by factor; F = F_b sum_{j<n} S_b^j.
  const Value& body = *children;
  const int n = node.count;
  out = Value{};  // n = 0: S = 1, F = 0 (and no factor may be a bare constant)
  if (n == 0) return true;
  out.coefficient = std::pow(body.coefficient, n);
  for (const Power& power : body.monomial) {
    out.monomial.push_back({power.var, power.up * static_cast<Exponent>(n),
                            power.down * static_cast<Exponent>(n)});
  }
  for (const Poly& factor : body.factors) {
    if (!arithmetic_.PowerOf(factor, n, out.factors.emplace_back())) return false;
  }
  Poly success;
  return !need_failure ||
         (Expand(body, success) &&
          arithmetic_.Geometric(success, n, body.failure, out.failure, nullptr));
}

// The node kinds' running children [first, last): both branches of an uncertain if,
// the chosen alternative, the decided branch, all children otherwise.
std::pair<std::size_t, std::size_t> Running(const PlanNode& node) {
  if (node.kind == PlanNode::Kind::kIf && node.decided)
    return {*node.decided ? 0 : 1, *node.decided ? 1 : 2};
  if (node.kind == PlanNode::Kind::kChoose) {
    return {static_cast<std::size_t>(node.chosen),
            static_cast<std::size_t>(node.chosen) + 1};
  }
  return {0, node.children.size()};
}

bool Engine::Evaluate(ExactSuccess& result) {
  struct Frame {  // post-order with an explicit stack: no recursion
    PlanNodeId id;
    std::size_t next, last;  // the running children still to visit: [next, last)
    bool need_failure;
    std::size_t value_base, leaf_base;
  };
  const auto frame_of = [&](PlanNodeId id, bool need_failure) {
    const auto [first, last] = Running(plan_.nodes[id]);
    return Frame{id, first, last, need_failure, values_.size(), leaf_count_};
  };
  std::vector<Frame> frames = {frame_of(plan_.root, false)};
  // The root's children are the most values open at once in a flat plan: reserved, so
  // that growing the vector does not move every open Value (~270 bytes) again.
  values_.reserve(plan_.nodes[plan_.root].children.size() + 16);
  while (!frames.empty()) {
    Frame& frame = frames.back();
    const PlanNode& node = plan_.nodes[frame.id];
    const bool need = node.kind == PlanNode::Kind::kRetry || frame.need_failure;
    if (node.kind == PlanNode::Kind::kSequence && !need && frame.next < frame.last) {
      // A run of leaf children straight into leaf_vars_, through a local cursor: one
      // push_back each kept the vector's end in memory, a store-to-load chain per leaf.
      if (leaf_vars_.size() < leaf_count_ + (frame.last - frame.next)) {
        leaf_vars_.resize(
            std::max(2 * leaf_vars_.size(), leaf_count_ + (frame.last - frame.next)));
      }
      int* out = leaf_vars_.data() + leaf_count_;
      std::size_t next = frame.next;
      for (; next < frame.last; ++next) {
        const PlanNode& child_node = plan_.nodes[node.children[next]];
        if (child_node.kind != PlanNode::Kind::kLeaf) break;
        *out++ = child_node.variable;
      }
      leaf_count_ = static_cast<std::size_t>(out - leaf_vars_.data());
      frame.next = next;
    }
    if (frame.next < frame.last) {
      const PlanNodeId child = node.children[frame.next++];
      const PlanNode& child_node = plan_.nodes[child];
      if (child_node.kind != PlanNode::Kind::kLeaf) {
        frames.push_back(frame_of(child, need));
      } else {  // (a sequence's leaf that needs no failure was taken in the run above)
        values_.push_back(LeafValue(child_node.variable, need));
      }
      continue;
    }
    Value value;
    if (!Complete(frame.id, frame.need_failure, frame.value_base, frame.leaf_base,
                  value)) {
      return false;
    }
    values_.resize(frame.value_base);
    leaf_count_ = frame.leaf_base;
    frames.pop_back();
    values_.push_back(std::move(value));
  }
  // E[S] = c prod E[lone powers] prod E[F]; E[S^2] = c^2 prod E[lone powers^2] prod
  // E[F^2].
  const Value& root = values_.back();
  current_ = plan_.root;
  double log_mean = std::log(root.coefficient), log_second = 2.0 * log_mean;
  for (const Power& power : root.monomial) {
    log_mean += moments_.LonePowerLog(power.var, power.up, power.down);
    log_second += moments_.LonePowerLog(power.var, 2 * power.up, 2 * power.down);
  }
  result.factors = root.monomial.size() + root.factors.size();
  result.terms = root.monomial.size();
  // Small factors multiply into scaled products (no log each); the rest add logs.
  internal::Scaled mean_product, second_product;
  for (const Poly& factor : root.factors) {
    result.terms += factor.terms();
    double mean = 0.0, second = 0.0;
    // The square first: it refuses a factor not summed pair by pair, or too large for
    // plain doubles, without a pass.
    if (moments_.PlainSquareExpectation(factor, second) &&
        moments_.PlainExpectation(factor, mean)) {
      if (!arithmetic_.Spend(PolyMoments::Pairs(factor))) return false;
      mean_product.Multiply(mean);
      second_product.Multiply(second);
      continue;
    }
    double log_square = 0.0;
    if (!moments_.LogSquareExpectation(factor, arithmetic_, log_square)) return false;
    log_mean += moments_.LogExpectation(factor);
    log_second += log_square;
  }
  log_mean += mean_product.Log();
  log_second += second_product.Log();
  result.mean = std::exp(log_mean);
  result.second_moment = std::exp(log_second);
  return true;
}

// Folds the degree bound of child `index` of `parent` into the parent's running
// bound: a sequence adds its running children's, an uncertain if takes the larger
// branch, the other kinds their one running child's; children that do not run add
// nothing.
inline void AddChildDegree(const PlanNode& parent, std::size_t index, double child_degree,
                           double& parent_degree) {
  if (parent.kind == PlanNode::Kind::kSequence) {  // the common case: every child runs
    parent_degree += child_degree;
    return;
  }
  const auto [first, last] = Running(parent);
  if (index < first || index >= last) return;
  const bool sum = parent.kind == PlanNode::Kind::kSequence;
  const bool max = parent.kind == PlanNode::Kind::kIf && !parent.decided;
  parent_degree = sum   ? parent_degree + child_degree
                  : max ? std::max(parent_degree, child_degree)
                        : child_degree;
}

// Counts node occurrences (every child, running or not) and the depth; bounds the
// degree of S (sum of exponents over the running branches).
Result<double> CheckSize(const Plan& plan, const ExactOptions& options) {
  struct Frame {
    PlanNodeId id;
    std::size_t next;
    double degree;
  };
  std::vector<Frame> frames = {{plan.root, 0, 0.0}};
  std::size_t occurrences = 1, depth = 1;
  while (true) {
    Frame& frame = frames.back();
    const PlanNode& node = plan.nodes[frame.id];
    // The children in a local loop, the cursor and the degree in registers (through
    // the frame, each leaf's add waited on the last one's store), leaving it only to
    // descend into a child that has children of its own.
    std::size_t next = frame.next;
    double running_degree = frame.degree;
    bool descended = false;
    while (next < node.children.size()) {
      if (++occurrences > options.max_nodes) {
        return MakeError(
            ErrorCode::kLimitExceeded,
            fmt::format("the plan has more than {} node occurrences (its {} nodes, "
                        "each use of a shared node counted), the limit "
                        "ExactOptions::max_nodes",
                        options.max_nodes, plan.nodes.size()));
      }
      const PlanNodeId child = node.children[next++];
      depth = std::max(depth, frames.size() + 1);
      // A leaf (degree 1) is taken here rather than pushed and popped as a frame of
      // its own: in a plan of mostly leaves that was most of this walk's time.
      if (plan.nodes[child].kind == PlanNode::Kind::kLeaf) {
        AddChildDegree(node, next - 1, 1.0, running_degree);
        continue;
      }
      frame.next = next;
      frame.degree = running_degree;
      frames.push_back({child, 0, 0.0});  // invalidates `frame`: the loop ends here
      descended = true;
      break;
    }
    if (descended) continue;
    frame.next = next;
    frame.degree = running_degree;
    double degree = frame.degree;
    if (node.kind == PlanNode::Kind::kLeaf) degree = 1.0;
    if (node.kind == PlanNode::Kind::kIf && !node.decided) degree += 1.0;
    if (node.kind == PlanNode::Kind::kRetry || node.kind == PlanNode::Kind::kRepeat)
      degree *= node.count;
    frames.pop_back();
    if (frames.empty()) {
      if (depth > static_cast<std::size_t>(options.max_depth)) {
        return MakeError(ErrorCode::kLimitExceeded,
                         fmt::format("the plan is {} nodes deep, deeper than the limit "
                                     "ExactOptions::max_depth = {}",
                                     depth, options.max_depth));
      }
      return degree;
    }
    Frame& parent = frames.back();
    AddChildDegree(plan.nodes[parent.id], parent.next - 1, degree, parent.degree);
  }
}

Result<ExactSuccess> Compute(const Plan& plan, int pinned, double pinned_p,
                             const ExactOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = plan.Validate(); !valid) return std::unexpected(valid.error());
  Result<double> degree = CheckSize(plan, options);
  if (!degree) return std::unexpected(degree.error());
  ExactSuccess result;
  if (2.0 * *degree > kMaxDegree) {
    result.reason = fmt::format(
        "the success polynomial has degree up to {}, beyond the exact engine's {}",
        WrittenNumber(*degree), WrittenNumber(kMaxDegree / 2.0));
    return result;
  }
  Engine engine(plan, options, pinned, pinned_p);
  if (!engine.Evaluate(result)) {
    result = ExactSuccess{};
    result.reason = engine.reason();
    return result;
  }
  // Sums of positive terms: only rounding can carry the moments past their bounds
  // 0 <= E[S]^2 <= E[S^2] <= E[S] <= 1; more than a tiny tolerance would be a bug.
  constexpr double kTolerance = 1e-9;
  const double mean = result.mean, second = result.second_moment;
  if (!std::isfinite(mean) || !std::isfinite(second) || mean > 1.0 + kTolerance ||
      second > mean + kTolerance || second < mean * mean - kTolerance) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("exact plan moments out of range: E[S] = {}, E[S^2] = {}", mean,
                    second));
  }
  result.mean = std::clamp(mean, 0.0, 1.0);
  result.second_moment = std::clamp(second, result.mean * result.mean, result.mean);
  result.exact = true;
  return result;
}

}  // namespace

Result<void> ExactOptions::Validate() const {
  if (max_terms < 1 || max_depth < 1 || max_nodes < 1 || max_work < 1) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("exact options: max_terms {}, max_depth {}, max_nodes {} and "
                    "max_work {} must all be at least 1",
                    max_terms, max_depth, max_nodes, max_work));
  }
  return Ok();
}

double ExactSuccess::variance() const {
  return std::max(0.0, second_moment - mean * mean);
}

BetaBernoulli ExactSuccess::MomentMatched() const {
  constexpr double kEdge = 1e-12;
  return BetaBernoulli::MomentMatched(std::clamp(mean, kEdge, 1.0 - kEdge), variance());
}

Result<ExactSuccess> ComputeExactSuccess(const Plan& plan, const ExactOptions& options) {
  return Compute(plan, -1, 0.0, options);
}

Result<ExactSuccess> ComputeExactSuccessWith(const Plan& plan, int variable,
                                             double pinned_p,
                                             const ExactOptions& options) {
  if (variable < 0 || variable >= static_cast<int>(plan.variables.size())) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("pinned variable {} out of range: the plan has {} variables",
                    variable, plan.variables.size()));
  }
  if (auto valid =
          ValidateProbability(pinned_p, fmt::format("pinned p of variable {}", variable));
      !valid) {
    return std::unexpected(valid.error());
  }
  return Compute(plan, variable, pinned_p, options);
}

}  // namespace selfassess
