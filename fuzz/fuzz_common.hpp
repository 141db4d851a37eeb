#pragma once
// What every fuzz target shares (docs/reliability.md). A parser may reject its input only
// with support::InputError (exit 2: the user's) or support::LimitError (exit 3 by design:
// a valid input too large for us); any other exception escapes and the fuzzer reports it
// as a crash, as does a failed invariant (FUZZ_CHECK) or a sanitizer report.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "support/input_error.hpp"
#include "support/limit_error.hpp"

#define FUZZ_CHECK(condition)                                                              \
  do {                                                                                     \
    if (!(condition)) {                                                                    \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)

namespace swarmform::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `parse` and returns 0; an InputError or LimitError is a rejected input, not a finding.
template <class Parse>
int rejecting_bad_input(Parse&& parse) {
  try {
    parse();
  } catch (const support::InputError&) {
  } catch (const support::LimitError&) {
  }
  return 0;
}

}  // namespace swarmform::fuzz
