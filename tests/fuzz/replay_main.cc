// The main of a harness in the ordinary (gcc) build: calls LLVMFuzzerTestOneInput on
// every regular file of each directory given, in name order, so that ctest replays the
// seed corpus and every saved crash input (tests/fuzz/CMakeLists.txt). A directory
// that does not exist holds no inputs. Exit status 0 when every input was handled;
// a finding aborts (or is reported by a sanitizer) on the input it names first.
//
// Usage: fuzz_NAME_replay DIRECTORY...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "tests/fuzz/fuzz_target.h"

namespace {

// The regular files of `directory`, sorted; empty when it does not exist.
std::vector<std::filesystem::path> InputsOf(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> inputs;
  std::error_code error;
  for (std::filesystem::directory_iterator it(directory, error), end; !error && it != end;
       it.increment(error)) {
    if (it->is_regular_file()) inputs.push_back(it->path());
  }
  std::sort(inputs.begin(), inputs.end());
  return inputs;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIRECTORY...\n", argv[0]);
    return 2;
  }
  int replayed = 0;
  for (int i = 1; i < argc; ++i) {
    for (const std::filesystem::path& input : InputsOf(argv[i])) {
      std::ifstream file(input, std::ios::binary);
      if (!file) {
        std::fprintf(stderr, "cannot read %s\n", input.c_str());
        return 1;
      }
      std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                                      std::istreambuf_iterator<char>());
      std::fprintf(stderr, "replaying %s (%zu bytes)\n", input.c_str(), bytes.size());
      // A null pointer for an empty input, as libFuzzer may pass.
      LLVMFuzzerTestOneInput(bytes.empty() ? nullptr : bytes.data(), bytes.size());
      ++replayed;
    }
  }
  std::printf("replayed %d inputs\n", replayed);
  return 0;
}
