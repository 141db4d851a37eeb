#include "support/progress.hpp"

#include <unistd.h>

#include <fmt/format.h>

namespace swarmform::support {

Progress::Progress(std::string label, std::uint64_t total, bool quiet, std::FILE* stream, double interval)
    : label_(std::move(label)), total_(total), quiet_(quiet), stream_(stream), interval_(interval) {
  tty_ = ::isatty(::fileno(stream_)) != 0;
  start_ = last_print_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::set_total(std::uint64_t total) {
  std::lock_guard lock(mutex_);
  total_ = total;
}

void Progress::advance(std::uint64_t n, const std::string& note) {
  std::lock_guard lock(mutex_);
  done_ += n;
  if (!note.empty()) note_ = note;
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if ((tty_ && since >= 0.1) || (!tty_ && since >= interval_)) {
    last_print_ = now;
    print_locked(false);
  }
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!quiet_ && (tty_ || std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= interval_))
    print_locked(true);
}

void Progress::print_locked(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string counts = total_ ? fmt::format("{}/{}", done_, total_) : fmt::format("{}", done_);
  std::string eta;
  if (count_eta_ && total_ && done_ && done_ < total_) eta = fmt::format(", eta {:.0f}s", elapsed * (total_ - done_) / done_);
  const std::string note = note_.empty() ? "" : "  " + note_;
  if (tty_) {
    std::string bar;
    if (total_) {
      const int width = 30;
      const int filled = static_cast<int>(width * std::min(1.0, double(done_) / double(total_)));
      bar = fmt::format("[{}{}] ", std::string(filled, '#'), std::string(width - filled, '.'));
    }
    fmt::print(stream_, "\r{}: {}{} ({:.1f}s{}){}\x1b[K{}", label_, bar, counts, elapsed, eta, note, final ? "\n" : "");
  } else {
    fmt::print(stream_, "{}: {} ({:.1f}s{}){}\n", label_, counts, elapsed, eta, note);
  }
  std::fflush(stream_);
}

}  // namespace swarmform::support
