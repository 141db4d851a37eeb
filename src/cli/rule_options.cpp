#include "cli/rule_options.hpp"

#include <fmt/format.h>

#include "unique/auto_exempt.hpp"

namespace swarmform::cli {

rules::RuleSpec resolve_auto_exempt(rules::RuleSpec spec, const core::Pattern& pattern, int threads) {
  if (spec.exempt != "auto") return spec;
  spec.exempt = "default";
  const rules::Behaviour behaviour = spec.build_behaviour();
  if (!behaviour.require_cardinal && !behaviour.cardinal_connected) return spec;  // no exemption list to grow
  const rules::RuleSet default_rules = spec.build_rules(pattern);
  const auto found = unique::auto_exempt(default_rules, pattern, threads);
  fmt::print(stderr, "{}\n", unique::describe(found));
  // Nothing added: the behaviour keeps its own list (and its label).
  if (found.exempt == default_rules.north_exempt()) return spec;
  std::string ids;
  for (auto s : found.exempt) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(s);
  }
  spec.exempt = ids.empty() ? "none" : ids;
  return spec;
}

void RuleOptions::add_to(CLI::App& command) {
  command.add_option("--layout", layout, "Sensor layout: moore, vonneumann, moore:R, offsets:dx,dy;...")
      ->capture_default_str();
  command.add_option("--actions", actions, "Action space: moore, vonneumann, moves:dx,dy;... (default: the layout's)");
  command.add_option("--variant", variant, "Behaviour preset: baseline, alt1, alt2, alt3, alt4, alt4c")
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
  auto* cc = command.add_flag("--cardinal-connected", cardinal_connected,
                              "Keep only actions after which the local group is one N/E/S/W-connected piece "
                              "(exempt states: the moves with the fewest pieces; alt4c rule)");
  auto* ad = command.add_flag("--allow-disconnected", allow_disconnected, "Turn the cardinal-connected rule off");
  cc->excludes(ad);
  command.add_option("--exempt", exempt,
                     "States exempt from require-cardinal / cardinal-connected: ids (e.g. 162,3), none, default, "
                     "or auto (add blocked states of the other all-static arrangements until the pattern is unique)");
  command.add_flag("--no-north", no_north,
                   "Robots without a compass: rules on rotation classes (quarter turns), each robot in its own "
                   "frame, the pattern formed in any rotation");
}

}  // namespace swarmform::cli
