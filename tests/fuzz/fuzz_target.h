// The one entry point every harness of tests/fuzz/ defines: libFuzzer calls it in the
// fuzzing build (make fuzz), replay_main.cc calls it on every saved input in the
// ordinary build (make test). A harness returns 0 for any input that is handled,
// errors included; a bug is a crash, a sanitizer report, an exception or a hang.
#ifndef SELFASSESS_TESTS_FUZZ_FUZZ_TARGET_H_
#define SELFASSESS_TESTS_FUZZ_FUZZ_TARGET_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace selfassess::fuzz {

// The input as text (any bytes, NUL included).
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A broken promise of the code under test, found by a harness: names it and aborts,
// so that libFuzzer saves the input and the replay test fails.
[[noreturn]] inline void Broken(const char* file, int line, const char* what) {
  std::fprintf(stderr, "%s:%d: fuzz harness: %s\n", file, line, what);
  std::abort();
}

}  // namespace selfassess::fuzz

// Aborts (a finding) when `condition`, a promise of a header, does not hold.
#define FUZZ_EXPECT(condition)                                                    \
  do {                                                                            \
    if (!(condition)) ::selfassess::fuzz::Broken(__FILE__, __LINE__, #condition); \
  } while (false)

#endif  // SELFASSESS_TESTS_FUZZ_FUZZ_TARGET_H_
