// The context an action runs in: named features, categorical (floor=carpet) or
// numeric (battery=0.4). Contexts key performance cells and are parsed from the CLI
// (--context k=v), the database and the simulator.
#ifndef SELFASSESS_MODEL_CONTEXT_H_
#define SELFASSESS_MODEL_CONTEXT_H_

#include <compare>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"

namespace selfassess {

// A feature's value: a category name or a finite number.
class FeatureValue {
 public:
  static FeatureValue Categorical(std::string category);
  static FeatureValue Numeric(double value);

  bool is_numeric() const { return numeric_; }
  // REQUIRES: !is_numeric().
  const std::string& category() const;
  // REQUIRES: is_numeric().
  double number() const;
  // "carpet" or "0.4".
  std::string ToString() const;

  // Categorical values order before numeric ones; then by category or number.
  friend bool operator==(const FeatureValue&, const FeatureValue&) = default;
  friend auto operator<=>(const FeatureValue&, const FeatureValue&) = default;

 private:
  FeatureValue(bool numeric, std::string category, double number)
      : numeric_(numeric), category_(std::move(category)), number_(number) {}
  // Plain members rather than a std::variant: g++ 12 reports a false
  // -Wmaybe-uninitialized on variant<string, double> under the sanitizers. The unused
  // member is kept canonical ("" or 0) so the defaulted comparisons are exact.
  bool numeric_ = false;
  std::string category_;
  double number_ = 0.0;
};

// One feature: name and value, e.g. floor=carpet.
struct Feature {
  std::string name;
  FeatureValue value;
  // "floor=carpet".
  std::string ToString() const;
  friend bool operator==(const Feature&, const Feature&) = default;
  friend auto operator<=>(const Feature&, const Feature&) = default;
};

// A set of features with distinct names, kept sorted by name. The empty context means
// "nothing known about the situation".
class Context {
 public:
  Context() = default;

  // Parses one "name=value" feature. The name is a letter followed by letters, digits,
  // '_' or '-'; the value is a finite number (numeric) or such a name (categorical).
  // Errors (kParse) quote the text: "context feature 'floor': expected name=value".
  [[nodiscard]] static Result<Feature> ParseFeature(std::string_view text);
  // Parses features given one per element (the CLI's repeated --context). A repeated
  // name is an error.
  [[nodiscard]] static Result<Context> Parse(const std::vector<std::string>& features);
  // Parses the canonical form written by ToString(): "a=1,b=x" ("" is the empty context).
  [[nodiscard]] static Result<Context> ParseCanonical(std::string_view text);

  // Adds or replaces a feature.
  void Set(std::string name, FeatureValue value);
  // Returns the value of `name`, if present.
  std::optional<FeatureValue> Get(std::string_view name) const;
  bool empty() const { return features_.empty(); }
  std::size_t size() const { return features_.size(); }
  const std::vector<Feature>& features() const { return features_; }
  // True when any feature is numeric.
  bool HasNumeric() const;
  // True when every feature of this context is in `other` with the same value.
  bool IsSubsetOf(const Context& other) const;

  // Canonical form: features sorted by name, "clutter=high,light=dim"; "" when empty.
  std::string ToString() const;

  friend bool operator==(const Context&, const Context&) = default;
  friend auto operator<=>(const Context&, const Context&) = default;

 private:
  std::vector<Feature> features_;  // sorted by name, names distinct
};

struct ContextHash {
  std::size_t operator()(const Context& context) const;
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_CONTEXT_H_
