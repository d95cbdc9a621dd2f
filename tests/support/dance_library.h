// The paper's Table 1 dance library (tests/support/testdata/dance_library.yaml: dance,
// prior mean 0.9 and strength 5, over raise / lower / look), for the tests that talk
// to it or extend it.
#ifndef SELFASSESS_TESTS_SUPPORT_DANCE_LIBRARY_H_
#define SELFASSESS_TESTS_SUPPORT_DANCE_LIBRARY_H_

#include <fstream>
#include <sstream>
#include <string>

namespace selfassess::testing_support {

// The path of the dance library file.
inline std::string DanceLibraryPath() {
  return std::string(SELFASSESS_SOURCE_DIR) +
         "/tests/support/testdata/dance_library.yaml";
}

// The file's text; empty when it cannot be read (the library then fails to load,
// which the test reports).
inline std::string DanceLibraryYaml() {
  std::ifstream file(DanceLibraryPath());
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_SUPPORT_DANCE_LIBRARY_H_
