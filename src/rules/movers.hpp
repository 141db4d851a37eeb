#pragma once
// The behaviour's choice of who may move in one step (docs/method.md §4 and §8), shared by the grid
// simulator and the global analysis so the no-repeat rule has one definition.
#include <vector>

#include "rules/behaviour.hpp"

namespace swarmform::rules {

// The robots that may move: every active robot, except the last mover when the behaviour
// has no_repeat and some other robot is active. `last_mover` is -1 before the first step.
inline std::vector<int> eligible_movers(const std::vector<int>& active, int last_mover, const Behaviour& behaviour) {
  if (!behaviour.no_repeat || last_mover < 0 || active.size() <= 1) return active;
  std::vector<int> result;
  result.reserve(active.size());
  for (int r : active)
    if (r != last_mover) result.push_back(r);
  return result.empty() ? active : result;
}

// The same rule without building the list, for simulators that keep `active` as an array:
// `last_slot` is the last mover's index in `active` (-1 when it is not active or there is
// none). The count of eligible movers, and the k-th of them in eligible_movers' order.
inline std::size_t eligible_mover_count(std::size_t active_count, int last_slot, const Behaviour& behaviour) {
  return behaviour.no_repeat && last_slot >= 0 && active_count > 1 ? active_count - 1 : active_count;
}
inline int eligible_mover_at(const std::vector<int>& active, int last_slot, const Behaviour& behaviour,
                             std::size_t k) {
  if (behaviour.no_repeat && last_slot >= 0 && active.size() > 1 && k >= static_cast<std::size_t>(last_slot)) ++k;
  return active[k];
}

}  // namespace swarmform::rules
