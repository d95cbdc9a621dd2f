// Internal to the action library loader: one YAML document parsed by libyaml into a
// compact tree of our own (null, scalar, sequence, mapping), each node with the line and
// column where it was written. libyaml stays in yaml_document.cc; no header includes it.
#ifndef SELFASSESS_MODEL_YAML_DOCUMENT_H_
#define SELFASSESS_MODEL_YAML_DOCUMENT_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"

namespace selfassess::internal {

// Where a node was written: line and column 1-based, the column in bytes (as
// SourceLocation); 0 and 0 for a node that was not written (YamlNode()).
struct YamlMark {
  int line = 0;
  int column = 0;
};

enum class YamlKind : std::uint8_t { kNull, kScalar, kSequence, kMapping };

class YamlDocument;

// A handle to one node of a YamlDocument: two words, copied freely, valid while the
// document lives. A default-constructed handle is "nothing": a null node with no mark
// (a field the file did not give).
class YamlNode {
 public:
  YamlNode() = default;

  YamlKind kind() const;
  bool IsNull() const { return kind() == YamlKind::kNull; }
  bool IsScalar() const { return kind() == YamlKind::kScalar; }
  bool IsSequence() const { return kind() == YamlKind::kSequence; }
  bool IsMapping() const { return kind() == YamlKind::kMapping; }

  // Where the node starts (its anchor or tag, when it has one); YamlMark() for nothing.
  // An alias is the anchored node itself, so it has that node's mark.
  YamlMark mark() const;

  // A scalar's text, escapes of a quoted scalar resolved; "" for any other node.
  std::string_view scalar() const;
  // Whether the file marks the scalar as a string: quoted without a tag, or with the
  // non-specific tag "!" ('1.5' and ! 1.5). A plain 1.5, and any scalar with another
  // tag (!!str 1.5 included), are not: yaml-cpp, which the loader used before, read
  // tags that way, and FieldReader keeps its rules. false for any other node.
  bool string_marked() const;

  // The number of items of a sequence or of key/value pairs of a mapping; 0 otherwise.
  std::size_t size() const;
  // Item `index` of a sequence. REQUIRES: IsSequence(), index < size().
  YamlNode item(std::size_t index) const;
  // Key and value of pair `index` of a mapping, in the order written (a key given twice
  // is two pairs). REQUIRES: IsMapping(), index < size().
  YamlNode key(std::size_t index) const;
  YamlNode value(std::size_t index) const;

 private:
  friend class YamlDocument;
  YamlNode(const YamlDocument* document, std::uint32_t index)
      : document_(document), index_(index) {}

  const YamlDocument* document_ = nullptr;
  std::uint32_t index_ = 0;
};

// A parsed document. Handles point at the document object: take them once it is where it
// will stay (moving or destroying it ends them). Move-only. Immutable after Parse but for
// mutable_scalar_bytes(), so one document may be read from several threads.
//
// What it reads (the loader's choices, kept from yaml-cpp 0.7, which it replaced):
//  - the first document of the stream only; what follows its end is not parsed;
//  - no document at all (empty text, only comments) is a null root;
//  - a plain scalar without a tag that reads "", ~, null, Null or NULL is a null node;
//    every other scalar is text, resolved no further (true, 1.5 and 0x10 are text for
//    FieldReader to read; scalar() says what the file wrote);
//  - an alias is its anchored node, not a copy (an alias bomb stays as small as its
//    text), and an alias inside the node it refers to (&a [*a]) makes a cycle:
//    whoever walks the tree bounds its own depth (StepReader does);
//  - tags are kept only as string_marked(); merge keys (<<) are an ordinary key;
//  - a UTF-8 byte order mark at the start is skipped: columns count from after it.
class YamlDocument {
 public:
  // Nesting deeper than this (collections open inside one another, aliases not
  // counted) is refused: far above the deepest valid library (64 nested control steps
  // at up to three YAML levels each, under four more, ~200), so a library whose steps
  // nest too deep still gets the step reader's own message, and far below what would
  // cost real memory.
  static constexpr int kMaxDepth = 512;

  // Parses the first document of `text`; `file` names it in error messages.
  // Errors: kParse "FILE:LINE:COLUMN: YAML syntax error: <libyaml's problem> (<its
  // context>)" for text that is not YAML (control characters included), or an alias
  // whose anchor was not defined before it; kLimitExceeded "FILE:LINE:COLUMN: the YAML
  // nests deeper than 512 levels" at the first collection past kMaxDepth; kInternal
  // when libyaml runs out of memory. May throw std::bad_alloc.
  [[nodiscard]] static Result<YamlDocument> Parse(std::string_view text,
                                                  std::string_view file);

  YamlDocument(YamlDocument&&) = default;
  YamlDocument& operator=(YamlDocument&&) = default;
  YamlDocument(const YamlDocument&) = delete;
  YamlDocument& operator=(const YamlDocument&) = delete;

  YamlNode root() const { return YamlNode(this, root_); }

  // The bytes of every scalar, one after the other: for a caller that replaced
  // characters of the text before parsing and puts them back here, byte for byte
  // (FlowEscapes). Lengths cannot change; handles stay valid.
  std::span<char> mutable_scalar_bytes() { return scalars_; }

 private:
  friend class YamlNode;
  friend class YamlDocumentBuilder;  // yaml_document.cc

  // 20 bytes a node; a collection's children are a range of children_ (a mapping's as
  // key, value, key, value ...), a scalar's text a range of scalars_.
  struct Node {
    YamlKind kind = YamlKind::kNull;
    bool string_marked = false;
    std::uint32_t line = 0;
    std::uint32_t column = 0;
    std::uint32_t begin = 0;
    std::uint32_t size = 0;
  };

  YamlDocument() = default;

  std::vector<Node> nodes_;              // nodes_[0] is the null root of an empty text
  std::vector<std::uint32_t> children_;  // node indexes
  std::string scalars_;
  std::uint32_t root_ = 0;
};

// ---- YamlNode, inline: the loader calls these for every node.

inline YamlKind YamlNode::kind() const {
  return document_ == nullptr ? YamlKind::kNull : document_->nodes_[index_].kind;
}

inline YamlMark YamlNode::mark() const {
  if (document_ == nullptr) return {};
  const YamlDocument::Node& node = document_->nodes_[index_];
  return {static_cast<int>(node.line), static_cast<int>(node.column)};
}

inline std::string_view YamlNode::scalar() const {
  if (!IsScalar()) return {};
  const YamlDocument::Node& node = document_->nodes_[index_];
  return std::string_view(document_->scalars_).substr(node.begin, node.size);
}

inline bool YamlNode::string_marked() const {
  return document_ != nullptr && document_->nodes_[index_].string_marked;
}

inline std::size_t YamlNode::size() const {
  if (!IsSequence() && !IsMapping()) return 0;
  const YamlDocument::Node& node = document_->nodes_[index_];
  return IsMapping() ? node.size / 2 : node.size;
}

inline YamlNode YamlNode::item(std::size_t index) const {
  const YamlDocument::Node& node = document_->nodes_[index_];
  return YamlNode(document_, document_->children_[node.begin + index]);
}

inline YamlNode YamlNode::key(std::size_t index) const {
  const YamlDocument::Node& node = document_->nodes_[index_];
  return YamlNode(document_, document_->children_[node.begin + 2 * index]);
}

inline YamlNode YamlNode::value(std::size_t index) const {
  const YamlDocument::Node& node = document_->nodes_[index_];
  return YamlNode(document_, document_->children_[node.begin + 2 * index + 1]);
}

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_YAML_DOCUMENT_H_
