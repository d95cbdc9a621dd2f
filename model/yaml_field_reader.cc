#include "model/yaml_field_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <system_error>
#include <utility>

#include "model/action_library_syntax.h"

namespace selfassess::internal {

Field MakeField(const YAML::Node& node, const YAML::Mark& fallback, std::string path) {
  YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.line < 0 || node.IsNull()) mark = fallback;
  return Field{node, mark, std::move(path)};
}

std::string Member(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

std::string Index(const std::string& path, std::size_t index) {
  return fmt::format("{}[{}]", path, index);
}

const Field* Mapping::Find(std::string_view key) const {
  auto it = fields.find(key);
  return it == fields.end() ? nullptr : &it->second;
}

FieldReader::FieldReader(std::string file, FlowEscapes escapes)
    : file_(std::move(file)), escapes_(std::move(escapes)) {}

// ---- errors

SourceLocation FieldReader::LocationOf(const Field& field) const {
  SourceLocation location{file_, 0, 0};
  if (!field.mark.is_null() && field.mark.line >= 0) {
    location.line = field.mark.line + 1;
    location.column = field.mark.column + 1;
  }
  return location;
}

std::unexpected<Error> FieldReader::Fail(const Field& field, std::string what,
                                         ErrorCode code) const {
  return FailAt(LocationOf(field), field.path, std::move(what), code);
}

std::string FieldReader::Describe(const YAML::Node& node) const {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return fmt::format("'{}'", escapes_.Restore(node.Scalar()));
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing";
  }
  return "nothing";
}

std::string FieldReader::Restore(std::string text) const {
  return escapes_.Restore(std::move(text));
}

// ---- readers

Result<Mapping> FieldReader::ReadMapping(
    const Field& field, std::initializer_list<std::string_view> allowed) const {
  if (!field.node.IsMap()) {
    return Fail(field, fmt::format("expected a mapping, got {}", Describe(field.node)));
  }
  Mapping mapping{field, {}};
  for (auto it = field.node.begin(); it != field.node.end(); ++it) {
    Field key = MakeField(it->first, field.mark, field.path);
    if (!key.node.IsScalar()) {
      return Fail(key, fmt::format("expected a plain key, got {}", Describe(key.node)));
    }
    std::string name = escapes_.Restore(key.node.Scalar());
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::vector<std::string> known(allowed.begin(), allowed.end());
      return Fail(key, fmt::format("unknown key '{}' (expected one of: {})", name,
                                   Join(known, ", ")));
    }
    if (mapping.fields.contains(name)) {
      return Fail(key, fmt::format("key '{}' given twice", name));
    }
    mapping.fields.emplace(name,
                           MakeField(it->second, key.mark, Member(field.path, name)));
  }
  return mapping;
}

Result<std::vector<Field>> FieldReader::ReadSequence(const Field& field) const {
  if (field.node.IsNull()) return std::vector<Field>{};
  if (!field.node.IsSequence()) {
    return Fail(field, fmt::format("expected a list, got {}", Describe(field.node)));
  }
  std::vector<Field> items;
  std::size_t index = 0;
  for (const YAML::Node& item : field.node) {
    items.push_back(MakeField(item, field.mark, Index(field.path, index)));
    ++index;
  }
  return items;
}

Result<std::string> FieldReader::ReadString(const Field& field) const {
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("expected a string, got {}", Describe(field.node)));
  }
  return escapes_.Restore(field.node.Scalar());
}

Result<std::string> FieldReader::ReadName(const Field& field) const {
  auto text = ReadString(field);
  if (!text) return std::unexpected(text.error());
  if (!IsName(*text)) {
    return Fail(field,
                fmt::format("expected a name (a letter, then letters, digits, '_' or "
                            "'-'), got '{}'",
                            *text));
  }
  return text;
}

Result<double> FieldReader::ReadNumber(const Field& field) const {
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("expected a number, got {}", Describe(field.node)));
  }
  std::string text = escapes_.Restore(field.node.Scalar());
  if (field.node.Tag() == "!") {
    return Fail(field, fmt::format("expected a number, got the string \"{}\"", text));
  }
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos) {
    return Fail(field, fmt::format("expected a finite number, got {}", text));
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) {
    return Fail(field, fmt::format("expected a finite number, got {}", text));
  }
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    return Fail(field, fmt::format("expected a number, got '{}'", text));
  }
  return value;
}

Result<int> FieldReader::ReadInteger(const Field& field, int minimum, int maximum) const {
  std::string expected = maximum == INT_MAX
                             ? fmt::format("expected an integer >= {}", minimum)
                             : fmt::format("expected an integer from {} to {}", minimum, maximum);
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("{}, got {}", expected, Describe(field.node)));
  }
  std::string text = escapes_.Restore(field.node.Scalar());
  if (field.node.Tag() == "!") {
    return Fail(field, fmt::format("{}, got the string \"{}\"", expected, text));
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty() ||
      value > INT_MAX) {
    return Fail(field, fmt::format("{}, got '{}'", expected, text));
  }
  if (value < minimum || value > maximum) {
    return Fail(field, fmt::format("{}, got {}", expected, value));
  }
  return static_cast<int>(value);
}

Result<bool> FieldReader::ReadBool(const Field& field) const {
  if (field.node.IsScalar() && field.node.Tag() != "!") {
    const std::string& text = field.node.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  return Fail(field, fmt::format("expected true or false, got {}", Describe(field.node)));
}

Result<Term> FieldReader::ReadTerm(const Field& field) const {
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("expected a term, got {}", Describe(field.node)));
  }
  auto term = Term::Parse(escapes_.Restore(field.node.Scalar()));
  if (!term) return Fail(field, term.error().message);
  return term;
}

Result<Term> FieldReader::ReadCondition(const Field& field) const {
  auto term = ReadTerm(field);
  if (!term) return term;
  if (!term->is_atomic_or_compound()) {
    return Fail(field,
                fmt::format("expected a constant or compound term such as down(arms), "
                            "got {}",
                            term->ToString()));
  }
  return term;
}

// A list of condition terms; with `allow_single`, one term on its own also does.
Result<std::vector<Term>> FieldReader::ReadConditions(const Field& field,
                                                      bool allow_single) const {
  std::vector<Term> terms;
  if (allow_single && field.node.IsScalar()) {
    auto term = ReadCondition(field);
    if (!term) return std::unexpected(term.error());
    terms.push_back(std::move(*term));
    return terms;
  }
  auto items = ReadSequence(field);
  if (!items) return std::unexpected(items.error());
  for (const Field& item : *items) {
    auto term = ReadCondition(item);
    if (!term) return std::unexpected(term.error());
    terms.push_back(std::move(*term));
  }
  return terms;
}

}  // namespace selfassess::internal
