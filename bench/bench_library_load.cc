// Loading a large action library (issue 12's figure: 100,000 primitive actions, a
// 3.6 MB file, "well under a second"). The text is made in memory, the same as
// bench/make_action_library.py writes: N primitives p0 .. p<N-1>, then one composite
// `all` calling three of them; flow style is one `{name: p7, primitive: true}` per line,
// block style two lines per action. The figure is the median wall time of
// ActionLibrary::LoadString (parse, read, validate) over the repetitions; nothing here
// asserts a timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "model/action_library.h"

namespace selfassess {
namespace {

enum class Style { kFlow = 0, kBlock = 1 };

std::string MakeLibrary(int actions, Style style) {
  std::string yaml = "robot: {name: R}\nactions:\n";
  for (int i = 0; i < actions; ++i) {
    const std::string name = "p" + std::to_string(i);
    if (style == Style::kFlow) {
      yaml += "  - {name: " + name + ", primitive: true}\n";
    } else {
      yaml += "  - name: " + name + "\n    primitive: true\n";
    }
  }
  yaml += "  - {name: all, steps: [p0, p" + std::to_string(actions - 1) + ", p" +
          std::to_string(std::min(5000, actions - 1)) + "]}\n";
  return yaml;
}

// Args: the number of primitives, the style (0 flow, 1 block).
void BM_LoadLibrary(benchmark::State& state) {
  const int actions = static_cast<int>(state.range(0));
  const std::string yaml = MakeLibrary(actions, static_cast<Style>(state.range(1)));
  for (auto _ : state) {
    auto library = ActionLibrary::LoadString(yaml, "bench.yaml");
    if (!library) {
      state.SkipWithError(library.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(library->scripts().size());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(yaml.size()));
  state.counters["actions"] = actions + 1;
}

BENCHMARK(BM_LoadLibrary)
    ->ArgNames({"actions", "block"})
    ->Args({1000, 0})
    ->Args({100000, 0})
    ->Args({100000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace selfassess

BENCHMARK_MAIN();
