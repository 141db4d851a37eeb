#pragma once
// The sections of a report page, each drawn from the JSON parts of a ReportInput.
// Every section returns "" when its part does not apply (e.g. no run directory) and a plain
// "not available" note when its producer is missing.
#include <optional>
#include <string>
#include <vector>

#include "core/layout.hpp"
#include "report/report_input.hpp"

namespace swarmform::report {

std::string pattern_section(const ReportInput& input);     // the pattern and S_des drawn
std::string rules_section(const ReportInput& input);       // counts, behaviour, blocked states, table
std::string proof_section(const ReportInput& input);       // the proof table with each witness drawn
std::string uniqueness_section(const ReportInput& input);  // the outcome and counter-examples drawn
std::string run_section(const ReportInput& input);         // a grid/sim run directory
std::string story_section(const ReportInput& input);       // every preset side by side: proof, unique, global, times
std::string paper_section(const ReportInput& input);       // the paper's reported results against this report's
std::string comparison_section(const ReportInput& input);  // every preset's distributions on one figure
std::string global_section(const ReportInput& input);      // the global analysis of every preset
std::string graphs_section(const ReportInput& input);      // local state graphs: around a state, witnesses
std::string presets_section(const ReportInput& input);
std::string policy_section(const ReportInput& input);      // report --policy: what the policy changes, exact moves     // proof and uniqueness of the other presets, collapsed
// The numbers the comparison figures draw (bins and probabilities per series), for the data block.
nlohmann::json comparison_json(const ReportInput& input);

// Shared by the sections: the sensor layout the parts were made with (rules, else proof or
// uniqueness "layout" field); nullopt when none names one.
std::optional<core::Layout> report_layout(const ReportInput& input);
// The plain note a section shows when its producer is missing.
std::string unavailable_note(const ReportPart& part, const std::string& what);
// A person's label for a JSON key ("master_seed" -> "master seed", "sim.rho_sensor" ->
// "sensing range rho_sensor (m)"; unknown keys with spaces and " › " for nesting).
std::string human_label(const std::string& key);
// A table of the primitive fields (rows labelled by human_label, the key as tooltip and
// data-key) of a JSON object (nested objects flattened as a.b).
std::string fields_table(const nlohmann::json& object, const std::vector<std::string>& skip = {});

}  // namespace swarmform::report
