// The pattern drawn and its desired states S_des as neighbourhood pictures.
#include <fmt/format.h>

#include "core/core_json.hpp"
#include "report/html_page.hpp"
#include "report/report_sections.hpp"
#include "report/svg_cells.hpp"

namespace swarmform::report {

using support::html_escape;
using core::Cell;
using core::State;
using core::cells_from_json;

using nlohmann::json;

std::string pattern_section(const ReportInput& input) {
  const json* pattern = nullptr;
  if (input.rules.available() && input.rules.data.contains("pattern")) pattern = &input.rules.data["pattern"];
  if (!pattern) return {};
  std::string out = "<section id=\"pattern\">\n<h2>Pattern</h2>\n";
  const auto cells = cells_from_json(pattern->value("cells", json::array())).value_or(std::vector<Cell>{});
  out += fmt::format("<p>{} robots, {} × {} cells{}.</p>\n", cells.size(), pattern->value("width", 0),
                     pattern->value("height", 0),
                     input.rules.data.contains("pattern_file")
                         ? ", from <code>" + html_escape(input.rules.data["pattern_file"].get<std::string>()) + "</code>"
                         : std::string());
  CellFigureOptions co;
  co.title = "desired pattern";
  co.cell_px = cells.size() > 60 ? 14 : 28;
  out += "<div class=\"figure\" id=\"pattern-figure\">" + cells_svg(cells, co) + "</div>\n";

  out += "<h3>Desired states S<sub>des</sub></h3>\n";
  const auto layout = report_layout(input);
  const json desired = input.rules.data.value("desired", json::array());
  out += fmt::format("<p>{} distinct local states (state id = occupied links as bits, l1 the most significant).</p>\n",
                     desired.size());
  out += "<div class=\"figures\" id=\"desired-states\">\n";
  for (const auto& id : desired) {
    const State s = id.get<State>();
    if (layout)
      out += "<div class=\"figure\">" + state_svg(*layout, s) + "</div>\n";
    else
      out += fmt::format("<div class=\"figure\">{}</div>\n", s);
  }
  out += "</div>\n</section>\n";
  return out;
}

}  // namespace swarmform::report
