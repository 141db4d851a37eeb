#include "report/rules_summary.hpp"

#include <bit>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "core/local_state.hpp"
#include "rules/rotation_classes.hpp"
#include "rules/rules_json.hpp"

namespace swarmform::report {

using core::ActionMask;
using core::Layout;
using core::Pattern;
using core::State;
using core::action_list_json;
using core::is_simplicial;
using core::pattern_json;
using core::pictures_side_by_side;
using rules::RuleSet;
using rules::rules_config_json;

RuleCounts count_rules(const RuleSet& rules) {
  RuleCounts c;
  const Layout& L = rules.layout();
  c.states = L.state_count();
  for (State s = 1; s <= L.full_mask(); ++s) {
    const auto mask = rules.actions_of(s);
    const bool simplicial = is_simplicial(L, s);
    c.simplicial += simplicial;
    if (rules.is_desired(s)) {
      ++c.desired;
    } else if (mask) {
      ++c.active;
      c.active_simplicial += simplicial;
      c.state_action_pairs += static_cast<std::uint64_t>(std::popcount(mask));
    } else {
      ++c.blocked;
    }
  }
  return c;
}

namespace {

std::string action_labels(const RuleSet& rules, ActionMask mask) {
  std::string acts;
  for (ActionMask m = mask; m; m &= m - 1) acts += fmt::format(" {}", rules.actions().label(std::countr_zero(m)));
  return acts;
}

// Without North (docs/method.md §10): the classes under quarter turns, with their members.
std::string rotation_classes_text(const RuleSet& rules, const RulesSummaryOptions& options) {
  const auto classes = rules::rotation_classes(rules);
  std::size_t count[3] = {0, 0, 0};
  for (const auto& c : classes) ++count[static_cast<int>(c.state_class)];
  std::string out = fmt::format(
      "\nrotation classes ({}: {} desired, {} blocked, {} active; no North: a robot sees only the class, and a "
      "member's actions are the representative's turned with it)\n",
      classes.size(), count[0], count[1], count[2]);
  out += fmt::format("  {:>8}  {:<8} {:<36} {}\n", "rep", "class", "members", "actions of rep");
  std::size_t rows = 0;
  for (const auto& c : classes) {
    if (rows++ == options.table_limit) {
      out += fmt::format("  ... {} more classes (raise --table-limit to see them)\n", classes.size() - options.table_limit);
      break;
    }
    std::string members;
    for (State m : c.members) {
      if (!members.empty()) members += ' ';
      members += std::to_string(m);
    }
    std::string row = fmt::format("  {:>8}  {:<8} {:<36}{}", c.representative, rules::to_string(c.state_class),
                                  members, action_labels(rules, c.actions));
    while (!row.empty() && row.back() == ' ') row.pop_back();
    out += row + "\n";
  }
  return out;
}

}  // namespace

std::string rules_summary_text(const RuleSet& rules, const Pattern* pattern, const RulesSummaryOptions& options) {
  const Layout& L = rules.layout();
  std::string out;
  out += fmt::format("layout     {} ({} links)\n", L.name(), L.size());
  out += fmt::format("actions    {} ({} moves)\n", rules.actions().name(), rules.actions().size());
  out += fmt::format("behaviour  {}\n", rules.imported() ? std::string("imported rule table")
                                                           : rules.behaviour().describe(L));
  if (rules.no_north())
    out += fmt::format("frame      no North: turns by {} (layout and actions closed under a quarter turn)\n",
                       core::turns_text({0, 1, 2, 3}));
  if (pattern) out += fmt::format("\npattern ({} robots)\n{}", pattern->size(), pattern->ascii());
  if (rules.no_north())
    out += fmt::format("\ndesired states S_des ({}: the pattern's {} and their quarter turns)\n", rules.desired().size(),
                       rules.north_desired().size());
  else
    out += fmt::format("\ndesired states S_des ({})\n", rules.desired().size());
  out += rules.desired().empty() ? std::string("  (none)\n\n") : pictures_side_by_side(L, rules.desired());
  const auto c = count_rules(rules);
  out += "state classes\n";
  out += fmt::format("  states in S                {:>10}\n", c.states);
  out += fmt::format("  desired                    {:>10}\n", c.desired);
  out += fmt::format("  blocked                    {:>10}\n", c.blocked);
  out += fmt::format("  active                     {:>10}\n", c.active);
  out += fmt::format("  simplicial                 {:>10}\n", c.simplicial);
  out += fmt::format("  active and simplicial      {:>10}\n", c.active_simplicial);
  out += fmt::format("  state-action pairs         {:>10}\n", c.state_action_pairs);
  out += fmt::format("\nstate-action table ({} states with an action)\n", c.active);
  out += fmt::format("  {:>8}  {:>3}  {}\n", "id", "nbr", "actions");
  std::size_t rows = 0;
  for (State s = 1; s <= L.full_mask(); ++s) {
    const auto mask = rules.actions_of(s);
    if (!mask) continue;
    if (rows++ == options.table_limit) {
      out += fmt::format("  ... {} more rows (raise --table-limit to see them)\n", c.active - options.table_limit);
      break;
    }
    std::string acts;
    for (ActionMask m = mask; m; m &= m - 1) acts += fmt::format(" {}", rules.actions().label(std::countr_zero(m)));
    out += fmt::format("  {:>8}  {:>3} {}\n", s, std::popcount(s), acts);
  }
  if (rules.no_north() && rules.tabulated()) out += rotation_classes_text(rules, options);
  return out;
}

nlohmann::json rules_summary_json(const RuleSet& rules, const Pattern* pattern, const RulesSummaryOptions& options) {
  using nlohmann::json;
  const Layout& L = rules.layout();
  json j = rules_config_json(rules);
  j["imported"] = rules.imported();
  if (pattern) j["pattern"] = pattern_json(*pattern);
  const auto c = count_rules(rules);
  j["counts"] = {{"states", c.states},       {"desired", c.desired},
                 {"blocked", c.blocked},     {"active", c.active},
                 {"simplicial", c.simplicial}, {"active_simplicial", c.active_simplicial},
                 {"state_action_pairs", c.state_action_pairs}};
  json table = json::array();
  json blocked = json::array();
  std::size_t rows = 0;
  bool truncated = false;
  for (State s = 1; s <= L.full_mask(); ++s) {
    const auto mask = rules.actions_of(s);
    if (!mask) {
      if (!rules.is_desired(s) && blocked.size() < options.table_limit) blocked.push_back(s);
      continue;
    }
    if (rows++ >= options.table_limit) {
      truncated = true;
      continue;
    }
    table.push_back({{"id", s}, {"actions", action_list_json(rules.actions(), mask)}});
  }
  j["blocked"] = blocked;
  j["state_actions"] = table;
  if (rules.no_north() && rules.tabulated()) {
    json classes = json::array();
    for (const auto& c : rules::rotation_classes(rules))
      classes.push_back({{"representative", c.representative},
                         {"members", c.members},
                         {"class", rules::to_string(c.state_class)},
                         {"actions", action_list_json(rules.actions(), c.actions)}});
    j["rotation_classes"] = classes;
    j["turns_degrees"] = {0, 90, 180, 270};
  }
  j["table_truncated"] = truncated || c.blocked > blocked.size();
  return j;
}

}  // namespace swarmform::report
