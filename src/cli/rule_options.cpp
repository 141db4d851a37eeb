#include "cli/rule_options.hpp"

namespace swarmform::cli {

void RuleOptions::add_to(CLI::App& command) {
  command.add_option("--layout", layout, "Sensor layout: moore, vonneumann, moore:R, offsets:dx,dy;...")
      ->capture_default_str();
  command.add_option("--actions", actions, "Action space: moore, vonneumann, moves:dx,dy;... (default: the layout's)");
  command.add_option("--variant", variant, "Behaviour preset: baseline, alt1, alt2, alt3, alt4")
      ->check(CLI::IsMember(rules::Behaviour::preset_names()))
      ->capture_default_str();
  auto* nr = command.add_flag("--no-repeat", no_repeat, "The robot that just moved may not move next (alt1 rule)");
  auto* ar = command.add_flag("--allow-repeat", allow_repeat, "Turn the no-repeat rule off");
  nr->excludes(ar);
  command.add_option("--max-neighbours", max_neighbours,
                     "Block non-desired states with more than K neighbours (K, or none)");
  auto* rc = command.add_flag("--require-cardinal", require_cardinal,
                              "Keep only actions after which every robot of the local group has a N/E/S/W neighbour");
  auto* nc = command.add_flag("--allow-non-cardinal", allow_non_cardinal, "Turn the require-cardinal rule off");
  rc->excludes(nc);
  command.add_option("--exempt", exempt,
                     "States exempt from require-cardinal: ids (e.g. 162,3), none, or default");
  command.add_flag("--no-north", no_north,
                   "Robots without a compass: rules on rotation classes (quarter turns), each robot in its own "
                   "frame, the pattern formed in any rotation");
}

}  // namespace swarmform::cli
