// A program built against an installed selfassess: loads a one-action library from a
// YAML string, assesses its primitive, whose explicit prior is Beta(8, 2), and prints
// the mean, "mean 0.8". Any error goes to stderr with exit status 1.
#include <iostream>

#include "plans/plan_assessor.h"

int main() {
  using namespace selfassess;
  auto library = ActionLibrary::LoadString(R"(robot: {name: R}
actions:
  - name: wave
    primitive: true
    prior: {mean: 0.8, strength: 10}
)",
                                           "consumer.yaml");
  if (!library) {
    std::cerr << "consumer: " << library.error().message << "\n";
    return 1;
  }
  auto wave = Term::Parse("wave");
  if (!wave) {
    std::cerr << "consumer: " << wave.error().message << "\n";
    return 1;
  }
  const PerformanceModel model;
  const PlanAssessor assessor(*library, model, /*beliefs=*/nullptr);
  auto assessment = assessor.Assess(*wave, Context());
  if (!assessment) {
    std::cerr << "consumer: " << assessment.error().message << "\n";
    return 1;
  }
  std::cout << "mean " << assessment->success.mean << "\n";
  return 0;
}
