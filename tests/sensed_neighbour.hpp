#pragma once
// A hand-placed neighbour for controller and alignment tests: what the sensor would report.
#include "sim/continuous/sensor.hpp"

namespace swarmform::testing {

inline sim::continuous::SensedNeighbour neighbour(sim::continuous::Vec2 offset, bool acting = false) {
  sim::continuous::SensedNeighbour n;
  n.offset = offset;
  n.distance = norm(offset);
  n.sector = sim::continuous::sector_of(offset);
  n.acting = acting;
  return n;
}

}  // namespace swarmform::testing
