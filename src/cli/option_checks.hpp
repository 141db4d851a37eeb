#pragma once
// Checks of the numeric options. Every count, seed, limit and duration option goes through
// one of these, so a negative, overflowing, non-finite or meaningless value is rejected
// before it is converted (CLI11 would wrap "-5" into 2^64 - 5 for an unsigned option): exit
// 2 with CLI11's message "--NAME: must be ... (got VALUE)".
#include <cstdint>
#include <limits>

#include <CLI/CLI.hpp>

namespace swarmform::cli {

// A whole number written in decimal digits only (no sign), from `min` to `max`.
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max = std::numeric_limits<std::uint64_t>::max());
// A finite number of at least `min` (seconds, ...).
CLI::Validator finite_at_least(double min);
// A finite number above 0 (a tolerance, a duration that must pass).
CLI::Validator finite_positive();
// A finite number strictly between `low` and `high` (a relaxation factor).
CLI::Validator finite_between(double low, double high);

}  // namespace swarmform::cli
