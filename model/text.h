// Small text helpers shared by every module that reads lines: files, flags, chat
// scripts.
#ifndef SELFASSESS_MODEL_TEXT_H_
#define SELFASSESS_MODEL_TEXT_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace selfassess {

// `text` without leading and trailing white space (space, tab, CR, LF, VT, FF, as
// std::isspace in the C locale). A view into `text`.
std::string_view Trim(std::string_view text);

// The byte offset of the first byte of `text` that is not part of well-formed UTF-8
// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or of its first
// NUL byte; nullopt when there is none.
std::optional<std::size_t> FindInvalidUtf8OrNul(std::string_view text);

// The whole UTF-8 character that starts at `offset` (1 to 4 bytes; one byte when the
// text is not well-formed there). REQUIRES: offset < text.size().
std::string_view CharacterAt(std::string_view text, std::size_t offset);

// `text` shortened for an error message: at most `max_bytes` bytes, cut at a character
// boundary, with "... (N bytes)" appended when cut; bytes that are not well-formed UTF-8
// or are control characters are shown as \xNN. A message echoes what the user gave
// exactly when it is short, and never repeats a 128 KB input.
std::string Excerpt(std::string_view text, std::size_t max_bytes = 80);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_TEXT_H_
