// Small text helpers shared by every module that reads lines: files, flags, chat
// scripts.
#ifndef SELFASSESS_MODEL_TEXT_H_
#define SELFASSESS_MODEL_TEXT_H_

#include <string_view>

namespace selfassess {

// `text` without leading and trailing white space (space, tab, CR, LF, VT, FF, as
// std::isspace in the C locale). A view into `text`.
std::string_view Trim(std::string_view text);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_TEXT_H_
