#pragma once
// The simulated sensor: what one robot can know about the others. It sees every robot within
// rho_sensor (relative position, and whether that robot is visibly executing an action) and
// bins them into the 8 links of the moore layout by bearing.
//
// Sectors: link k (0 = N, 1 = NE, ..., 7 = NW, clockwise as in docs/method.md §1) covers bearings
// [45k - 22.5, 45k + 22.5) degrees clockwise from North. So a bearing exactly on a border
// belongs to the sector clockwise of it: 22.5 deg is NE, 67.5 is E, 337.5 is N, 0 is N.
// The nearest robot in a sector is the one that occupies that link.
#include <array>
#include <vector>

#include "core/state.hpp"
#include "sim/continuous/vec2.hpp"

namespace swarmform::sim::continuous {

class World;

// Bearing of an offset in degrees clockwise from North, in [0, 360).
double bearing_degrees(Vec2 offset);
// The link (0..7) whose sector holds a bearing in degrees (any real value).
int sector_of_bearing(double degrees);
// The link of an offset, by comparisons against tan(22.5 deg) (no trigonometry); the same
// rule as sector_of_bearing(bearing_degrees(offset)) up to rounding right at a border.
int sector_of(Vec2 offset);

struct SensedNeighbour {
  Vec2 offset;        // position relative to the sensing robot, m (x East, y North)
  double distance = 0;
  int sector = 0;     // link 0..7
  bool acting = false;
};

struct SensorReading {
  double time = 0;
  Vec2 odometry;  // the robot's own position (its dead reckoning; perfect here)
  std::vector<SensedNeighbour> neighbours;  // every robot within range (in the world's index order)
  std::array<int, 8> nearest{-1, -1, -1, -1, -1, -1, -1, -1};  // per link: index into neighbours, -1 empty
  core::State state = 0;               // moore local state id (l1 = N is the most significant bit)
  bool any_acting = false;       // some neighbour is executing an action
  bool state_acting = false;     // the nearest robot of some sector is executing an action
  double nearest_distance = 0;   // to the closest neighbour (infinity when alone)
};

// Whether neighbour i is one that the authors' simulator adds to the state's robots besides
// the nearest per sector (SimConfig::state_north_overflow): in the N sector, west of due North.
// Their template checks the last of its nine angles (360 deg) against a flag past the end of
// the eight links, which is never set, so every such robot passes.
inline bool north_overflow(const SensorReading& r, std::size_t i) {
  const auto& n = r.neighbours[i];
  return n.sector == 0 && n.offset.x < 0 && static_cast<int>(i) != r.nearest[0];
}

// Bins neighbour offsets (with their acting flags) into a reading. Used by Sensor and tests.
SensorReading make_reading(std::vector<SensedNeighbour> neighbours, double time = 0, Vec2 odometry = {});
// The same into `out`, reusing its storage (neighbours already in out.neighbours).
void finish_reading(SensorReading& out);

class Sensor {
 public:
  explicit Sensor(double range) : range_(range) {}
  double range() const { return range_; }
  // What robot i senses at time t.
  SensorReading read(const World& world, std::size_t i, double t) const;
  // The same into `out`, reusing its storage.
  void read_into(const World& world, std::size_t i, double t, SensorReading& out) const;
  // Only the local state id (the ground-truth checks use the same binning).
  core::State state_of(const World& world, std::size_t i, double t) const;

 private:
  double range_;
};

}  // namespace swarmform::sim::continuous
