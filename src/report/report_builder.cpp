#include "report/report_builder.hpp"

#include <fmt/format.h>

#include "report/rules_summary.hpp"
#include "report/run_directory.hpp"

namespace swarmform {

ReportInput pattern_report_input(const RuleSet& rules, const Pattern& pattern, const PatternReportOptions& options) {
  ReportInput in;
  in.title = fmt::format("swarmform report: {}", options.pattern_file.empty() ? std::string("pattern") : options.pattern_file);
  in.source = fmt::format("{} robots, layout {}, behaviour {}", pattern.size(), rules.layout().name(),
                          rules.behaviour().label());
  RulesSummaryOptions ro;
  ro.table_limit = options.table_limit;
  in.rules.data = rules_summary_json(rules, &pattern, ro);
  if (!options.pattern_file.empty()) in.rules.data["pattern_file"] = options.pattern_file;
  in.proof.unavailable = "proof checker not available in this build";
  in.unique.unavailable = "uniqueness search not available in this build";
  return in;
}

ReportInput run_report_input(const std::filesystem::path& dir) {
  ReportInput in;
  in.runs.push_back(read_run_directory(dir));
  const auto& m = in.runs.back()["manifest"];
  in.title = fmt::format("swarmform report: {} run", m.value("command", std::string("?")));
  in.source = dir.string();
  return in;
}

}  // namespace swarmform
