#include <algorithm>
#include <map>

#include "core/core_json.hpp"
#include "report/html_page.hpp"
#include "report/json_figures.hpp"
#include "report/report_sections.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"

namespace swarmform::report {

using support::InputError;
using support::html_escape;
using core::Layout;
using core::layout_from_json;

using nlohmann::json;

std::optional<Layout> report_layout(const ReportInput& input) {
  for (const ReportPart* part : {&input.rules, &input.proof, &input.unique}) {
    if (!part->available() || !part->data.is_object()) continue;
    // The layout itself, or inside the rules configuration (rules_config_json).
    for (const json* holder : {&part->data, part->data.contains("rules") ? &part->data["rules"] : nullptr}) {
      if (!holder || !holder->is_object() || !holder->contains("layout")) continue;
      try {
        return layout_from_json((*holder)["layout"], "report");
      } catch (const InputError&) {
      }
    }
  }
  return std::nullopt;
}

std::string unavailable_note(const ReportPart& part, const std::string& what) {
  return "<p class=\"unavailable\" data-unavailable=\"" + html_escape(what) + "\">" +
         html_escape(part.unavailable.empty() ? what + " not available" : part.unavailable) + "</p>\n";
}

namespace {

void flatten(const std::string& prefix, const json& j, std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) flatten(prefix.empty() ? k : prefix + "." + k, v, out);
  } else if (j.is_array() && std::all_of(j.begin(), j.end(), [](const json& v) { return v.is_primitive(); })) {
    std::string s;
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) s += ' ';
      s += json_scalar_text(j[i]);
    }
    out.emplace_back(prefix, s.size() > 400 ? s.substr(0, 400) + " …" : s);
  } else if (j.is_array()) {
    const std::string s = j.dump();
    out.emplace_back(prefix, s.size() > 400 ? s.substr(0, 400) + " …" : s);
  } else {
    out.emplace_back(prefix, json_scalar_text(j));
  }
}

}  // namespace

std::string human_label(const std::string& key) {
  // Known keys of manifests, configurations and summaries; others are made readable.
  static const std::map<std::string, std::string> labels = {
      {"tool", "tool"},
      {"version", "version"},
      {"command", "command"},
      {"command_line", "command line"},
      {"master_seed", "master seed"},
      {"seed_rule", "seed of trial i"},
      {"trials", "trials"},
      {"threads", "threads"},
      {"host", "host"},
      {"start_time", "started"},
      {"end_time", "finished"},
      {"max_steps", "step cap"},
      {"full_checks", "check the whole swarm after every move"},
      {"pattern_source", "pattern file"},
      {"pattern.source", "pattern file"},
      {"step_rule", "step rule"},
      {"rng", "random numbers"},
      {"trace", "traces written"},
      {"rules.behaviour.label", "behaviour"},
      {"rules.behaviour.description", "behaviour (rules in force)"},
      {"rules.layout.name", "sensor layout"},
      {"rules.actions.name", "action space"},
      {"rules.desired", "desired states"},
      {"rules.variant", "behaviour preset"},
      {"rule_options.variant", "behaviour preset"},
      {"sim.rho_sensor", "sensing range rho_sensor (m)"},
      {"sim.rho_des", "desired distance rho_des (m)"},
      {"sim.rho_safe", "safety distance rho_safe (m)"},
      {"sim.t_adj1", "alignment before an action t_adj1 (s)"},
      {"sim.t_adj2", "alignment after an action t_adj2 (s)"},
      {"sim.k_r", "repulsion gain k_r"},
      {"sim.k_a", "attraction gain k_a"},
      {"sim.k_v", "velocity tracking gain k_v (1/s)"},
      {"sim.v_action", "action speed v_action (m/s)"},
      {"sim.v_b", "bearing gain v_b (m/s)"},
      {"sim.v_max", "command bound v_max (m/s)"},
      {"sim.variant", "behaviour preset"},
      {"sim.profile", "model profile"},
      {"sim.time_limit", "time limit (s)"},
      {"sim.dt", "check interval dt (s)"},
      {"sim.t_settle", "formed must hold for t_settle (s)"},
      {"sim.frame_interval", "trace frame interval (s)"},
      {"sim.controller_rate_hz", "controller rate (Hz)"},
      {"sim.collision_radius", "collision radius (m)"},
      {"init.kind", "start"},
      {"init.rule", "start rule"},
  };
  if (const auto it = labels.find(key); it != labels.end()) return it->second;
  std::string out;
  for (char c : key) out += c == '_' ? ' ' : c == '.' ? '>' : c;
  std::string spaced;
  for (char c : out) spaced += c == '>' ? std::string(" › ") : std::string(1, c);
  return spaced;
}

std::string fields_table(const json& object, const std::vector<std::string>& skip) {
  std::vector<std::pair<std::string, std::string>> rows;
  if (object.is_object())
    for (auto& [k, v] : object.items())
      if (std::find(skip.begin(), skip.end(), k) == skip.end()) flatten(k, v, rows);
  if (rows.empty()) return {};
  std::string out = "<table class=\"fields\">\n";
  for (auto& [k, v] : rows)
    out += "<tr data-key=\"" + html_escape(k) + "\"><th title=\"" + html_escape(k) + "\">" + html_escape(human_label(k)) +
           "</th><td>" + html_escape(v) + "</td></tr>\n";
  return out + "</table>\n";
}

}  // namespace swarmform::report
