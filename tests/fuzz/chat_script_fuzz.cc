// Fuzz harness: the chat-script parser (ParseChatScript, dialogue/chat_script.h) on
// arbitrary bytes. An error is a fine answer; a script that parses has its lines in
// source order, and its utterances are not empty.
#include <cstddef>
#include <cstdint>

#include "dialogue/chat_script.h"
#include "model/error.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  selfassess::Result<selfassess::ChatScript> script =
      selfassess::ParseChatScript(selfassess::fuzz::AsText(data, size), "fuzz.script");
  if (!script) return 0;
  int previous_line = 0;
  for (const selfassess::ChatLine& line : script->lines) {
    FUZZ_EXPECT(line.line > previous_line);
    previous_line = line.line;
    if (line.kind == selfassess::ChatLine::Kind::kHuman) FUZZ_EXPECT(!line.text.empty());
  }
  return 0;
}
