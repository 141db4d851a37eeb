#include "sim/continuous/placement.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "sim/continuous/neighbour_grid.hpp"
#include "support/input_error.hpp"

namespace swarmform::sim::continuous {

using support::InputError;

bool connected_within(const std::vector<Vec2>& points, double range) {
  if (points.size() <= 1) return true;
  NeighbourGrid grid;
  grid.build(points, range);
  std::vector<unsigned char> seen(points.size(), 0);
  std::vector<std::uint32_t> queue{0};
  seen[0] = 1;
  std::size_t reached = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Vec2 p = points[queue[head]];
    grid.for_each_candidate(p, range, [&](std::uint32_t j) {
      if (seen[j] || norm2(points[j] - p) > range * range) return;
      seen[j] = 1;
      ++reached;
      queue.push_back(j);
    });
  }
  return reached == points.size();
}

Placement place_robots(const SimConfig& c, std::size_t n, Rng& rng,
                       const std::function<bool(const std::vector<Vec2>&)>& reject) {
  const auto& p = c.placement;
  Placement out;
  if (p.kind == "pattern") {
    for (auto cell : p.cells)
      out.positions.push_back({c.rho_des * cell.x + rng.uniform(-p.jitter, p.jitter),
                               c.rho_des * cell.y + rng.uniform(-p.jitter, p.jitter)});
    return out;
  }
  const double radius = p.disc_radius > 0 ? p.disc_radius : p.disc_radius_per_sqrt_robot * std::sqrt(static_cast<double>(n));
  const bool gaussian = p.kind == "gaussian";
  for (out.draws = 1; out.draws <= p.max_redraws; ++out.draws) {
    out.positions.clear();
    bool failed = false;
    for (std::size_t i = 0; i < n && !failed; ++i) {
      // Rejection sampling of a free point; a crowded disc gives up and redraws everything.
      bool placed = false;
      for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
        Vec2 q;
        if (gaussian) {
          q.x = p.sigma * rng.normal();
          q.y = p.sigma * rng.normal();
        } else {
          const double r = radius * std::sqrt(rng.uniform01());
          const double a = 2 * std::numbers::pi * rng.uniform01();
          q = {r * std::sin(a), r * std::cos(a)};
        }
        bool free = true;
        for (auto o : out.positions)
          if (norm2(o - q) < p.min_spacing * p.min_spacing) {
            free = false;
            break;
          }
        if (free) {
          out.positions.push_back(q);
          placed = true;
        }
      }
      failed = !placed;
    }
    const double range = p.connect_range > 0 ? p.connect_range : c.rho_sensor;
    if (!failed && connected_within(out.positions, range) && !(reject && reject(out.positions))) return out;
  }
  if (gaussian)
    throw InputError(fmt::format("placement: no connected arrangement of {} robots with min_spacing {} m and sigma {} m after {} draws",
                                 n, p.min_spacing, p.sigma, p.max_redraws));
  throw InputError(fmt::format(
      "placement: no connected arrangement of {} robots with min_spacing {} m in a disc of radius {} m after {} draws",
      n, p.min_spacing, radius, p.max_redraws));
}

}  // namespace swarmform::sim::continuous
