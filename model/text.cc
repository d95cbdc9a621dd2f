#include "model/text.h"

#include <fmt/format.h>

namespace selfassess {
namespace {

bool IsBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// The length of the well-formed UTF-8 character at `offset`, or 0 when there is none.
std::size_t CharacterLength(std::string_view text, std::size_t offset) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(offset);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80;
  unsigned char high = 0xBF;  // the allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // no overlong forms
    if (lead == 0xED) high = 0x9F;  // no surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;  // nothing above U+10FFFF
  } else {
    return 0;
  }
  if (offset + length > text.size()) return 0;
  if (byte(offset + 1) < low || byte(offset + 1) > high) return 0;
  for (std::size_t i = 2; i < length; ++i) {
    if (byte(offset + i) < 0x80 || byte(offset + i) > 0xBF) return 0;
  }
  return length;
}

}  // namespace

std::optional<std::size_t> FindInvalidUtf8OrNul(std::string_view text) {
  std::size_t offset = 0;
  while (offset < text.size()) {
    if (text[offset] == '\0') return offset;
    const std::size_t length = CharacterLength(text, offset);
    if (length == 0) return offset;
    offset += length;
  }
  return std::nullopt;
}

std::string_view CharacterAt(std::string_view text, std::size_t offset) {
  const std::size_t length = CharacterLength(text, offset);
  return text.substr(offset, length == 0 ? 1 : length);
}

std::string Excerpt(std::string_view text, std::size_t max_bytes) {
  std::string shown;
  std::size_t offset = 0;
  while (offset < text.size()) {
    const std::size_t length = CharacterLength(text, offset);
    const unsigned char c = static_cast<unsigned char>(text[offset]);
    const bool plain = length > 1 || (length == 1 && c >= 0x20 && c != 0x7F);
    const std::size_t shown_length = plain ? length : 4;
    if (shown.size() + shown_length > max_bytes) break;
    if (plain) {
      shown.append(text.substr(offset, length));
    } else {
      shown += fmt::format("\\x{:02x}", c);
    }
    offset += plain ? length : 1;
  }
  if (offset < text.size()) shown += fmt::format("... ({} bytes)", text.size());
  return shown;
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && IsBlank(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsBlank(text.back())) text.remove_suffix(1);
  return text;
}

}  // namespace selfassess
