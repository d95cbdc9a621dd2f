// The YAML parser of the library loader (model/yaml_document.h): the tree, the marks in
// bytes, the scalar rules kept from yaml-cpp, aliases, the nesting bound and errors.
#include "model/yaml_document.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <string_view>

#include "model/yaml_flow_escape.h"

namespace selfassess::internal {
namespace {

using testing::HasSubstr;

// Parses `text`, failing the test on an error; a unique_ptr because node handles point
// at the document.
std::unique_ptr<YamlDocument> ParseOk(std::string_view text) {
  auto document = YamlDocument::Parse(text, "f.yaml");
  if (!document) {
    ADD_FAILURE() << document.error().message;
    return nullptr;
  }
  return std::make_unique<YamlDocument>(std::move(*document));
}

Error ParseError(std::string_view text) {
  auto document = YamlDocument::Parse(text, "f.yaml");
  EXPECT_FALSE(document) << "parsed although it should not: " << text;
  return document ? Error{} : document.error();
}

// Value of `key` in mapping `node` (the first pair with that key); nothing if none.
YamlNode Get(YamlNode node, std::string_view key) {
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (node.key(i).scalar() == key) return node.value(i);
  }
  return YamlNode();
}

void ExpectMark(YamlNode node, int line, int column) {
  EXPECT_EQ(node.mark().line, line);
  EXPECT_EQ(node.mark().column, column);
}

TEST(YamlDocument, BuildsMappingsSequencesAndScalarsInOrder) {
  auto document = ParseOk("b: [x, 'y', {k: v}]\na:\n  - one\n  - two\nb: again\n");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  ASSERT_TRUE(root.IsMapping());
  ASSERT_EQ(root.size(), 3u);  // a key given twice is two pairs, in the order written
  EXPECT_EQ(root.key(0).scalar(), "b");
  EXPECT_EQ(root.key(1).scalar(), "a");
  EXPECT_EQ(root.key(2).scalar(), "b");
  EXPECT_EQ(root.value(2).scalar(), "again");
  const YamlNode flow = root.value(0);
  ASSERT_TRUE(flow.IsSequence());
  ASSERT_EQ(flow.size(), 3u);
  EXPECT_EQ(flow.item(0).scalar(), "x");
  EXPECT_EQ(flow.item(1).scalar(), "y");
  ASSERT_TRUE(flow.item(2).IsMapping());
  EXPECT_EQ(Get(flow.item(2), "k").scalar(), "v");
  const YamlNode block = root.value(1);
  ASSERT_TRUE(block.IsSequence());
  ASSERT_EQ(block.size(), 2u);
  EXPECT_EQ(block.item(1).scalar(), "two");
  EXPECT_EQ(block.item(1).size(), 0u);
  EXPECT_EQ(flow.scalar(), "");  // a collection has no text
}

TEST(YamlDocument, MarksAreOneBasedLinesAndByteColumns) {
  auto document = ParseOk("top:\n  list: [x, \"q\"]\n  block:\n    - name: n\n");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  ExpectMark(root, 1, 1);  // a block mapping starts at its first key
  const YamlNode top = Get(root, "top");
  ExpectMark(top, 2, 3);
  const YamlNode list = Get(top, "list");
  ExpectMark(list, 2, 9);          // the '['
  ExpectMark(list.item(1), 2, 13);  // a quoted scalar starts at its quote
  const YamlNode block = Get(top, "block");
  ExpectMark(block, 4, 5);          // a block sequence at its first '-'
  ExpectMark(block.item(0), 4, 7);  // the mapping at its first key
  EXPECT_EQ(YamlNode().mark().line, 0);
}

TEST(YamlDocument, ColumnsCountBytesNotCharacters) {
  // libyaml counts characters: each 'é' is one to it and two bytes to SourceLocation.
  auto document = ParseOk("a: [\xC3\xA9\xC3\xA9, b]\nc: d\n");
  ASSERT_NE(document, nullptr);
  const YamlNode list = Get(document->root(), "a");
  ExpectMark(list.item(0), 1, 5);
  ExpectMark(list.item(1), 1, 11);
  ExpectMark(document->root().key(1), 2, 1);
}

TEST(YamlDocument, QuotedOrBangTaggedScalarsAreStringMarked) {
  auto document = ParseOk("[1.5, '1.5', \"1.5\", ! 1.5, !!str 1.5, !!float '1.5']");
  ASSERT_NE(document, nullptr);
  const YamlNode list = document->root();
  ASSERT_EQ(list.size(), 6u);
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list.item(i).scalar().substr(0, 3), "1.5") << i;
  }
  EXPECT_FALSE(list.item(0).string_marked());  // plain
  EXPECT_TRUE(list.item(1).string_marked());   // single-quoted
  EXPECT_TRUE(list.item(2).string_marked());   // double-quoted
  EXPECT_TRUE(list.item(3).string_marked());   // the non-specific tag '!'
  // Any other tag counts for nothing, as in yaml-cpp's Tag() != "!".
  EXPECT_FALSE(list.item(4).string_marked());
  EXPECT_FALSE(list.item(5).string_marked());
  auto block = ParseOk("a: |\n  1.5\n");
  ASSERT_NE(block, nullptr);
  EXPECT_TRUE(Get(block->root(), "a").string_marked());  // a block scalar is not plain
}

TEST(YamlDocument, OnlyPlainUntaggedNullWordsAreNull) {
  auto document = ParseOk("{a: ~, b: null, c: Null, d: NULL, e: , f: 'null', g: \"~\", h: nULL, "
                     "i: !!null '', j: }");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  for (std::string_view key : {"a", "b", "c", "d", "e", "j"}) {
    EXPECT_TRUE(Get(root, key).IsNull()) << key;
    EXPECT_EQ(Get(root, key).scalar(), "") << key;
  }
  for (std::string_view key : {"f", "g", "h", "i"}) {
    EXPECT_TRUE(Get(root, key).IsScalar()) << key;
  }
  EXPECT_EQ(Get(root, "f").scalar(), "null");
  EXPECT_TRUE(YamlNode().IsNull());
}

TEST(YamlDocument, TrueNumbersAndInfinityStayText) {
  auto document = ParseOk("[yes, on, true, 0x10, 0o7, .inf, -.NaN, 1e3]");
  ASSERT_NE(document, nullptr);
  const YamlNode list = document->root();
  ASSERT_EQ(list.size(), 8u);
  EXPECT_EQ(list.item(0).scalar(), "yes");
  EXPECT_EQ(list.item(3).scalar(), "0x10");
  EXPECT_EQ(list.item(5).scalar(), ".inf");
  for (std::size_t i = 0; i < list.size(); ++i) EXPECT_TRUE(list.item(i).IsScalar()) << i;
}

TEST(YamlDocument, AnAliasIsTheAnchoredNodeNotACopy) {
  auto document = ParseOk("a: &steps [p, q]\nb: *steps\nc: &s text\nd: *s\n");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  const YamlNode alias = Get(root, "b");
  ASSERT_TRUE(alias.IsSequence());
  ASSERT_EQ(alias.size(), 2u);
  EXPECT_EQ(alias.item(1).scalar(), "q");
  ExpectMark(alias, 1, 4);  // where the anchored node was written, not line 2
  EXPECT_EQ(Get(root, "d").scalar(), "text");
  ExpectMark(Get(root, "d"), 3, 4);
}

TEST(YamlDocument, AnAliasBombStaysAsSmallAsItsText) {
  // Nine levels of ten aliases each: 10^9 "lol"s if aliases were copied.
  std::string bomb = "a0: &a0 lol\n";
  for (int i = 1; i <= 9; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(i - 1);
    bomb += "]\n";
  }
  auto document = ParseOk(bomb);
  ASSERT_NE(document, nullptr);
  EXPECT_EQ(document->mutable_scalar_bytes().size(), std::string_view("a0lol").size() +
                                                         9 * std::string_view("a1").size());
  YamlNode node = Get(document->root(), "a9");
  for (int level = 9; level > 0; --level) {
    ASSERT_EQ(node.size(), 10u) << level;
    node = node.item(9);
  }
  EXPECT_EQ(node.scalar(), "lol");
}

TEST(YamlDocument, AnAliasInsideItsOwnNodeMakesACycle) {
  auto document = ParseOk("&loop [step, *loop]\n");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  ASSERT_EQ(root.size(), 2u);
  const YamlNode inner = root.item(1);
  ASSERT_TRUE(inner.IsSequence());
  EXPECT_EQ(inner.item(0).scalar(), "step");
  EXPECT_TRUE(inner.item(1).item(1).IsSequence());  // and so on, without end
}

TEST(YamlDocument, AnAliasWithoutAnchorIsASyntaxError) {
  Error error = ParseError("a: [x]\nb: *nowhere\n");
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_EQ(error.message,
            "f.yaml:2:4: YAML syntax error: the alias *nowhere refers to no anchor "
            "defined before it");
}

TEST(YamlDocument, NestingIsBoundedAtItsLimit) {
  const int limit = YamlDocument::kMaxDepth;
  auto deepest = ParseOk(std::string(limit, '[') + std::string(limit, ']'));
  ASSERT_NE(deepest, nullptr);
  EXPECT_TRUE(deepest->root().IsSequence());
  Error error = ParseError(std::string(limit + 1, '[') + std::string(limit + 1, ']'));
  EXPECT_EQ(error.code, ErrorCode::kLimitExceeded);
  EXPECT_EQ(error.message, "f.yaml:1:" + std::to_string(limit + 1) +
                               ": the YAML nests deeper than 512 levels");
  // Mappings count as well; 20,000 levels fail as quickly, at the same place.
  Error mappings = ParseError(std::string(20000, '{') + std::string(20000, '}'));
  EXPECT_EQ(mappings.code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(mappings.message, HasSubstr("f.yaml:1:513: "));
}

TEST(YamlDocument, SyntaxErrorsNameLibyamlsProblemContextAndPlace) {
  Error flow = ParseError("robot:\n  name: R\nactions: [a\nb: c\n");
  EXPECT_EQ(flow.code, ErrorCode::kParse);
  EXPECT_EQ(flow.message,
            "f.yaml:4:2: YAML syntax error: did not find expected ',' or ']' (while "
            "parsing a flow sequence at line 3, column 10)");
  Error tab = ParseError("a:\n\tb: c\n");
  EXPECT_THAT(tab.message, HasSubstr("f.yaml:2:1: YAML syntax error: found character that "
                                     "cannot start any token"));
}

TEST(YamlDocument, ControlCharactersAreRefusedAtTheirByte) {
  Error error = ParseError("a: \xC3\xA9x\x01y\n");
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_EQ(error.message,
            "f.yaml:1:7: YAML syntax error: control characters are not allowed (#x01)");
}

TEST(YamlDocument, EmptyTextsAreANullRoot) {
  for (std::string_view text : {"", "# only a comment\n", "---\n", "\n\n", "--- # nothing\n...\n"}) {
    auto document = ParseOk(text);
    ASSERT_NE(document, nullptr) << text;
    EXPECT_TRUE(document->root().IsNull()) << text;
    EXPECT_EQ(document->root().size(), 0u) << text;
  }
}

TEST(YamlDocument, OnlyTheFirstDocumentIsRead) {
  // As yaml-cpp's YAML::Load: the second document, malformed here, is not parsed.
  auto document = ParseOk("a: 1\n---\nb: [\n");
  ASSERT_NE(document, nullptr);
  ASSERT_EQ(document->root().size(), 1u);
  EXPECT_EQ(document->root().key(0).scalar(), "a");
}

TEST(YamlDocument, AByteOrderMarkIsSkippedAndColumnsCountFromAfterIt) {
  auto document = ParseOk("\xEF\xBB\xBF" "a: b\nc: d\n");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  ASSERT_EQ(root.size(), 2u);
  EXPECT_EQ(root.key(0).scalar(), "a");
  ExpectMark(root.key(0), 1, 1);
  ExpectMark(root.value(0), 1, 4);
}

TEST(YamlDocument, CrlfLineEndsAreLineEndsAndNotText) {
  auto document = ParseOk("a: b\r\nc: [d, e]\r\nf: |\r\n  x\r\n  y\r\n");
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  ASSERT_EQ(root.size(), 3u);
  EXPECT_EQ(root.value(0).scalar(), "b");
  ExpectMark(root.key(1), 2, 1);
  ExpectMark(root.value(1).item(1), 2, 8);
  EXPECT_EQ(root.value(2).scalar(), "x\ny\n");
}

TEST(YamlDocument, EscapesOfQuotedScalarsAreResolvedWithTheirLength) {
  auto document = ParseOk("[\"a\\0b\", \"tab\\there\", 'it''s']");
  ASSERT_NE(document, nullptr);
  const YamlNode list = document->root();
  EXPECT_EQ(list.item(0).scalar(), std::string_view("a\0b", 3));
  EXPECT_EQ(list.item(1).scalar(), "tab\there");
  EXPECT_EQ(list.item(2).scalar(), "it's");
}

// The loader's FlowEscapes around the parser: variables and argument commas in flow
// lists come back as term text, byte for byte and at their columns.
TEST(YamlDocument, FlowEscapesKeepVariablesAndCommasInFlowLists) {
  const std::string text = "args: [?part:bodypart, at(?x, table), \"a, b\"]\n";
  {
    // Without the escapes the first item is a mapping and the term is split.
    auto raw = ParseOk(text);
    ASSERT_NE(raw, nullptr);
    const YamlNode list = Get(raw->root(), "args");
    EXPECT_TRUE(list.item(0).IsMapping());
    EXPECT_EQ(list.size(), 4u);
  }
  const FlowEscapes escapes(text);
  auto document = ParseOk(escapes.Hide(text));
  ASSERT_NE(document, nullptr);
  escapes.Restore(document->mutable_scalar_bytes());
  const YamlNode list = Get(document->root(), "args");
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list.item(0).scalar(), "?part:bodypart");
  EXPECT_EQ(list.item(1).scalar(), "at(?x, table)");
  EXPECT_EQ(list.item(2).scalar(), "a, b");
  ExpectMark(list.item(1), 1, 24);
}

}  // namespace
}  // namespace selfassess::internal
