// Fuzz harness: the action library loader (ActionLibrary::LoadString, which runs
// model/action_library_loader.cc) on arbitrary YAML text. An error (kParse,
// kInvalidArgument, kLimitExceeded, ...) is a fine answer; a library that loads must
// give its initial beliefs.
#include <cstddef>
#include <cstdint>

#include "model/action_library.h"
#include "model/error.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  selfassess::Result<selfassess::ActionLibrary> library =
      selfassess::ActionLibrary::LoadString(selfassess::fuzz::AsText(data, size),
                                            "fuzz.yaml");
  if (!library) return 0;
  auto beliefs = library->MakeInitialBeliefs();
  (void)beliefs;  // an error is fine too
  return 0;
}
