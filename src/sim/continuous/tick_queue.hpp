#pragma once
// The event queue of the continuous simulator: each robot's next controller tick, earliest
// first. A binary min-heap with replace_top, so that a tick is rescheduled by one sift-down
// instead of a pop and a push. Keys (time, robot) are unique, so any correct heap yields the
// same order: by time, and at equal times by robot index.
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace swarmform::sim::continuous {

struct Tick {
  double time;
  std::uint32_t robot;
};

// A key is held as one 128-bit integer, time's bits above the robot: times are finite and
// not negative, and for those the bits of a double order as its value, so integer comparisons
// give the (time, robot) order without the branches of comparing doubles and then indices.
class TickQueue {
 public:
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  void push(Tick t) {
    const Key key = key_of(t);
    std::size_t k = heap_.size();
    heap_.push_back(key);
    while (k > 0) {
      const std::size_t up = (k - 1) / 2;
      if (!(heap_[up] > key)) break;
      heap_[k] = heap_[up];
      k = up;
    }
    heap_[k] = key;
  }
  // The earliest tick (the queue is not empty).
  Tick top() const {
    const Key key = heap_[0];
    return {std::bit_cast<double>(static_cast<std::uint64_t>(key >> 32)), static_cast<std::uint32_t>(key)};
  }
  // Replaces the earliest tick by t. The smaller child is picked without a branch (which of
  // two children is smaller is a coin toss the processor cannot predict).
  void replace_top(Tick t) {
    const Key key = key_of(t);
    const std::size_t n = heap_.size();
    std::size_t k = 0;
    while (true) {
      std::size_t c = 2 * k + 1;
      if (c >= n) break;
      if (c + 1 < n) c += static_cast<std::size_t>(heap_[c] > heap_[c + 1]);
      if (!(key > heap_[c])) break;
      heap_[k] = heap_[c];
      k = c;
    }
    heap_[k] = key;
  }

 private:
  __extension__ typedef unsigned __int128 Key;
  static Key key_of(Tick t) {
    if (!(t.time >= 0) || !std::isfinite(t.time)) throw std::logic_error("sim: a tick time must be finite and not negative");
    // + 0.0 turns a negative zero into a positive one (the same time, the bits of 0).
    return static_cast<Key>(std::bit_cast<std::uint64_t>(t.time + 0.0)) << 32 | t.robot;
  }
  std::vector<Key> heap_;
};

}  // namespace swarmform::sim::continuous
