#include "cli/option_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

namespace swarmform::cli {

namespace {

std::string whole_number_range(std::uint64_t min, std::uint64_t max) {
  if (max == std::numeric_limits<std::uint64_t>::max()) return fmt::format("a whole number of at least {}", min);
  return fmt::format("a whole number from {} to {}", min, max);
}

// The value as a finite double, or an error text.
std::string parse_finite(const std::string& value, double& out) {
  if (value.empty()) return "must be a number (got nothing)";
  char* end = nullptr;
  out = std::strtod(value.c_str(), &end);
  if (end != value.c_str() + value.size()) return fmt::format("must be a number (got {})", value);
  if (!std::isfinite(out)) return fmt::format("must be a finite number (got {})", value);
  return {};
}

}  // namespace

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& value) -> std::string {
        const std::string want = whole_number_range(min, max);
        if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos)
          return fmt::format("must be {} (got {})", want, value);
        std::uint64_t n = 0;
        const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
        if (ec == std::errc::result_out_of_range || (ec == std::errc() && n > max))
          return fmt::format("{} is too large: must be {}", value, want);
        if (ec != std::errc() || end != value.data() + value.size())
          return fmt::format("must be {} (got {})", want, value);
        if (n < min) return fmt::format("must be {} (got {})", want, value);
        return {};
      },
      "");
}

CLI::Validator finite_at_least(double min) {
  return CLI::Validator(
      [min](std::string& value) -> std::string {
        double x = 0;
        if (auto error = parse_finite(value, x); !error.empty()) return error;
        if (x < min) return fmt::format("must be at least {:g} (got {})", min, value);
        return {};
      },
      "");
}

CLI::Validator finite_positive() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        double x = 0;
        if (auto error = parse_finite(value, x); !error.empty()) return error;
        if (!(x > 0)) return fmt::format("must be above 0 (got {})", value);
        return {};
      },
      "");
}

CLI::Validator finite_between(double low, double high) {
  return CLI::Validator(
      [low, high](std::string& value) -> std::string {
        double x = 0;
        if (auto error = parse_finite(value, x); !error.empty()) return error;
        if (!(x > low && x < high)) return fmt::format("must be above {:g} and below {:g} (got {})", low, high, value);
        return {};
      },
      "");
}

}  // namespace swarmform::cli
