#include "model/action_library.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include "model/action_library_loader.h"

namespace selfassess {
namespace {

Result<std::string> ReadWholeFile(const std::string& path, std::size_t max_bytes) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    return MakeError(
        ErrorCode::kIo,
        fmt::format("cannot read action library '{}': it is a directory", path));
  }
  // A regular file larger than the limit is refused before it is read (a 50 MB name
  // took 9 s to read and parse); a pipe is read and then checked by the loader.
  if (std::filesystem::is_regular_file(path, error)) {
    const auto size = std::filesystem::file_size(path, error);
    if (!error && size > max_bytes) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("{}: the library has {} bytes, more than {} {}", path,
                                   size, max_bytes, LimitHint("file_bytes", max_bytes)));
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return MakeError(
        ErrorCode::kIo,
        fmt::format("cannot read action library '{}': {}", path,
                    std::error_code(errno, std::generic_category()).message()));
  }
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) {
    return MakeError(ErrorCode::kIo,
                     fmt::format("cannot read action library '{}'", path));
  }
  return contents.str();
}

// True when every argument bound to a ground value is a member of its declared type.
bool ArgumentsFitTypes(const ActionLibrary& library, const ActionScript& script,
                       const Bindings& bindings) {
  for (const ArgumentSpec& arg : script.args) {
    if (arg.type.empty()) continue;
    Term value = Substitute(Term::Variable(arg.variable), bindings);
    if (value.IsGround() && !library.IsOfType(value, arg.type)) return false;
  }
  return true;
}

Bindings ActorBindings() {
  Bindings bindings;
  bindings.emplace(std::string(kActorVariable),
                   Term::Constant(std::string(kSelfConstant)));
  return bindings;
}

}  // namespace

Result<ActionLibrary> ActionLibrary::LoadFile(const std::string& path,
                                              const LibraryLimits& limits) {
  auto text = ReadWholeFile(path, limits.max_file_bytes);
  if (!text) return std::unexpected(text.error());
  return LoadString(*text, path, limits);
}

Result<ActionLibrary> ActionLibrary::LoadString(std::string_view yaml,
                                                std::string_view source_name,
                                                const LibraryLimits& limits) {
  auto parts = internal::LoadLibraryParts(yaml, source_name, limits);
  if (!parts) return std::unexpected(parts.error());
  return ActionLibrary(std::move(*parts));
}

ActionLibrary::ActionLibrary(Parts parts)
    : robot_name_(std::move(parts.robot_name)),
      scripts_(std::move(parts.scripts)),
      types_(std::move(parts.types)),
      initial_facts_(std::move(parts.initial_facts)),
      initial_rules_(std::move(parts.initial_rules)),
      index_(parts.index ? std::move(*parts.index) : ScriptIndex(scripts_)) {}

const ActionScript* ActionLibrary::FindByName(std::string_view name,
                                              std::size_t arity) const {
  const auto position = index_.Find(name, arity);
  return position ? &scripts_[*position] : nullptr;
}

bool ActionLibrary::HasActionNamed(std::string_view name) const { return index_.HasName(name); }

bool ActionLibrary::IsOfType(const Term& value, const std::string& type) const {
  auto it = types_.find(type);
  if (it == types_.end()) return true;
  return std::find(it->second.begin(), it->second.end(), value) != it->second.end();
}

std::optional<ScriptMatch> ActionLibrary::Find(const Term& action) const {
  if (!action.is_atomic_or_compound()) return std::nullopt;
  const ActionScript* script = FindByName(action.name(), action.arity());
  if (script == nullptr) return std::nullopt;
  Bindings bindings = ActorBindings();
  if (!Unify(script->Head(), action, bindings)) return std::nullopt;
  if (!ArgumentsFitTypes(*this, *script, bindings)) return std::nullopt;
  return ScriptMatch{script, std::move(bindings)};
}

std::vector<ScriptMatch> ActionLibrary::FindByPostCondition(const Term& state) const {
  std::vector<ScriptMatch> matches;
  for (const ActionScript& script : scripts_) {
    for (const Term& post : script.post) {
      if (post.name() == "not" && post.arity() == 1) continue;
      Bindings bindings = ActorBindings();
      if (!Unify(post, state, bindings)) continue;
      if (!ArgumentsFitTypes(*this, script, bindings)) continue;
      matches.push_back(ScriptMatch{&script, std::move(bindings)});
      break;
    }
  }
  return matches;
}

Result<BeliefStore> ActionLibrary::MakeInitialBeliefs(
    BeliefStore::Options options) const {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  BeliefStore store(options);
  for (const Term& fact : initial_facts_) {
    if (auto ok = store.Assert(fact); !ok) {
      return std::unexpected(ok.error().WithContext("initial belief " + fact.ToString()));
    }
  }
  for (const Rule& rule : initial_rules_) {
    if (auto ok = store.AddRule(rule); !ok) {
      return std::unexpected(ok.error().WithContext("initial rule " + rule.ToString()));
    }
  }
  return store;
}

}  // namespace selfassess
