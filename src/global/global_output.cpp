#include "global/global_output.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "core/pattern_symmetry.hpp"
#include "rules/rules_json.hpp"

namespace swarmform::global {

using core::Pattern;
using core::pattern_json;
using rules::RuleSet;
using rules::rules_config_json;

namespace {

std::string draw(const ArrangementSpace& space, std::uint32_t node) { return Pattern(space.cells(node)).ascii(); }

// " (the desired pattern rotated 180 degrees)" when the node is a turned or mirrored copy.
std::string relation_note(const ArrangementSpace& space, std::uint32_t node, const Pattern& pattern) {
  const auto rel = core::symmetry_relation(Pattern(space.cells(node)), pattern);
  return rel ? " (" + *rel + ")" : std::string();
}

// An arrangement as pattern_json, with "relation" when it is the desired pattern turned or
// mirrored.
nlohmann::json arrangement_json(const ArrangementSpace& space, std::uint32_t node, const Pattern& pattern) {
  const Pattern p(space.cells(node));
  nlohmann::json j = pattern_json(p);
  if (const auto rel = core::symmetry_relation(p, pattern)) j["relation"] = *rel;
  return j;
}

std::string indent(const std::string& text, const std::string& pad) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out += pad + line + "\n";
  return out;
}

std::string number(double v) { return std::isinf(v) ? std::string("infinite") : fmt::format("{:.6f}", v); }
nlohmann::json number_json(double v) { return std::isinf(v) ? nlohmann::json("infinite") : nlohmann::json(v); }

std::string mib(std::size_t bytes) { return fmt::format("{:.1f} MiB", bytes / 1048576.0); }

// The node index's and G_P's bytes per node (arrangement or class).
double bytes_per_arrangement(const ArrangementSpace& space, const PatternGraph& g) {
  return static_cast<double>(space.memory_bytes() + g.memory_bytes()) /
         static_cast<double>(std::max<std::size_t>(1, space.size()));
}

}  // namespace

std::string global_report_text(const GlobalResult& r, const RuleSet& rules, const Pattern& pattern,
                               const GlobalOptions& options) {
  const auto& g = *r.graph;
  const auto& space = *r.space;
  std::string out;
  out += fmt::format("behaviour  {}\n", rules.behaviour().describe(rules.layout()));
  out += fmt::format("pattern    {} robots, layout {}, actions {}\n{}", pattern.size(), rules.layout().name(),
                     rules.actions().name(), indent(pattern.ascii(), "  "));
  if (space.up_to_turns()) {
    std::uint64_t fixed = 0;
    for (std::size_t x = 0; x < space.size(); ++x) fixed += static_cast<std::uint64_t>(space.orbit_size(x));
    out += fmt::format("G_P        {} nodes (connected arrangements up to rotation and translation, no North; {} up "
                       "to translation), {} edges\n",
                       g.node_count(), fixed, g.edge_count());
  } else {
    out += fmt::format("G_P        {} nodes (connected arrangements up to translation), {} edges\n", g.node_count(),
                       g.edge_count());
  }
  out += fmt::format("memory     node keys + hash index {}, edges (out + in) {}: {:.0f} bytes per arrangement\n",
                     mib(space.memory_bytes()), mib(g.memory_bytes()), bytes_per_arrangement(space, g));
  out += fmt::format("time       enumerate {:.2f} s, build G_P {:.2f} s, reachability {:.2f} s{}\n", r.timings.enumerate,
                     r.timings.build, r.timings.reachability,
                     r.steps ? fmt::format(", growth-process start distribution {:.2f} s", r.timings.growth) : "");
  if (r.all_edges_safe()) {
    out += fmt::format("edges      every edge is safe (target empty, swarm connected after the move): {} moves "
                       "checked{}\n",
                       g.checked_moves(),
                       g.rechecked_moves() ? fmt::format(", {} again by BFS (debug build)", g.rechecked_moves()) : "");
  } else {
    out += fmt::format("edges      FAIL: {} unsafe edges (a bug in Q_safe)\n", g.violation_count());
    for (const auto& v : g.violations())
      out += fmt::format("  node {} robot {} action {}: {}\n{}", v.node, v.mover, rules.actions().label(v.action),
                         v.reason, indent(draw(space, v.node), "    "));
  }
  out += fmt::format("static     {} arrangements with no active robot: {}\n", r.reach.static_nodes.size(),
                     r.pattern_only_static() ? "only the desired pattern"
                                             : fmt::format("the desired pattern and {} others",
                                                           r.reach.static_nodes.size() - 1));
  std::size_t shown = 0;
  for (auto x : r.reach.static_nodes) {
    if (x == r.reach.pattern_node) continue;
    if (shown++ == options.show) {
      out += "  ...\n";
      break;
    }
    out += indent(draw(space, x), "  ");
    if (const auto note = relation_note(space, x, pattern); !note.empty()) out += "  " + note.substr(1) + "\n";
    out += "\n";
  }
  if (r.all_reach()) {
    out += fmt::format("reach      every arrangement can reach the desired pattern (longest shortest path: {} moves)\n",
                       r.reach.max_distance);
  } else {
    std::uint64_t deadlocks = 0, livelocks = 0, livelock_nodes = 0;
    for (const auto& c : r.reach.bottom_classes) {
      if (c.deadlock()) {
        ++deadlocks;
      } else {
        ++livelocks;
        livelock_nodes += c.size;
      }
    }
    out += fmt::format("reach      FAIL: {} of {} arrangements cannot reach the desired pattern; {} (those included) "
                       "can reach one of them\n",
                       r.reach.unreachable, g.node_count(), r.reach.may_fail);
    out += fmt::format("           they end in {} deadlocks (no active robot) and {} livelock classes ({} nodes)\n",
                       deadlocks, livelocks, livelock_nodes);
    const BottomClass* example = nullptr;
    for (const auto& c : r.reach.bottom_classes)
      if (!c.deadlock() && (!example || c.size > example->size)) example = &c;
    if (example)
      out += fmt::format("  largest livelock class: {} arrangements, {} moves among them, e.g.{}\n{}", example->size,
                         example->edges, relation_note(space, example->representative, pattern),
                         indent(draw(space, example->representative), "    "));
    for (const auto& c : r.reach.bottom_classes)
      if (c.deadlock()) {
        out += fmt::format("  a deadlock{}:\n{}", relation_note(space, c.representative, pattern),
                           indent(draw(space, c.representative), "    "));
        break;
      }
  }
  if (r.steps) {
    const auto& s = *r.steps;
    out += fmt::format("chain      {} ({} states), {} transient, {} with infinite expected time ({} with no path to "
                       "the pattern at all)\n",
                       s.no_repeat ? "arrangement x last mover (no-repeat rule)" : "arrangement", s.chain_states,
                       s.transient_states, s.infinite_states, s.unreaching_states);
    if (s.symmetries.size() > 1) {
      std::string names;
      for (std::size_t k = 1; k < s.symmetries.size(); ++k)
        names += (k == 1 ? "" : k + 1 == s.symmetries.size() ? " and " : ", ") + s.symmetries[k];
      out += fmt::format("symmetry   the chain is unchanged {}: {} unknowns, one per orbit (group of order {})\n", names,
                         s.solved_states, s.symmetries.size());
    }
    out += fmt::format("solve      BiCGSTAB, symmetric {} split preconditioner: {} iterations, relative residual {:.2e}{}, "
                       "{:.2f} s, {}\n",
                       s.relaxation == 1 ? std::string("Gauss-Seidel") : fmt::format("SOR (omega {:g})", s.relaxation),
                       s.iterations, s.residual, s.converged ? "" : " (NOT CONVERGED)", s.seconds,
                       mib(s.memory_bytes));
    if (r.start_node)
      out += fmt::format("start      {}: expected steps {}\n", options.start_source,
                         number(s.from_start(g, *r.start_node)));
    if (r.line_node)
      out += fmt::format("line       from a straight West-East line of {} robots: expected steps {}\n", pattern.size(),
                         number(s.from_start(g, *r.line_node)));
    auto line = [&](const char* what, const GlobalResult::Average& a) {
      out += fmt::format("mean       {}: {}", what, number(a.mean));
      if (a.infinite_starts)
        out += fmt::format(" ({} of {} starts, weight {:.6g}, may never form it{})", a.infinite_starts, a.starts,
                           a.infinite_weight,
                           a.infinite_starts < a.starts ? "; over the others " + number(a.finite_mean) : "");
      out += "\n";
    };
    if (space.up_to_turns()) {
      line("uniform over the arrangements other than the pattern's turns", *r.uniform);
      line("growth-process start (method §8, exact, redrawn if it is the pattern in any turn)", *r.growth);
    } else {
      line("uniform over the arrangements other than the pattern", *r.uniform);
      line("growth-process start (method §8, exact, redrawn if it is the pattern)", *r.growth);
    }
  }
  return out;
}

nlohmann::json global_report_json(const GlobalResult& r, const RuleSet& rules, const Pattern& pattern,
                                  const GlobalOptions& options) {
  using nlohmann::json;
  const auto& g = *r.graph;
  const auto& space = *r.space;
  json j = rules_config_json(rules);
  j["pattern"] = pattern_json(pattern);
  j["nodes"] = g.node_count();
  j["up_to_turns"] = space.up_to_turns();
  if (space.up_to_turns()) {
    std::uint64_t fixed = 0;
    for (std::size_t x = 0; x < space.size(); ++x) fixed += static_cast<std::uint64_t>(space.orbit_size(x));
    j["arrangements_up_to_translation"] = fixed;
  }
  j["edges"] = g.edge_count();
  j["memory_bytes"] = {{"index", space.memory_bytes()},
                       {"graph", g.memory_bytes()},
                       {"per_arrangement", bytes_per_arrangement(space, g)}};
  j["seconds"] = {{"enumerate", r.timings.enumerate}, {"build", r.timings.build},
                  {"reachability", r.timings.reachability}};
  if (r.steps) j["seconds"]["growth"] = r.timings.growth;
  json violations = json::array();
  for (const auto& v : g.violations())
    violations.push_back({{"node", v.node}, {"robot", v.mover}, {"action", v.action}, {"reason", v.reason},
                          {"arrangement", pattern_json(Pattern(space.cells(v.node)))}});
  j["unsafe_edges"] = {{"count", g.violation_count()}, {"examples", violations}};
  j["checked_moves"] = {{"checked", g.checked_moves()}, {"rechecked_by_bfs", g.rechecked_moves()}};
  json statics = json::array();
  for (auto x : r.reach.static_nodes)
    if (x != r.reach.pattern_node && statics.size() < options.show) statics.push_back(arrangement_json(space, x, pattern));
  j["static"] = {{"count", r.reach.static_nodes.size()}, {"only_desired", r.pattern_only_static()},
                 {"others", statics}};
  json classes = json::array();
  for (const auto& c : r.reach.bottom_classes)
    if (classes.size() < options.show) {
      json members = json::array();
      for (auto x : c.sample) members.push_back(arrangement_json(space, x, pattern));
      classes.push_back({{"kind", c.deadlock() ? "deadlock" : "livelock"}, {"size", c.size}, {"edges", c.edges},
                         {"example", arrangement_json(space, c.representative, pattern)},
                         {"members", members}});
    }
  std::uint64_t deadlocks = 0;
  for (const auto& c : r.reach.bottom_classes) deadlocks += c.deadlock();
  j["reachability"] = {{"all_reach", r.all_reach()},
                       {"reaching", r.reach.reaching},
                       {"unreachable", r.reach.unreachable},
                       {"may_fail", r.reach.may_fail},
                       {"max_distance", r.reach.max_distance},
                       {"deadlocks", deadlocks},
                       {"livelock_classes", r.reach.bottom_classes.size() - deadlocks},
                       {"bottom_classes", classes}};
  // The desired pattern turned or mirrored: whether the swarm gets from there to the pattern.
  json images = json::array();
  for (const auto& im : r.images) {
    json i = {{"relation", im.relation},
              {"arrangement", pattern_json(Pattern(space.cells(im.node)))},
              {"static", g.active_robots(im.node) == 0},
              {"reaches", r.reach.distance[im.node] != Reachability::kUnreachable}};
    i["distance"] = r.reach.distance[im.node] == Reachability::kUnreachable ? json(nullptr) : json(r.reach.distance[im.node]);
    const std::uint32_t cls = r.reach.bottom_class.empty() ? 0 : r.reach.bottom_class[im.node];
    i["bottom_class"] = cls ? json(cls - 1) : json(nullptr);
    if (r.steps) i["expected_steps"] = number_json(r.steps->from_start(g, im.node));
    images.push_back(i);
  }
  j["pattern_images"] = images;
  if (r.steps) {
    const auto& s = *r.steps;
    auto avg = [](const GlobalResult::Average& a) {
      return json{{"mean", number_json(a.mean)}, {"finite_mean", a.finite_mean}, {"starts", a.starts},
                  {"infinite_starts", a.infinite_starts}, {"infinite_weight", a.infinite_weight}};
    };
    j["expected_steps"] = {{"chain", s.no_repeat ? "arrangement x last mover" : "arrangement"},
                           {"chain_states", s.chain_states},
                           {"transient_states", s.transient_states},
                           {"infinite_states", s.infinite_states},
                           {"unreaching_states", s.unreaching_states},
                           {"symmetries", s.symmetries},
                           {"solved_states", s.solved_states},
                           {"iterations", s.iterations},
                           {"relaxation", s.relaxation},
                           {"relative_residual", s.residual},
                           {"converged", s.converged},
                           {"seconds", s.seconds},
                           {"memory_bytes", s.memory_bytes},
                           {"uniform", avg(*r.uniform)},
                           {"growth", avg(*r.growth)}};
    if (r.start_node)
      j["expected_steps"]["start"] = {{"file", options.start_source},
                                      {"steps", number_json(s.from_start(g, *r.start_node))}};
    if (r.line_node)
      j["expected_steps"]["line"] = {{"arrangement", pattern_json(Pattern(space.cells(*r.line_node)))["ascii"]},
                                     {"steps", number_json(s.from_start(g, *r.line_node))}};
  }
  return j;
}

}  // namespace swarmform::global
