// An index of a library's scripts by name and arity, so that looking one up costs
// O(log n) rather than a scan: a library of 100,000 actions loads in well under a
// second, where the scans made loading quadratic (41 s).
#ifndef SELFASSESS_MODEL_SCRIPT_INDEX_H_
#define SELFASSESS_MODEL_SCRIPT_INDEX_H_

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/action_script.h"

namespace selfassess {

class ScriptIndex {
 public:
  ScriptIndex() = default;
  // Indexes `scripts` by position; of two with the same name and arity the first is
  // found, and the pair is kept as first_duplicate().
  explicit ScriptIndex(const std::vector<ActionScript>& scripts);

  // The position of the script named `name` with `arity` arguments.
  std::optional<std::size_t> Find(std::string_view name, std::size_t arity) const;
  // True when some script has this name (any arity).
  bool HasName(std::string_view name) const;

  // The first script, by position, whose name and arity an earlier one has: (its
  // position, the earlier one's).
  struct Duplicate {
    std::size_t later = 0;
    std::size_t earlier = 0;
  };
  const std::optional<Duplicate>& first_duplicate() const { return first_duplicate_; }

 private:
  // name -> (arity, position) of each script with that name, in library order.
  std::map<std::string, std::vector<std::pair<std::size_t, std::size_t>>, std::less<>>
      by_name_;
  std::optional<Duplicate> first_duplicate_;
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_SCRIPT_INDEX_H_
