#include "model/yaml_field_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <system_error>
#include <utility>

#include "model/action_library_syntax.h"
#include "model/text.h"

namespace selfassess::internal {

Field MakeField(YamlNode node, YamlMark fallback, std::string path) {
  YamlMark mark = node.mark();
  if (mark.line <= 0 || node.IsNull()) mark = fallback;
  return Field{node, mark, std::move(path)};
}

std::string Member(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}

std::string Index(const std::string& path, std::size_t index) {
  return fmt::format("{}[{}]", path, index);
}

const Field* Mapping::Find(std::string_view key) const {
  for (const auto& [name, field] : fields) {
    if (name == key) return &field;
  }
  return nullptr;
}

FieldReader::FieldReader(std::string file, LibraryLimits limits)
    : file_(std::move(file)), limits_(limits) {}

Result<std::string> FieldReader::ScalarText(const Field& field) const {
  auto text = ScalarView(field);
  if (!text) return std::unexpected(text.error());
  return std::string(*text);
}

Result<std::string_view> FieldReader::ScalarView(const Field& field) const {
  const std::string_view text = field.node.scalar();
  const std::size_t size = text.size();
  if (size > limits_.max_text_bytes) {
    return Fail(field,
                fmt::format("a text of {} bytes is longer than {} bytes {}", size,
                            limits_.max_text_bytes,
                            LimitHint("text_bytes", limits_.max_text_bytes)),
                ErrorCode::kLimitExceeded);
  }
  // The file itself is checked to be UTF-8 without NUL; a double-quoted "\0" still
  // makes one.
  if (text.find('\0') != std::string_view::npos) {
    return Fail(field, "a text holds a NUL byte");
  }
  return text;
}

Result<std::string> FieldReader::CheckNameLength(const Field& field, std::string text) const {
  if (text.size() > limits_.max_name_bytes) {
    return Fail(field,
                fmt::format("a name of {} bytes is longer than {} bytes {}", text.size(),
                            limits_.max_name_bytes,
                            LimitHint("name_bytes", limits_.max_name_bytes)),
                ErrorCode::kLimitExceeded);
  }
  return text;
}

// ---- errors

SourceLocation FieldReader::LocationOf(const Field& field) const {
  SourceLocation location{file_, 0, 0};
  if (field.mark.line > 0) {
    location.line = field.mark.line;
    location.column = field.mark.column;
  }
  return location;
}

std::unexpected<Error> FieldReader::Fail(const Field& field, std::string what,
                                         ErrorCode code) const {
  return FailAt(LocationOf(field), field.path, std::move(what), code);
}

std::string FieldReader::Describe(YamlNode node) const {
  switch (node.kind()) {
    case YamlKind::kScalar:
      return fmt::format("'{}'", Excerpt(node.scalar()));
    case YamlKind::kSequence:
      return "a list";
    case YamlKind::kMapping:
      return "a mapping";
    case YamlKind::kNull:
      return "nothing";
  }
  return "nothing";
}

// ---- readers

Result<Mapping> FieldReader::ReadMapping(
    const Field& field, std::initializer_list<std::string_view> allowed) const {
  if (!field.node.IsMapping()) {
    return Fail(field, fmt::format("expected a mapping, got {}", Describe(field.node)));
  }
  Mapping mapping{field, {}};
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    Field key = MakeField(field.node.key(i), field.mark, field.path);
    if (!key.node.IsScalar()) {
      return Fail(key, fmt::format("expected a plain key, got {}", Describe(key.node)));
    }
    auto key_text = ScalarView(key);
    if (!key_text) return std::unexpected(key_text.error());
    const auto known = std::find(allowed.begin(), allowed.end(), *key_text);
    if (known == allowed.end()) {
      std::vector<std::string> names(allowed.begin(), allowed.end());
      return Fail(key, fmt::format("unknown key '{}' (expected one of: {})",
                                   Excerpt(*key_text), Join(names, ", ")));
    }
    const std::string_view name = *known;  // the literal, which outlives the mapping
    if (mapping.Find(name) != nullptr) {
      return Fail(key, fmt::format("key '{}' given twice", name));
    }
    mapping.fields.emplace_back(
        name, MakeField(field.node.value(i), key.mark, Member(field.path, name)));
  }
  return mapping;
}

Result<std::vector<Field>> FieldReader::ReadSequence(const Field& field) const {
  if (field.node.IsNull()) return std::vector<Field>{};
  if (!field.node.IsSequence()) {
    return Fail(field, fmt::format("expected a list, got {}", Describe(field.node)));
  }
  std::vector<Field> items;
  items.reserve(field.node.size());
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    items.push_back(MakeField(field.node.item(i), field.mark, Index(field.path, i)));
  }
  return items;
}

Result<std::string> FieldReader::ReadString(const Field& field) const {
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("expected a string, got {}", Describe(field.node)));
  }
  return ScalarText(field);
}

Result<std::string> FieldReader::ReadName(const Field& field) const {
  auto text = ReadString(field);
  if (!text) return std::unexpected(text.error());
  if (!IsName(*text)) {
    return Fail(field,
                fmt::format("expected a name (a letter, then letters, digits, '_' or "
                            "'-'), got '{}'",
                            Excerpt(*text)));
  }
  return CheckNameLength(field, std::move(*text));
}

Result<double> FieldReader::ReadNumber(const Field& field) const {
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("expected a number, got {}", Describe(field.node)));
  }
  auto scalar = ScalarText(field);
  if (!scalar) return std::unexpected(scalar.error());
  const std::string text = std::move(*scalar);
  if (field.node.string_marked()) {
    return Fail(field, fmt::format("expected a number, got the string \"{}\"", Excerpt(text)));
  }
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos) {
    return Fail(field, fmt::format("expected a finite number, got {}", Excerpt(text)));
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) {
    return Fail(field, fmt::format("expected a finite number, got {}", Excerpt(text)));
  }
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    return Fail(field, fmt::format("expected a number, got '{}'", Excerpt(text)));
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
  auto scalar = ScalarText(field);
  if (!scalar) return std::unexpected(scalar.error());
  const std::string text = std::move(*scalar);
  if (field.node.string_marked()) {
    return Fail(field, fmt::format("{}, got the string \"{}\"", expected, Excerpt(text)));
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty() ||
      value > INT_MAX) {
    return Fail(field, fmt::format("{}, got '{}'", expected, Excerpt(text)));
  }
  if (value < minimum || value > maximum) {
    return Fail(field, fmt::format("{}, got {}", expected, value));
  }
  return static_cast<int>(value);
}

Result<bool> FieldReader::ReadBool(const Field& field) const {
  if (field.node.IsScalar() && !field.node.string_marked()) {
    const std::string_view text = field.node.scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  return Fail(field, fmt::format("expected true or false, got {}", Describe(field.node)));
}

Result<Term> FieldReader::ReadTerm(const Field& field) const {
  if (!field.node.IsScalar()) {
    return Fail(field, fmt::format("expected a term, got {}", Describe(field.node)));
  }
  auto text = ScalarText(field);
  if (!text) return std::unexpected(text.error());
  auto term = Term::Parse(*text);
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
