// Internal to the action library loader: hides the '?' and parenthesized ',' that YAML
// would not read as term text in a flow collection, and restores them in scalars.
#ifndef SELFASSESS_MODEL_YAML_FLOW_ESCAPE_H_
#define SELFASSESS_MODEL_YAML_FLOW_ESCAPE_H_

#include <span>
#include <string>
#include <string_view>

namespace selfassess::internal {

// Two characters cannot stand in a plain scalar inside a flow collection, although the
// terms of a library need them there:
//  - '?' starting a variable: libyaml reads a '?' that starts a flow entry as the key
//    indicator, so [?part:bodypart] is the mapping {part:bodypart: null}, and yaml-cpp
//    0.7 (used before) ended a plain scalar at any '?' ("unknown token");
//  - ',' between a term's arguments: YAML splits [at(?x, table)] into "at(?x" and
//    "table)".
// Before parsing, the loader therefore replaces each '?' that starts a variable name, and
// each ',' inside parentheses on its line, by a stand-in character that does not occur
// in the text, and turns those back in every scalar it reads. Neither replacement can
// change the meaning of a valid library (a split term never parses), and one byte
// stands for one byte, so line and column marks stay right. The stand-ins are printable
// ASCII (libyaml refuses control characters) that mean nothing to YAML in a plain,
// quoted or block scalar, at its start or inside, nor after a '\' in a double-quoted
// one: '$', '^', ';', '=', '<', '+' in that order. A library that holds five of them
// is parsed unescaped. A value type; copies are independent and all methods are const.
class FlowEscapes {
 public:
  // Picks two stand-ins absent from `text`; when there are not two, nothing is escaped.
  explicit FlowEscapes(std::string_view text);

  // `text` with the '?' and ',' described above replaced by the control bytes; the
  // result has the same length, byte for byte.
  std::string Hide(std::string_view text) const;
  // Undoes Hide() in the scalars read from the hidden text, in place.
  void Restore(std::span<char> scalars) const;

 private:
  char question_ = 0;  // stands for '?'; 0 when nothing is escaped
  char comma_ = 0;     // stands for ','; 0 when nothing is escaped
};

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_YAML_FLOW_ESCAPE_H_
