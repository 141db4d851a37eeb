#include "sim/continuous/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/continuous/world.hpp"

namespace swarmform {

double bearing_degrees(Vec2 offset) {
  double deg = std::atan2(offset.x, offset.y) * (180.0 / std::numbers::pi);
  if (deg < 0) deg += 360.0;
  if (deg >= 360.0) deg -= 360.0;
  return deg;
}

int sector_of_bearing(double degrees) {
  const int k = static_cast<int>(std::floor((degrees + 22.5) / 45.0));
  return ((k % 8) + 8) % 8;
}

namespace {
// Moore state bit of link k: l1 (k = 0) is the most significant of 8 bits.
constexpr State link_bit(int k) { return State{1} << (7 - k); }
}  // namespace

SensorReading make_reading(std::vector<SensedNeighbour> neighbours, double time, Vec2 odometry) {
  SensorReading r;
  r.time = time;
  r.odometry = odometry;
  // Nearest first; ties by bearing so the order never depends on the caller's order.
  std::sort(neighbours.begin(), neighbours.end(), [](const SensedNeighbour& a, const SensedNeighbour& b) {
    if (a.distance != b.distance) return a.distance < b.distance;
    if (a.offset.x != b.offset.x) return a.offset.x < b.offset.x;
    return a.offset.y < b.offset.y;
  });
  r.neighbours = std::move(neighbours);
  r.nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.neighbours.size(); ++k) {
    const auto& n = r.neighbours[k];
    if (r.nearest[n.sector] < 0) r.nearest[n.sector] = static_cast<int>(k);
    r.state |= link_bit(n.sector);
    r.any_acting = r.any_acting || n.acting;
    r.nearest_distance = std::min(r.nearest_distance, n.distance);
  }
  return r;
}

SensorReading Sensor::read(const World& world, std::size_t i, double t) const {
  std::vector<SensedNeighbour> seen;
  world.for_each_within(i, t, range_, [&](std::size_t j, Vec2 d) {
    SensedNeighbour n;
    n.offset = d;
    n.distance = norm(d);
    n.sector = sector_of(d);
    n.acting = world.acting(j);
    seen.push_back(n);
  });
  return make_reading(std::move(seen), t, world.position_at(i, t));
}

State Sensor::state_of(const World& world, std::size_t i, double t) const {
  State s = 0;
  world.for_each_within(i, t, range_, [&](std::size_t, Vec2 d) { s |= link_bit(sector_of(d)); });
  return s;
}

}  // namespace swarmform
