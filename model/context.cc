#include "model/context.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <system_error>

#include <fmt/format.h>

#include "model/text.h"

namespace selfassess {
namespace {

bool IsName(std::string_view text) {
  if (text.empty() || !(std::isalpha(static_cast<unsigned char>(text[0])) || text[0] == '_')) {
    return false;
  }
  return std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::optional<double> ParseNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

FeatureValue FeatureValue::Categorical(std::string category) {
  return FeatureValue(false, std::move(category), 0.0);
}

FeatureValue FeatureValue::Numeric(double value) {
  return FeatureValue(true, "", value == 0.0 ? 0.0 : value);
}

const std::string& FeatureValue::category() const {
  SELFASSESS_CHECK(!is_numeric());
  return category_;
}

double FeatureValue::number() const {
  SELFASSESS_CHECK(is_numeric());
  return number_;
}

std::string FeatureValue::ToString() const {
  if (is_numeric()) return fmt::format("{}", number());
  return category();
}

std::string Feature::ToString() const { return name + "=" + value.ToString(); }

Result<Feature> Context::ParseFeature(std::string_view raw) {
  std::string_view text = Trim(raw);
  auto fail = [&](std::string_view why) {
    return MakeError(ErrorCode::kParse, fmt::format("context feature '{}': {}", raw, why));
  };
  std::size_t equals = text.find('=');
  if (equals == std::string_view::npos) return fail("expected name=value");
  std::string_view name = Trim(text.substr(0, equals));
  std::string_view value = Trim(text.substr(equals + 1));
  if (name.empty()) return fail("the feature name is empty");
  if (!IsName(name)) {
    return fail("the name must start with a letter and hold only letters, digits, '_' or '-'");
  }
  if (value.empty()) return fail("the value is empty");
  if (value.find('=') != std::string_view::npos) return fail("more than one '='");
  if (auto number = ParseNumber(value)) {
    if (!std::isfinite(*number)) return fail("a numeric value must be finite");
    return Feature{std::string(name), FeatureValue::Numeric(*number)};
  }
  std::string lowered(value);
  std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lowered == "nan" || lowered == "inf" || lowered == "-inf" || lowered == "infinity") {
    return fail("a numeric value must be finite");
  }
  if (!IsName(value)) {
    return fail("the value must be a finite number or a name (letters, digits, '_', '-')");
  }
  return Feature{std::string(name), FeatureValue::Categorical(std::string(value))};
}

Result<Context> Context::Parse(const std::vector<std::string>& features) {
  Context context;
  for (const std::string& text : features) {
    auto feature = ParseFeature(text);
    if (!feature) return std::unexpected(feature.error());
    if (context.Get(feature->name)) {
      return MakeError(ErrorCode::kParse,
                       fmt::format("context feature '{}': '{}' is given more than once", text,
                                   feature->name));
    }
    context.Set(std::move(feature->name), std::move(feature->value));
  }
  return context;
}

Result<Context> Context::ParseCanonical(std::string_view text) {
  std::vector<std::string> parts;
  if (Trim(text).empty()) return Context();
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) comma = text.size();
    parts.emplace_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return Parse(parts);
}

void Context::Set(std::string name, FeatureValue value) {
  auto it = std::lower_bound(features_.begin(), features_.end(), name,
                             [](const Feature& f, const std::string& n) { return f.name < n; });
  if (it != features_.end() && it->name == name) {
    it->value = std::move(value);
    return;
  }
  features_.insert(it, Feature{std::move(name), std::move(value)});
}

std::optional<FeatureValue> Context::Get(std::string_view name) const {
  auto it = std::lower_bound(features_.begin(), features_.end(), name,
                             [](const Feature& f, std::string_view n) { return f.name < n; });
  if (it != features_.end() && it->name == name) return it->value;
  return std::nullopt;
}

bool Context::HasNumeric() const {
  return std::any_of(features_.begin(), features_.end(),
                     [](const Feature& f) { return f.value.is_numeric(); });
}

bool Context::IsSubsetOf(const Context& other) const {
  return std::all_of(features_.begin(), features_.end(), [&](const Feature& f) {
    auto value = other.Get(f.name);
    return value && *value == f.value;
  });
}

std::string Context::ToString() const {
  std::string out;
  for (std::size_t i = 0; i < features_.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += features_[i].ToString();
  }
  return out;
}

std::size_t ContextHash::operator()(const Context& context) const {
  return std::hash<std::string>()(context.ToString());
}

}  // namespace selfassess
