// One libFuzzer entry point per parser (tests/fuzz/<name>_fuzz.cpp). The rule each
// target enforces: bad input may only end in faceover::Error (the project's message
// that names the file or field); any other exception, a crash, a sanitizer report or
// a hang is a finding. Built with clang and -fsanitize=fuzzer by scripts/fuzz, and with
// any compiler as an ordinary ctest (fuzz_replay.cpp) that replays the seed corpus
// and every kept crash input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "faceover/support/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace faceover::fuzz {

inline std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

/// Runs `f`; faceover::Error is the expected answer to bad input and is swallowed
/// (printed to stderr when FACEOVER_FUZZ_VERBOSE is set: how far a seed gets).
template <class F>
int expect_only_faceover_errors(F&& f) {
  static const bool verbose = std::getenv("FACEOVER_FUZZ_VERBOSE") != nullptr;
  try {
    f();
  } catch (const faceover::Error& e) {
    if (verbose) std::fprintf(stderr, "faceover::Error: %s\n", e.what());
  }
  return 0;
}

}  // namespace faceover::fuzz
