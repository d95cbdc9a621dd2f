// Where the benchmarks find the Nao library, shared by the programs of bench/ that load
// it: $SELFASSESS_NAO_LIBRARY, else the source tree's nao/library/nao.yaml (found from
// this header's own path, which CMake passes absolute), else relative to the working
// directory (the repository root).
#ifndef SELFASSESS_BENCH_NAO_LIBRARY_PATH_H_
#define SELFASSESS_BENCH_NAO_LIBRARY_PATH_H_

#include <cstdlib>
#include <filesystem>
#include <string>

namespace selfassess::bench {

inline std::string NaoLibraryPath() {
  if (const char* path = std::getenv("SELFASSESS_NAO_LIBRARY")) return path;
  const std::filesystem::path beside =
      std::filesystem::path(__FILE__).parent_path().parent_path() / "nao/library/nao.yaml";
  if (std::filesystem::exists(beside)) return beside.string();
  return "nao/library/nao.yaml";
}

}  // namespace selfassess::bench

#endif  // SELFASSESS_BENCH_NAO_LIBRARY_PATH_H_
