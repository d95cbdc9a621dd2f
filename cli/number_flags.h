// Strict checks of the numbers given on the command line, attached to each numeric
// option before CLI11 converts it: CLI11 alone reads "0x10" as 16 and "-1" as
// 18446744073709551615 for an unsigned option, and an empty "" as nothing at all.
// Only plain decimal numbers pass; the message says what was expected.
#ifndef SELFASSESS_CLI_NUMBER_FLAGS_H_
#define SELFASSESS_CLI_NUMBER_FLAGS_H_

#include <CLI/CLI.hpp>

namespace selfassess::cli {

// Digits only: "0", "42"; not "-1", "+3", "0x10", "1e3", "".
CLI::Validator WholeNumber();
// An optional '-' and digits: "-5", "12".
CLI::Validator SignedWholeNumber();
// A finite decimal number: "0.9", "-2", "1e-3", ".5"; not "", "nan", "inf", "0x1p3".
CLI::Validator DecimalNumber();

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_NUMBER_FLAGS_H_
