// Internal to the action library loader: hides the '?' and parenthesized ',' that
// yaml-cpp 0.7 cannot read in a flow collection, and restores them in scalars read back.
#ifndef SELFASSESS_MODEL_YAML_FLOW_ESCAPE_H_
#define SELFASSESS_MODEL_YAML_FLOW_ESCAPE_H_

#include <string>
#include <string_view>

namespace selfassess::internal {

// Two characters cannot stand in a plain scalar inside a flow collection, although the
// terms of a library need them there:
//  - '?' starting a variable: yaml-cpp 0.7 ends a plain scalar at '?' in flow context, so
//    [?part:bodypart] and [standing(?actor)] are "unknown token" errors, although
//    YAML 1.2 allows them;
//  - ',' between a term's arguments: YAML splits [at(?x, table)] into "at(?x" and
//  "table)".
// Before parsing, the loader therefore replaces each '?' that starts a variable name, and
// each ',' inside parentheses on its line, by a control byte that does not occur in the
// text, and turns those bytes back in every scalar it reads. Neither replacement can
// change the meaning of a valid library (a split term never parses), and one byte stands
// for one byte, so yaml-cpp's line and column marks stay right. A value type; copies are
// independent and all methods are const.
class FlowEscapes {
 public:
  // Picks two control bytes absent from `text`; when there are none, nothing is escaped.
  explicit FlowEscapes(std::string_view text);

  // `text` with the '?' and ',' described above replaced by the control bytes; the
  // result has the same length, byte for byte.
  std::string Hide(std::string_view text) const;
  // Undoes Hide() in one scalar read from the hidden text.
  std::string Restore(std::string text) const;

 private:
  char question_ = 0;  // stands for '?'; 0 when nothing is escaped
  char comma_ = 0;     // stands for ','; 0 when nothing is escaped
};

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_YAML_FLOW_ESCAPE_H_
