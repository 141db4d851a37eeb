// The continuous simulator's event queue against a sorted list: the same ticks in the same
// order (by time, then robot), including equal times, zero, negative zero, times that differ
// in the last bit and times across binades.
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "sim/continuous/tick_queue.hpp"

using swarmform::sim::continuous::Tick;
using swarmform::sim::continuous::TickQueue;

namespace {

bool before(const Tick& a, const Tick& b) { return std::tie(a.time, a.robot) < std::tie(b.time, b.robot); }

}  // namespace

TEST(TickQueue, PopsInTimeThenRobotOrderLikeASortedList) {
  std::mt19937_64 gen(5);
  for (int round = 0; round < 200; ++round) {
    const std::uint32_t n = 1 + static_cast<std::uint32_t>(gen() % 60);
    // Times from a small set (many ties), near powers of two, or spread out.
    auto draw = [&]() {
      switch (gen() % 4) {
        case 0: return static_cast<double>(gen() % 4) * 0.25;
        case 1: return std::nextafter(std::ldexp(1.0, static_cast<int>(gen() % 6)), (gen() % 2) ? 0.0 : 100.0);
        case 2: return (gen() % 2) ? -0.0 : 0.0;
        default: return std::uniform_real_distribution<double>(0, 64)(gen);
      }
    };
    TickQueue q;
    std::vector<Tick> pending;
    for (std::uint32_t r = 0; r < n; ++r) {
      const Tick t{draw(), r};
      q.push(t);
      pending.push_back(t);
    }
    ASSERT_EQ(q.size(), n);
    // Reschedule the earliest tick 300 times, as the simulation does, and compare each pop.
    for (int step = 0; step < 300; ++step) {
      const auto first = std::min_element(pending.begin(), pending.end(), before);
      const Tick top = q.top();
      ASSERT_EQ(top.robot, first->robot) << "round " << round << " step " << step;
      ASSERT_EQ(top.time, first->time);
      const Tick next{top.time + ((gen() % 3) == 0 ? 0.0 : draw()), top.robot};
      *first = next;
      q.replace_top(next);
    }
  }
}

TEST(TickQueue, RefusesTimesWithoutAnOrder) {
  TickQueue q;
  EXPECT_THROW(q.push({-1.0, 0}), std::logic_error);
  EXPECT_THROW(q.push({std::nan(""), 0}), std::logic_error);
  EXPECT_THROW(q.push({INFINITY, 0}), std::logic_error);
  q.push({-0.0, 3});
  q.push({0.0, 1});
  EXPECT_EQ(q.top().robot, 1u);  // -0 and +0 are the same time: the smaller robot first
  EXPECT_TRUE(std::signbit(q.top().time) == false);
}
