#include "rules/behaviour.hpp"

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "support/input_error.hpp"

namespace swarmform::rules {

using support::InputError;
using core::Layout;
using core::State;

const std::vector<std::string>& Behaviour::preset_names() {
  static const std::vector<std::string> names{"baseline", "alt1", "alt2", "alt3", "alt4", "alt4c"};
  return names;
}

Behaviour Behaviour::from_preset(std::string_view name) {
  Behaviour b;
  b.preset = std::string(name);
  if (name == "baseline") return b;
  b.no_repeat = true;
  if (name == "alt1") return b;
  b.max_neighbours = 5;
  if (name == "alt2") return b;
  b.require_cardinal = true;
  if (name == "alt3") return b;
  b.max_neighbours = 4;
  if (name == "alt4") return b;
  b.cardinal_connected = true;
  if (name == "alt4c") return b;
  throw InputError(fmt::format("variant: unknown behaviour '{}' (use baseline, alt1, alt2, alt3, alt4 or alt4c)", name));
}

std::vector<State> default_exempt_states(const Layout& layout) {
  const int n = layout.link_of({0, 1}), e = layout.link_of({1, 0}), w = layout.link_of({-1, 0});
  if (n < 0 || e < 0 || w < 0) return {};
  return {layout.bit(n) | layout.bit(e) | layout.bit(w)};
}

std::vector<State> exempt_states(const Behaviour& behaviour, const Layout& layout) {
  const std::vector<State> listed = behaviour.exempt ? *behaviour.exempt : default_exempt_states(layout);
  if (!behaviour.no_north || !core::quarter_turn_problem(layout.offsets(), layout.name()).empty()) return listed;
  return core::closed_under_turns(layout, listed);
}

static std::string join_states(const std::vector<State>& s) {
  if (s.empty()) return "none";
  std::string out;
  for (auto x : s) {
    if (!out.empty()) out += ',';
    out += std::to_string(x);
  }
  return out;
}

std::string Behaviour::describe(const Layout& layout) const {
  std::string out = preset + ":";
  out += no_repeat ? " no-repeat" : " repeat allowed";
  out += max_neighbours ? fmt::format(", max-neighbours {}", *max_neighbours) : ", no neighbour limit";
  if (cardinal_connected)
    out += fmt::format(", cardinal-connected (exempt {}: fewest pieces)", join_states(exempt_states(*this, layout)));
  else if (require_cardinal)
    out += fmt::format(", require-cardinal (exempt {})", join_states(exempt_states(*this, layout)));
  if (no_north) out += ", no North (rules on rotation classes)";
  return out;
}

std::string Behaviour::label() const {
  if (preset == "imported") return no_north ? preset + "+no-north" : preset;
  Behaviour base;
  try {
    base = from_preset(preset);
  } catch (const InputError&) {
    return preset;
  }
  std::string out = preset;
  if (no_repeat != base.no_repeat) out += no_repeat ? "+no-repeat" : "+allow-repeat";
  if (max_neighbours != base.max_neighbours)
    out += max_neighbours ? fmt::format("+max-neighbours={}", *max_neighbours) : "+no-max-neighbours";
  if (require_cardinal != base.require_cardinal)
    out += require_cardinal ? "+require-cardinal" : "+allow-non-cardinal";
  if (cardinal_connected != base.cardinal_connected)
    out += cardinal_connected ? "+cardinal-connected" : "+allow-disconnected";
  if (exempt != base.exempt) out += "+exempt=" + (exempt ? join_states(*exempt) : std::string("default"));
  if (no_north) out += "+no-north";
  return out;
}

}  // namespace swarmform::rules
