// Fuzz harness: Term::Parse (model/term.h) on arbitrary bytes. An error is a fine
// answer; a term that parses must keep the header's promises: its canonical text
// parses back to an equal term with the same hash, it unifies with itself, and its
// variables, renamed apart, are what Substitute leaves free.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "model/error.h"
#include "model/term.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using selfassess::Term;
  selfassess::Result<Term> term = Term::Parse(selfassess::fuzz::AsText(data, size));
  if (!term) return 0;

  const std::string printed = term->ToString();
  selfassess::Result<Term> again = Term::Parse(printed);
  FUZZ_EXPECT(again.has_value());
  FUZZ_EXPECT(*again == *term);
  FUZZ_EXPECT(again->Hash() == term->Hash());
  FUZZ_EXPECT(again->ToString() == printed);

  selfassess::Bindings bindings;
  FUZZ_EXPECT(selfassess::Unify(*term, *term, bindings));
  const Term substituted = selfassess::Substitute(*term, bindings);
  const Term renamed = selfassess::RenameVariables(substituted, "_r");
  std::vector<std::string> variables;
  selfassess::CollectVariables(renamed, variables);
  FUZZ_EXPECT(renamed.IsGround() == variables.empty());
  FUZZ_EXPECT(renamed.IsGround() == term->IsGround());
  return 0;
}
