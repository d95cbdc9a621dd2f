// The paper's demonstration transcript (DESIGN.md section 6), line for line: what
// `selfassess chat --script nao/demo.script` and the dialogue's ScriptPlayer must print.
#ifndef SELFASSESS_TESTS_SUPPORT_DEMO_TRANSCRIPT_H_
#define SELFASSESS_TESTS_SUPPORT_DEMO_TRANSCRIPT_H_

#include <string>
#include <vector>

namespace selfassess::testing_support {

inline const std::vector<std::string>& DemoTranscript() {
  static const std::vector<std::string> transcript = {
      "Human: Hello Dempster.",
      "Robot: Hello Tyler.",
      "Human: Do you know how to dance?",
      "Robot: Yes.",
      "Human: Describe how to dance.",
      "Robot: To dance, I raise my arms, I lower my arms, I look left, I look right, I look "
      "forward, I raise my arms, and I lower my arms.",
      "Human: What is the probability that you can dance?",
      "Robot: The probability that I dance is 0.9.",
      "Human: Please dance.",
      "Robot: Okay.",
      "Human: Pause.",
      "Robot: Okay.",
      "Human: What is the current step of dance?",
      "Robot: The current step of dance is that I look right.",
      "Human: What is the previous step of dance?",
      "Robot: The previous step of dance is that I look left.",
      "Human: What is the next step of dance?",
      "Robot: The next step of dance is that I look forward.",
      "Human: Resume.",
      "Robot: Okay.",
      "Human: What is the probability that you can dance?",
      "Robot: The probability that I dance is 0.91667.",
  };
  return transcript;
}

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_SUPPORT_DEMO_TRANSCRIPT_H_
