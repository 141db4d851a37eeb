#include "unique/search_progress.hpp"

#include <cmath>

#include <fmt/format.h>

namespace swarmform::unique {

std::string short_count(double n) {
  static const char* kUnit[] = {"", " k", " M", " G", " T"};
  int u = 0;
  while (std::abs(n) >= 1000 && u < 4) {
    n /= 1000;
    ++u;
  }
  return u == 0 ? fmt::format("{:.0f}", n) : fmt::format("{:.1f}{}", n, kUnit[u]);
}

std::string short_duration(double seconds) {
  if (seconds < 120) return fmt::format("{:.0f} s", seconds);
  if (seconds < 7200) return fmt::format("{:.0f} min", seconds / 60);
  return fmt::format("{:.1f} h", seconds / 3600);
}

SearchProgressNote::SearchProgressNote(std::function<double()> estimate)
    : estimate_of_(std::move(estimate)), start_(std::chrono::steady_clock::now()) {}

std::string SearchProgressNote::note(std::uint64_t arrangements, std::uint64_t nodes_done, std::uint64_t nodes_here) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (estimate_of_ && elapsed >= 1.0) std::call_once(once_, [&] { estimate_ = estimate_of_(); });
  return format(estimate_.load(), arrangements, nodes_done, nodes_here, elapsed);
}

std::string SearchProgressNote::format(double estimate, std::uint64_t arrangements, std::uint64_t nodes_done,
                                       std::uint64_t nodes_here, double elapsed) {
  std::string out = fmt::format("{} arrangements", arrangements);
  if (!(estimate > 0)) return out;
  const double done = static_cast<double>(nodes_done);
  out += fmt::format("; {} of ~{} nodes (estimate)", short_count(done), short_count(estimate));
  if (done >= estimate) return out + ", beyond the estimate";
  if (nodes_here > 0 && elapsed > 0)
    out += ", eta ~" + short_duration(elapsed * (estimate - done) / static_cast<double>(nodes_here));
  return out;
}

}  // namespace swarmform::unique
