#include "model/script_index.h"

namespace selfassess {

ScriptIndex::ScriptIndex(const std::vector<ActionScript>& scripts) {
  for (std::size_t position = 0; position < scripts.size(); ++position) {
    const ActionScript& script = scripts[position];
    auto [it, inserted] = by_name_.try_emplace(script.name);
    for (auto [arity, earlier] : it->second) {
      if (arity == script.arity() && !first_duplicate_) {
        first_duplicate_ = Duplicate{position, earlier};
      }
    }
    it->second.emplace_back(script.arity(), position);
  }
}

std::optional<std::size_t> ScriptIndex::Find(std::string_view name,
                                             std::size_t arity) const {
  auto it = by_name_.find(name);
  if (it == by_name_.end()) return std::nullopt;
  for (auto [script_arity, position] : it->second) {
    if (script_arity == arity) return position;
  }
  return std::nullopt;
}

bool ScriptIndex::HasName(std::string_view name) const { return by_name_.contains(name); }

}  // namespace selfassess
