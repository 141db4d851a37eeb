#include "sim/runner/trace_writer.hpp"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"

namespace swarmform::sim {

using support::InputError;
using core::Cell;
using core::Pattern;
using core::cells_json;
using rules::RuleSet;
using rules::behaviour_json;

GridTraceWriter::GridTraceWriter(const std::string& path, std::size_t trial, std::uint64_t seed, const RuleSet& rules,
                                 const Pattern& desired, const std::vector<Cell>& start,
                                 const std::vector<int>& headings)
    : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw InputError(fmt::format("{}: cannot write trace ({})", path, std::strerror(errno)));
  nlohmann::json header = {{"kind", "grid"},
                                 {"version", 1},
                                 {"trial", trial},
                                 {"seed", seed},
                                 {"pattern", cells_json(desired.cells())},
                                 {"layout", rules.layout().name()},
                                 {"behaviour", behaviour_json(rules.behaviour(), rules.layout())},
                                 {"desired", rules.desired()},
                                 {"start", cells_json(start)}};
  if (!headings.empty()) header["headings"] = headings;
  const std::string line = header.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), file_);
}

GridTraceWriter::~GridTraceWriter() {
  if (file_) std::fclose(file_);
}

void GridTraceWriter::move(std::uint64_t step, const TraceMove& m) {
  fmt::print(file_, "{{\"step\":{},\"robot\":{},\"from\":[{},{}],\"to\":[{},{}],\"action\":{}}}\n", step, m.robot,
             m.from.x, m.from.y, m.to.x, m.to.y, m.action);
}

void GridTraceWriter::end(const std::string& outcome, std::uint64_t steps, const std::vector<Cell>& final_cells) {
  const nlohmann::json e = {{"end", outcome}, {"steps", steps}, {"final", cells_json(final_cells)}};
  const std::string line = e.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), file_);
  if (std::fflush(file_) != 0) throw InputError(fmt::format("{}: cannot write trace ({})", path_, std::strerror(errno)));
}

}  // namespace swarmform::sim
