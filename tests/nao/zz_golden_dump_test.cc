// TEMPORARY: dumps existing primitives' results for a bit-for-bit comparison.
#include <gtest/gtest.h>
#include <cstdio>
#include "nao/sim_nao.h"
namespace selfassess {
namespace {
TEST(ZzGoldenDump, Dump) {
  std::FILE* out = std::fopen(std::getenv("GOLDEN_OUT"), "w");
  ASSERT_NE(out, nullptr);
  const char* plan[] = {"raise(arms)", "lower(arms)", "look(left)", "look(right)",
                        "look(forward)", "detect(ball)", "sit", "stand", "detect(person)",
                        "turn(left)", "walk(closer)", "kick(ball)", "wave(rightarm)",
                        "wave(leftarm)", "speak(greeting)", "speak(name)", "turn(right)",
                        "walk(forward)", "raise(leftarm)", "look(up)", "look(down)", "lower(leftarm)"};
  const char* contexts[][4] = {{"", "", "", ""},
                               {"battery=0.1", "clutter=high", "floor=grass", "light=dark"},
                               {"clutter=medium", "light=dim", "floor=tile", ""}};
  const GroundTruth truth{SimulatedNaoOptions{}};
  for (auto& ctx : contexts) {
    std::vector<std::string> features;
    for (const char* f : ctx) if (*f) features.push_back(f);
    const Context context = *Context::Parse(features);
    for (const char* p : plan) {
      const Signature s = *Signature::Parse(p);
      std::fprintf(out, "truth %s %s p=%.17g med=%.17g sd=%.17g slow=%.17g\n", p,
                   context.ToString().c_str(), truth.SuccessProbability(s, context),
                   truth.MedianDurationS(s, context), truth.DurationLogSd(s, context),
                   truth.SlowdownFactor(s, context));
    }
    for (std::uint64_t seed : {1, 2, 3, 77}) {
      VirtualClock clock;
      SimulatedNao::Options options;
      options.seed = seed;
      SimulatedNao nao(clock, options, context);
      for (int i = 0; i < 300; ++i) {
        const PrimitiveResult r = nao.Execute(*Signature::Parse(plan[i % std::size(plan)]), {});
        auto o = nao.Observe(*Term::Parse(i % 2 ? "detected(ball)" : "far(person)"));
        std::fprintf(out, "%llu %d %d %.17g %s %d | %s\n", (unsigned long long)seed, i,
                     (int)r.outcome, r.duration_s, r.justification.c_str(), o.value_or(-1),
                     nao.joint_state().ToString().substr(0, 400).c_str());
      }
    }
  }
  std::fclose(out);
}
}  // namespace
}  // namespace selfassess
