// Fuzz harness: the utterance parser (UtteranceParser::Parse, dialogue/parser.h) on
// arbitrary bytes, against the Nao library of the repository (nao/library/nao.yaml,
// loaded once). The header promises it never fails and never throws, whatever the
// bytes; the request it returns must print.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "dialogue/parser.h"
#include "dialogue/request.h"
#include "model/action_library.h"
#include "model/error.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

const selfassess::UtteranceParser& Parser() {
  static const selfassess::ActionLibrary library = [] {
    const std::string path = SELFASSESS_SOURCE_DIR "/nao/library/nao.yaml";
    selfassess::Result<selfassess::ActionLibrary> loaded =
        selfassess::ActionLibrary::LoadFile(path);
    if (!loaded) {
      std::fprintf(stderr, "utterance_fuzz: %s\n", loaded.error().message.c_str());
      std::exit(1);
    }
    return std::move(*loaded);
  }();
  static const selfassess::UtteranceParser parser(library);
  return parser;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const selfassess::Request request =
      Parser().Parse(selfassess::fuzz::AsText(data, size));
  FUZZ_EXPECT(!selfassess::ToString(request).empty());
  return 0;
}
