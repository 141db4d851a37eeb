#include "sim/continuous/sim_trial.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/action_space.hpp"
#include "core/layout.hpp"
#include "core/rotation.hpp"
#include "rules/rule_spec.hpp"
#include "sim/runner/headings.hpp"
#include "support/input_error.hpp"
#include "support/seeds.hpp"
#include "support/text_file.hpp"

namespace swarmform::sim::continuous {

using support::InputError;
using support::splitmix64;
using core::ActionSpace;
using core::Cell;
using core::Layout;
using core::Pattern;
using rules::Behaviour;
using rules::RuleSet;

std::shared_ptr<const RuleSet> sim_rules(const Pattern& pattern, const SimConfig& config) {
  if (config.exempt == "auto")
    throw support::InputError("sim: \"exempt\": \"auto\" must be resolved first (unique::auto_exempt)");
  // The same rules a batch builds from its manifest (sim_batch_rules), from the config alone.
  rules::RuleSpec spec;
  spec.variant = config.variant;
  spec.exempt = config.exempt;
  return std::make_shared<const RuleSet>(spec.build_rules(pattern));
}



namespace {

std::string points_json(const std::vector<Vec2>& points) {
  std::string s = "[";
  for (std::size_t i = 0; i < points.size(); ++i)
    s += fmt::format("{}[{:.4f},{:.4f}]", i ? "," : "", points[i].x, points[i].y);
  return s + "]";
}

}  // namespace

nlohmann::json separation_json(const SeparationRecord& r) {
  // The length history every 0.1 s (and its last sample, the break), to keep files small.
  nlohmann::json history = nlohmann::json::array();
  double next = -1e300;
  for (std::size_t k = 0; k < r.history_time.size(); ++k) {
    const bool last = k + 1 == r.history_time.size();
    if (r.history_time[k] < next - 1e-9 && !last) continue;
    history.push_back({std::round(r.history_time[k] * 1000) / 1000, std::round(r.history_length[k] * 10000) / 10000});
    next = r.history_time[k] + 0.1;
  }
  return {{"time_s", r.time},
          {"link", {r.robot_a, r.robot_b}},
          {"length_history", history},
          {"acting_at_break", r.acting_at_break},
          {"acted_in_window", r.acted_in_window},
          {"part_of_first", r.part_of_a}};
}

SimTrialReport run_sim_trial(const SimTrialSetup& setup, std::size_t index, std::uint64_t seed) {
  SimTrialReport report;
  Rng placement_rng(splitmix64(seed ^ 0x706c6163656d656eULL));
  // A start in which every robot already senses a desired state is drawn again (as docs/method.md §8
  // redraws a start that is already the pattern).
  const Sensor sensor(setup.config.rho_sensor);
  auto already_formed = [&](const std::vector<Vec2>& positions) {
    World w(positions, setup.config.k_v, setup.config.v_max, setup.config.rho_sensor);
    for (std::size_t i = 0; i < positions.size(); ++i)
      if (!setup.rules->is_desired(sensor.state_of(w, i, 0))) return false;
    return true;
  };
  Placement placement = place_robots(setup.config, setup.pattern.size(), placement_rng, already_formed);
  report.placement_draws = placement.draws;
  report.start = placement.positions;
  Simulation sim(setup.config, setup.rules, placement.positions, splitmix64(seed), setup.policy);
  sim.set_pattern(setup.pattern);
  // Without North every robot has its own fixed heading, drawn from the trial seed.
  if (setup.rules->no_north()) sim.set_headings(robot_headings(setup.pattern.size(), seed));

  std::ofstream trace;
  if (setup.trace_dir) {
    const auto path = *setup.trace_dir / fmt::format("trial-{}.jsonl", index);
    trace.open(path, std::ios::binary | std::ios::trunc);
    if (!trace) throw InputError(fmt::format("{}: cannot write the trace", path.string()));
    nlohmann::json pattern = nlohmann::json::array();
    for (auto c : setup.pattern.cells()) pattern.push_back({c.x, c.y});
    nlohmann::json header = {{"kind", "continuous"},
                             {"version", 1},
                             {"trial", index},
                             {"seed", seed},
                             {"robots", setup.pattern.size()},
                             {"pattern", pattern},
                             {"frame_interval_s", setup.config.frame_interval},
                             {"config", setup.config.to_json()}};
    if (!sim.headings().empty()) header["headings"] = sim.headings();
    trace << header.dump() << '\n';
    sim.set_frame_sink([&trace](const SimFrame& f) {
      std::string line = fmt::format("{{\"t\":{:.3f},\"pos\":[", f.time);
      for (std::size_t i = 0; i < f.positions.size(); ++i)
        line += fmt::format("{}[{:.4f},{:.4f}]", i ? "," : "", f.positions[i].x, f.positions[i].y);
      line += "],\"acting\":[";
      for (std::size_t i = 0; i < f.acting.size(); ++i) line += fmt::format("{}{}", i ? "," : "", int(f.acting[i]));
      line += "],\"state\":[";
      for (std::size_t i = 0; i < f.states.size(); ++i) line += fmt::format("{}{}", i ? "," : "", f.states[i]);
      line += "]}\n";
      trace << line;
    });
  }
  sim.run();
  report.stats = sim.stats();
  for (std::size_t i = 0; i < sim.world().size(); ++i) {
    report.final_positions.push_back(sim.world().position_at(i, sim.time()));
    report.acting_at_end += sim.world().acting(i) ? 1 : 0;
  }
  report.final_is_pattern = positions_form_pattern(report.final_positions, setup.config.rho_des, setup.pattern);
  report.final_link_error = largest_link_error(report.final_positions, setup.config.rho_des, setup.pattern);
  if (setup.rules->no_north())  // formed in any rotation
    for (const auto& p : core::distinct_turns(setup.pattern))
      if (!report.final_is_pattern && positions_form_pattern(report.final_positions, setup.config.rho_des, p)) {
        report.final_is_pattern = true;
        report.final_link_error = largest_link_error(report.final_positions, setup.config.rho_des, p);
      }
  if (trace.is_open()) {
    nlohmann::json end = {{"end", to_string(report.stats.outcome)},
                          {"time_s", report.stats.end_time},
                          {"formed_time_s", report.stats.outcome == SimOutcome::formed ? nlohmann::json(report.stats.formed_time)
                                                                                       : nlohmann::json(nullptr)},
                          {"start", nlohmann::json::parse(points_json(report.start))},
                          {"final", nlohmann::json::parse(points_json(report.final_positions))}};
    if (report.stats.separation) end["separation"] = separation_json(*report.stats.separation);
    trace << end.dump() << '\n';
    // A trace cut short by a full disk must not stand beside a row that says the trial ran.
    trace.close();
    if (!trace)
      throw InputError(fmt::format("{}: cannot write the trace", (*setup.trace_dir / fmt::format("trial-{}.jsonl", index)).string()));
  }
  if (setup.forensics_dir && report.stats.separation) {
    nlohmann::json record = separation_json(*report.stats.separation);
    record["trial"] = index;
    record["seed"] = seed;
    support::write_text_file(*setup.forensics_dir / fmt::format("trial-{}.json", index), record.dump() + "\n");
  }
  return report;
}

const std::vector<std::string>& sim_trial_columns() {
  static const std::vector<std::string> columns{"end_time_s",         "actions_started",     "actions_completed",
                                                "actions_interrupted", "actions_concurrent", "min_distance_m",
                                                "final_is_pattern",    "placement_draws",    "acting_at_end",
                                                "formed_states_s",    "link_error_m",       "broken_link",
                                                "acting_at_break",    "acted_before_break"};
  return columns;
}

TrialResult to_trial_result(const SimTrialReport& r) {
  TrialResult t;
  t.outcome = to_string(r.stats.outcome);
  // The measure: the time to form for formed trials, the end time otherwise.
  const double m = r.stats.outcome == SimOutcome::formed ? r.stats.formed_time : r.stats.end_time;
  t.measure = std::round(m * 1e6) / 1e6;  // world steps are multiples of dt: drop float dust
  t.fields = {fmt::format("{:.2f}", r.stats.end_time),
              std::to_string(r.stats.actions_started),
              std::to_string(r.stats.actions_completed),
              std::to_string(r.stats.actions_interrupted),
              std::to_string(r.stats.actions_concurrent),
              fmt::format("{:.4f}", r.stats.min_distance),
              r.final_is_pattern ? "1" : "0",
              std::to_string(r.placement_draws),
              std::to_string(r.acting_at_end),
              r.stats.states_formed_time < 0 ? std::string() : fmt::format("{:.2f}", r.stats.states_formed_time),
              r.final_link_error < 0 ? std::string() : fmt::format("{:.4f}", r.final_link_error)};
  auto ids = [](const std::vector<std::uint32_t>& v) {
    std::string out;
    for (auto x : v) {
      if (!out.empty()) out += ' ';
      out += std::to_string(x);
    }
    return out;
  };
  if (r.stats.separation) {
    const auto& sep = *r.stats.separation;
    t.fields.push_back(fmt::format("{}-{}", sep.robot_a, sep.robot_b));
    t.fields.push_back(ids(sep.acting_at_break));
    t.fields.push_back(ids(sep.acted_in_window));
  } else {
    t.fields.insert(t.fields.end(), {"", "", ""});
  }
  return t;
}

}  // namespace swarmform::sim::continuous
