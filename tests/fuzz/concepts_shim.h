// Force-included (-include) into every file of the fuzzing build when clang is older
// than 19 (CMakeLists.txt, SELFASSESS_FUZZ). libstdc++ 12 declares std::expected only
// when __cpp_concepts >= 202002L; clang 16 implements what <expected> needs from C++20
// concepts (P0848, conditionally trivial special members) but still advertises
// 201907L, so without this <expected> is empty and nothing of selfassess compiles.
#undef __cpp_concepts
#define __cpp_concepts 202002L
