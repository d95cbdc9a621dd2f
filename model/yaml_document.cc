#include "model/yaml_document.h"

#include <fmt/format.h>
#include <yaml.h>

#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "model/action_script.h"

namespace selfassess::internal {
namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

// libyaml counts its marks in characters; SourceLocation (and yaml-cpp before) in
// bytes. Walks the text from one mark to the next, so that converting the marks of a
// whole document costs one pass over it: libyaml reports them in text order, and a
// step back (an error's context) walks back as far.
class MarkTracker {
 public:
  explicit MarkTracker(std::string_view text) : text_(text) {}

  // Line (1 + the '\n' before it) and byte column of character `char_index`.
  YamlMark At(std::size_t char_index) {
    while (char_index_ < char_index && byte_ < text_.size()) {
      if (text_[byte_] == '\n') {
        ++line_;
        line_start_ = byte_ + 1;
      }
      ++byte_;
      while (byte_ < text_.size() && IsContinuation(text_[byte_])) ++byte_;
      ++char_index_;
    }
    while (char_index_ > char_index && byte_ > 0) {
      --byte_;
      while (byte_ > 0 && IsContinuation(text_[byte_])) --byte_;
      --char_index_;
      if (text_[byte_] == '\n') {
        --line_;
        const std::size_t previous = byte_ == 0 ? std::string_view::npos
                                                : text_.rfind('\n', byte_ - 1);
        line_start_ = previous == std::string_view::npos ? 0 : previous + 1;
      }
    }
    return AtByte();
  }

  // Line and column of byte `offset` (libyaml's reader errors count bytes).
  YamlMark AtOffset(std::size_t offset) const {
    MarkTracker from_start(text_);
    while (from_start.byte_ < offset && from_start.byte_ < text_.size()) {
      if (text_[from_start.byte_] == '\n') {
        ++from_start.line_;
        from_start.line_start_ = from_start.byte_ + 1;
      }
      ++from_start.byte_;
    }
    return from_start.AtByte();
  }

 private:
  static bool IsContinuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

  YamlMark AtByte() const {
    return {static_cast<int>(line_), static_cast<int>(byte_ - line_start_) + 1};
  }

  std::string_view text_;
  std::size_t char_index_ = 0;
  std::size_t byte_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;  // byte offset of the current line
};

// Frees an event that libyaml filled in, whatever path leaves the loop.
class EventHolder {
 public:
  EventHolder() = default;
  EventHolder(const EventHolder&) = delete;
  EventHolder& operator=(const EventHolder&) = delete;
  ~EventHolder() { Clear(); }

  yaml_event_t* get() { return &event_; }
  void set_filled() { filled_ = true; }
  void Clear() {
    if (filled_) yaml_event_delete(&event_);
    filled_ = false;
  }

 private:
  yaml_event_t event_{};
  bool filled_ = false;
};

std::string_view AsText(const yaml_char_t* text) {
  return text == nullptr ? std::string_view() : reinterpret_cast<const char*>(text);
}

bool IsNullText(std::string_view text) {
  return text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL";
}

}  // namespace

// Turns libyaml's events into the nodes of a YamlDocument.
class YamlDocumentBuilder {
 public:
  YamlDocumentBuilder(std::string_view text, std::string_view file)
      : text_(text), file_(file), marks_(text) {}
  YamlDocumentBuilder(const YamlDocumentBuilder&) = delete;
  YamlDocumentBuilder& operator=(const YamlDocumentBuilder&) = delete;
  ~YamlDocumentBuilder() {
    if (parser_ready_) yaml_parser_delete(&parser_);
  }

  Result<YamlDocument> Build();

 private:
  // A collection whose end event has not come yet; its children so far are
  // pending_[first_pending ...].
  struct OpenCollection {
    std::uint32_t node;
    std::size_t first_pending;
  };

  Result<void> Handle(const yaml_event_t& event);
  std::uint32_t AddNode(YamlKind kind, const yaml_mark_t& mark);
  void Register(const yaml_char_t* anchor, std::uint32_t node);
  void Attach(std::uint32_t node);
  std::unexpected<Error> Fail(ErrorCode code, const YamlMark& mark, std::string what) const;
  std::unexpected<Error> ParserError();

  std::string_view text_;
  std::string file_;
  MarkTracker marks_;
  yaml_parser_t parser_{};
  bool parser_ready_ = false;
  YamlDocument document_;
  std::vector<OpenCollection> open_;
  std::vector<std::uint32_t> pending_;
  std::unordered_map<std::string, std::uint32_t> anchors_;
};

Result<YamlDocument> YamlDocumentBuilder::Build() {
  // Node indexes and text offsets are 32 bits; a library is at most 16 MiB anyway.
  if (text_.size() > std::numeric_limits<std::uint32_t>::max() / 4) {
    return Fail(ErrorCode::kLimitExceeded, {}, "the YAML text is larger than 1 GiB");
  }
  if (yaml_parser_initialize(&parser_) == 0) {
    return MakeError(ErrorCode::kInternal,
                     fmt::format("{}: cannot parse the YAML: out of memory", file_));
  }
  parser_ready_ = true;
  yaml_parser_set_input_string(&parser_, reinterpret_cast<const unsigned char*>(text_.data()),
                               text_.size());
  document_.nodes_.push_back({});  // the root of a stream without a document
  document_.root_ = 0;
  // Reserved, not touched: pages that stay unused cost no memory. A scalar is never
  // longer than its text (aliases copy nothing), and a node takes at least about four
  // bytes of text ("- a\n", "a, "), so these never grow but on odd texts ({a, b, c}).
  document_.scalars_.reserve(text_.size());
  document_.nodes_.reserve(text_.size() / 4 + 1);
  document_.children_.reserve(text_.size() / 4 + 1);

  EventHolder event;
  for (;;) {
    if (yaml_parser_parse(&parser_, event.get()) == 0) return ParserError();
    event.set_filled();
    const yaml_event_type_t type = event.get()->type;
    // What follows the first document is not read (as yaml-cpp's YAML::Load).
    if (type == YAML_STREAM_END_EVENT || type == YAML_DOCUMENT_END_EVENT ||
        type == YAML_NO_EVENT) {
      break;
    }
    if (auto ok = Handle(*event.get()); !ok) return std::unexpected(ok.error());
    event.Clear();
  }
  return std::move(document_);
}

Result<void> YamlDocumentBuilder::Handle(const yaml_event_t& event) {
  switch (event.type) {
    case YAML_SCALAR_EVENT: {
      const auto& scalar = event.data.scalar;
      const std::string_view value(reinterpret_cast<const char*>(scalar.value),
                                   scalar.length);
      const bool plain = scalar.style == YAML_PLAIN_SCALAR_STYLE;
      const bool tagged = scalar.tag != nullptr;
      const bool null = plain && !tagged && IsNullText(value);
      const std::uint32_t node =
          AddNode(null ? YamlKind::kNull : YamlKind::kScalar, event.start_mark);
      YamlDocument::Node& data = document_.nodes_[node];
      data.string_marked = tagged ? AsText(scalar.tag) == "!" : !plain;
      if (!null) {
        data.begin = static_cast<std::uint32_t>(document_.scalars_.size());
        data.size = static_cast<std::uint32_t>(value.size());
        document_.scalars_.append(value);
      }
      Register(scalar.anchor, node);
      Attach(node);
      return Ok();
    }
    case YAML_ALIAS_EVENT: {
      const std::string_view name = AsText(event.data.alias.anchor);
      const auto found = anchors_.find(std::string(name));
      if (found == anchors_.end()) {
        return Fail(ErrorCode::kParse, marks_.At(event.start_mark.index),
                    fmt::format("YAML syntax error: the alias *{} refers to no anchor "
                                "defined before it",
                                name));
      }
      Attach(found->second);
      return Ok();
    }
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
      const bool sequence = event.type == YAML_SEQUENCE_START_EVENT;
      if (open_.size() >= static_cast<std::size_t>(YamlDocument::kMaxDepth)) {
        return Fail(ErrorCode::kLimitExceeded, marks_.At(event.start_mark.index),
                    fmt::format("the YAML nests deeper than {} levels",
                                YamlDocument::kMaxDepth));
      }
      const std::uint32_t node =
          AddNode(sequence ? YamlKind::kSequence : YamlKind::kMapping, event.start_mark);
      // Registered before its children are read: an alias inside refers to it.
      Register(sequence ? event.data.sequence_start.anchor : event.data.mapping_start.anchor,
               node);
      open_.push_back({node, pending_.size()});
      return Ok();
    }
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: {
      const OpenCollection open = open_.back();
      open_.pop_back();
      YamlDocument::Node& data = document_.nodes_[open.node];
      data.begin = static_cast<std::uint32_t>(document_.children_.size());
      data.size = static_cast<std::uint32_t>(pending_.size() - open.first_pending);
      document_.children_.insert(document_.children_.end(),
                                 pending_.begin() + static_cast<std::ptrdiff_t>(open.first_pending),
                                 pending_.end());
      pending_.resize(open.first_pending);
      Attach(open.node);
      return Ok();
    }
    default:  // stream and document start: nothing to build
      return Ok();
  }
}

std::uint32_t YamlDocumentBuilder::AddNode(YamlKind kind, const yaml_mark_t& mark) {
  const YamlMark at = marks_.At(mark.index);
  YamlDocument::Node node;
  node.kind = kind;
  node.line = static_cast<std::uint32_t>(at.line);
  node.column = static_cast<std::uint32_t>(at.column);
  document_.nodes_.push_back(node);
  return static_cast<std::uint32_t>(document_.nodes_.size() - 1);
}

void YamlDocumentBuilder::Register(const yaml_char_t* anchor, std::uint32_t node) {
  if (anchor == nullptr) return;
  // A name anchored again refers to the latest node from there on (YAML 1.2, 3.2.2.2).
  anchors_.insert_or_assign(std::string(AsText(anchor)), node);
}

void YamlDocumentBuilder::Attach(std::uint32_t node) {
  if (open_.empty()) {
    document_.root_ = node;
  } else {
    pending_.push_back(node);
  }
}

std::unexpected<Error> YamlDocumentBuilder::Fail(ErrorCode code, const YamlMark& mark,
                                                 std::string what) const {
  const SourceLocation location{file_, mark.line, mark.column};
  return std::unexpected(Error{code, fmt::format("{}: {}", location.ToString(), what)});
}

std::unexpected<Error> YamlDocumentBuilder::ParserError() {
  if (parser_.error == YAML_MEMORY_ERROR) {
    return std::unexpected(Error{ErrorCode::kInternal,
                                 fmt::format("{}: cannot parse the YAML: out of memory", file_)});
  }
  std::string problem(parser_.problem != nullptr ? parser_.problem : "unknown problem");
  if (parser_.error == YAML_READER_ERROR) {
    // The reader counts bytes and names the offending one (or code point).
    if (parser_.problem_value >= 0) {
      problem += fmt::format(" (#x{:02X})", parser_.problem_value);
    }
    return Fail(ErrorCode::kParse, marks_.AtOffset(parser_.problem_offset),
                "YAML syntax error: " + problem);
  }
  const YamlMark at = marks_.At(parser_.problem_mark.index);
  if (parser_.context != nullptr) {
    const YamlMark context = marks_.At(parser_.context_mark.index);
    problem += fmt::format(" ({} at line {}, column {})", parser_.context, context.line,
                           context.column);
  }
  return Fail(ErrorCode::kParse, at, "YAML syntax error: " + problem);
}

Result<YamlDocument> YamlDocument::Parse(std::string_view text, std::string_view file) {
  if (text.starts_with(kByteOrderMark)) text.remove_prefix(kByteOrderMark.size());
  return YamlDocumentBuilder(text, file).Build();
}

}  // namespace selfassess::internal
