#include "model/yaml_flow_escape.h"

#include <algorithm>

#include "model/action_library_syntax.h"

namespace selfassess::internal {

FlowEscapes::FlowEscapes(std::string_view text) {
  for (char candidate : std::string_view("$^;=<+")) {
    if (text.find(candidate) != std::string_view::npos) continue;
    if (question_ == 0) {
      question_ = candidate;
    } else {
      comma_ = candidate;
      return;
    }
  }
  question_ = 0;
}

std::string FlowEscapes::Hide(std::string_view text) const {
  std::string out(text);
  if (comma_ == 0) return out;
  int depth = 0;  // parentheses open on the current line
  for (std::size_t i = 0; i < out.size(); ++i) {
    char c = out[i];
    if (c == '\n') {
      depth = 0;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      depth = std::max(depth - 1, 0);
    } else if (c == ',' && depth > 0) {
      out[i] = comma_;
    } else if (c == '?' && i + 1 < out.size() && IsNameStart(out[i + 1])) {
      out[i] = question_;
    }
  }
  return out;
}

void FlowEscapes::Restore(std::span<char> scalars) const {
  if (comma_ == 0) return;
  for (char& c : scalars) {
    if (c == question_) c = '?';
    if (c == comma_) c = ',';
  }
}

}  // namespace selfassess::internal
