#pragma once
// Progress on stderr for long work: a live bar when stderr is a terminal, otherwise a
// plain line every few seconds (for logs and CI). Thread-safe.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace swarmform::support {

class Progress {
 public:
  // total = 0: unknown total (counts only). quiet: print nothing.
  Progress(std::string label, std::uint64_t total, bool quiet = false, std::FILE* stream = stderr,
           double line_interval_seconds = 5.0);
  ~Progress();
  void set_total(std::uint64_t total);
  // No eta from the share of units done (when the units are uneven and the note gives a
  // better one).
  void hide_count_eta() { count_eta_ = false; }
  // Adds `n` finished units; `note` (optional) is shown after the counts.
  void advance(std::uint64_t n = 1, const std::string& note = "");
  void finish();

 private:
  void print_locked(bool final);
  std::string label_;
  std::uint64_t total_;
  std::uint64_t done_ = 0;
  bool quiet_;
  std::FILE* stream_;
  bool tty_;
  double interval_;
  bool finished_ = false;
  bool count_eta_ = true;
  std::string note_;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mutex_;
};

}  // namespace swarmform::support
