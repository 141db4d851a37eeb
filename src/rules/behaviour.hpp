#pragma once
// A behaviour is a rule set applied on top of Q_safe (docs/method.md §4). Each rule is a field, so a
// user can combine them; the presets baseline and alt1..alt4 are just fixed combinations.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/layout.hpp"

namespace swarmform::rules {

struct Behaviour {
  // The preset this behaviour started from ("baseline", "alt1", ...), "imported" for a
  // rule table read from a file.
  std::string preset = "baseline";
  // The robot that moved at step k may not move at step k+1 unless it is the only active one.
  bool no_repeat = false;
  // Non-desired states with more than this many neighbours are blocked.
  std::optional<int> max_neighbours;
  // Keep an action only if, after the move, every robot of the local group has a N/E/S/W
  // neighbour inside the group.
  bool require_cardinal = false;
  // Stricter (docs/rules.md, "alt4c"): keep an action only if, after the move, the local group
  // (the neighbours and the mover) is one piece under N/E/S/W adjacency. Exempt states keep
  // instead their safe actions with the fewest such pieces.
  bool cardinal_connected = false;
  // States that keep their actions despite require_cardinal (or cardinal_connected). Unset: the layout's default
  // (the state with neighbours N, E and W: id 162 for moore).
  std::optional<std::vector<core::State>> exempt;
  // The robots have no compass (docs/method.md §10): a robot cannot tell a state from its
  // quarter turns, so the desired states and the exemption list are closed under turns and
  // the rules are a function of the rotation class. Not part of any preset.
  bool no_north = false;

  static Behaviour from_preset(std::string_view name);  // throws InputError
  static const std::vector<std::string>& preset_names();

  // A one-line description: the preset and every rule in force.
  std::string describe(const core::Layout& layout) const;
  // The preset name, plus "+" and each rule that differs from the preset.
  std::string label() const;
  bool operator==(const Behaviour&) const = default;
};

// The exemption list in force for a layout (closed under quarter turns when no_north).
std::vector<core::State> exempt_states(const Behaviour& behaviour, const core::Layout& layout);
// The state with neighbours N, E and W when the layout senses them (empty list otherwise).
std::vector<core::State> default_exempt_states(const core::Layout& layout);

}  // namespace swarmform::rules
