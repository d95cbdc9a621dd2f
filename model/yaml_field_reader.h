// Internal to the action library loader: reads typed values (mappings with known keys,
// lists, strings, names, numbers, terms) from YAML nodes, failing "FILE:LINE:COLUMN:
// field: what was expected".
#ifndef SELFASSESS_MODEL_YAML_FIELD_READER_H_
#define SELFASSESS_MODEL_YAML_FIELD_READER_H_

#include <climits>
#include <cstddef>
#include <expected>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/action_script.h"
#include "model/error.h"
#include "model/library_limits.h"
#include "model/term.h"
#include "model/yaml_document.h"

namespace selfassess::internal {

// A YAML node with where it was written and its field path (actions[2].prior.mean).
struct Field {
  YamlNode node;
  YamlMark mark;
  std::string path;
};

// `node` as a field; a null node (key: or key: ~) has no useful mark of its own and
// takes `fallback` (the key's or the enclosing collection's).
Field MakeField(YamlNode node, YamlMark fallback, std::string path);

// The path of member `key` of `path` ("prior" + "mean" -> "prior.mean"; "" + "robot"
// -> "robot").
std::string Member(const std::string& path, std::string_view key);
// The path of item `index` of `path` ("actions", 2 -> "actions[2]").
std::string Index(const std::string& path, std::size_t index);

// A YAML mapping whose keys were checked: each one known and given once. A handful of
// keys at most, so a vector searched in order (a std::map per mapping cost more than the
// lookups it saved); each key views the reader's `allowed` literal.
struct Mapping {
  Field self;
  std::vector<std::pair<std::string_view, Field>> fields;

  // The field under `key`, or nullptr when the key was not given.
  const Field* Find(std::string_view key) const;
};

// Reads fields of one document of `file`. Each reader returns kParse on a node of the
// wrong kind or a malformed value. Holds no node; const methods only, so one reader may
// be shared.
class FieldReader {
 public:
  FieldReader(std::string file, LibraryLimits limits = {});

  const LibraryLimits& limits() const { return limits_; }

  // ---- errors and locations
  // Where `field` was written in the file (line and column 0 when unknown).
  SourceLocation LocationOf(const Field& field) const;
  // "FILE:LINE:COLUMN: path: what" at `field`.
  std::unexpected<Error> Fail(const Field& field, std::string what,
                              ErrorCode code = ErrorCode::kParse) const;
  // How an error names what it got instead: 'text', a list, a mapping, nothing.
  std::string Describe(YamlNode node) const;

  // ---- typed readers
  // A mapping whose keys are all in `allowed`, each given once. REQUIRES: the views of
  // `allowed` outlive the mapping (string literals do).
  Result<Mapping> ReadMapping(const Field& field,
                              std::initializer_list<std::string_view> allowed) const;
  // The items of a list; an empty node is an empty list.
  Result<std::vector<Field>> ReadSequence(const Field& field) const;
  Result<std::string> ReadString(const Field& field) const;
  // A name: a letter, then letters, digits, '_' or '-', at most max_name_bytes.
  Result<std::string> ReadName(const Field& field) const;
  // A finite number; a string-marked scalar ("1.5", ! 1.5) is a string, not a number.
  Result<double> ReadNumber(const Field& field) const;
  // An integer in [minimum, maximum] (maximum defaults to the int range).
  Result<int> ReadInteger(const Field& field, int minimum, int maximum = INT_MAX) const;
  Result<bool> ReadBool(const Field& field) const;
  Result<Term> ReadTerm(const Field& field) const;
  // A constant or compound term (no variable, number or string).
  Result<Term> ReadCondition(const Field& field) const;
  // A list of condition terms; with `allow_single`, one term on its own also does.
  Result<std::vector<Term>> ReadConditions(const Field& field, bool allow_single) const;

 private:
  // A scalar's text; kLimitExceeded past limits_.max_text_bytes.
  Result<std::string> ScalarText(const Field& field) const;
  // The same, viewing the document's text instead of copying it.
  Result<std::string_view> ScalarView(const Field& field) const;
  // `text` itself; kLimitExceeded past limits_.max_name_bytes.
  Result<std::string> CheckNameLength(const Field& field, std::string text) const;

  std::string file_;
  LibraryLimits limits_;
};

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_YAML_FIELD_READER_H_
