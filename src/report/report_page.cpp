#include "report/report_page.hpp"

#include <fmt/format.h>

#include "paper/paper_claims.hpp"
#include "report/html_page.hpp"
#include "report/report_sections.hpp"
#include "report/study.hpp"

namespace swarmform::report {

using support::html_escape;

using nlohmann::json;

namespace {

// The figures are on the page already; the data block keeps their graphs (nodes, edges).
json without_svg(json graphs) {
  if (!graphs.is_object()) return graphs;
  for (const char* list : {"around", "witnesses"})
    if (graphs.contains(list))
      for (auto& item : graphs[list]) item.erase("svg");
  return graphs;
}

json part_json(const ReportPart& p) {
  if (p.available()) return p.data;
  return {{"unavailable", p.unavailable}};
}

// A tiny hook for tests and readers: window.report lists the sections and the data.
constexpr const char* kReportScript = R"js(
(function () {
  var data = JSON.parse(document.getElementById('swarmform-data').textContent);
  var sections = Array.prototype.map.call(document.querySelectorAll('section[id]'), function (s) { return s.id; });
  window.report = { data: data, sections: sections };
  // The state-graph figures: one shown at a time, chosen from a menu.
  Array.prototype.forEach.call(document.querySelectorAll('select.graph-state'), function (sel) {
    var box = document.getElementById(sel.getAttribute('data-target'));
    sel.addEventListener('change', function () {
      Array.prototype.forEach.call(box.children, function (f) { f.hidden = f.getAttribute('data-state') !== sel.value; });
    });
  });
  document.body.setAttribute('data-ready', '1');
})();
)js";

// A section whose JSON has an unexpected shape says so instead of failing the whole page.
std::string guarded(std::string (*section)(const ReportInput&), const ReportInput& input, const char* name) {
  try {
    return section(input);
  } catch (const std::exception& e) {
    return fmt::format("<section id=\"{0}\">\n<h2>{0}</h2>\n<p class=\"unavailable\">This section could not be drawn "
                       "from its JSON document: {1}</p>\n</section>\n",
                       name, html_escape(e.what()));
  }
}

}  // namespace

std::string report_html(const ReportInput& input) {
  std::string body;
  body += "<h1>" + html_escape(input.title) + "</h1>\n";
  if (!input.source.empty()) body += "<p class=\"muted\">" + html_escape(input.source) + "</p>\n";
  const bool pattern_report = input.runs.empty() || input.rules.available();
  if (pattern_report) {
    const std::string sections[] = {
        guarded(story_section, input, "story"),         guarded(paper_section, input, "paper"),
        guarded(comparison_section, input, "comparison"), guarded(global_section, input, "global"),
        guarded(policy_section, input, "policy"),
        guarded(pattern_section, input, "pattern"),     guarded(rules_section, input, "rules"),
        guarded(proof_section, input, "proof"),         guarded(graphs_section, input, "graphs"),
        guarded(uniqueness_section, input, "uniqueness"), guarded(presets_section, input, "presets")};
    for (const auto& s : sections) body += s;
  } else {
    body += guarded(paper_section, input, "paper");
  }
  body += guarded(run_section, input, "run");
  // A table of contents from the sections drawn (in-page links only).
  std::string nav;
  for (std::size_t p = body.find("<section id=\""); p != std::string::npos; p = body.find("<section id=\"", p + 1)) {
    const auto id_start = p + 13, id_end = body.find('"', id_start);
    const auto h = body.find("<h2>", id_end), h_end = body.find("</h2>", h);
    if (id_end == std::string::npos || h == std::string::npos || h_end == std::string::npos) break;
    nav += fmt::format("<a href=\"#{}\">{}</a> ", body.substr(id_start, id_end - id_start), body.substr(h + 4, h_end - h - 4));
  }
  if (const auto title_end = body.find("</h1>\n"); !nav.empty() && title_end != std::string::npos)
    body.insert(title_end + 6, "<nav id=\"contents\">" + nav + "</nav>\n");

  json data = {{"kind", "report"}, {"title", input.title}, {"source", input.source}};
  if (pattern_report) {
    data["rules"] = part_json(input.rules);
    data["proof"] = part_json(input.proof);
    data["unique"] = part_json(input.unique);
    data["global"] = part_json(input.global);
    data["graphs"] = without_svg(input.graphs);
    if (!input.presets.empty()) {
      data["presets"] = json::array();
      for (const auto& p : input.presets) {
        json pj = {{"preset", p.preset}, {"global", part_json(p.global)}, {"graphs", without_svg(p.graphs)}};
        // The main preset's documents are data.rules / data.proof / data.unique already.
        const bool main = &p == &input.presets.front();
        pj["proof"] = main ? json("see data.proof") : part_json(p.proof);
        pj["unique"] = main ? json("see data.unique") : part_json(p.unique);
        pj["counts"] = p.rules.available() ? p.rules.data.value("counts", json(nullptr)) : json(nullptr);
        data["presets"].push_back(pj);
      }
    }
  }
  try {
    data["comparison"] = comparison_json(input);
  } catch (const std::exception& e) {
    data["comparison"] = {{"unavailable", e.what()}};
  }
  try {
    data["paper"] = json::array();
    for (const auto& c : paper::compare_with_paper(paper_results(input)))
      data["paper"].push_back({{"claim", c.claim->id}, {"differs", c.differs}, {"here", c.here}, {"line", c.line}});
  } catch (const std::exception& e) {
    data["paper"] = {{"unavailable", e.what()}};
  }
  if (input.policy.available()) data["policy"] = input.policy.data;
  if (!input.runs.empty()) {
    data["runs"] = json::array();
    for (json run : input.runs) {
      // The figures are on the page already; the data block lists their files only.
      json files = json::array();
      for (const auto& f : run.value("figures", json::array())) files.push_back(f["file"]);
      run["figures"] = files;
      // The separation records keep everything but the link's length history (the trace
      // files and summary.json have it; the viewer draws it).
      if (run["summary"].is_object() && run["summary"].contains("separations") && run["summary"]["separations"].is_array())
        for (auto& sp : run["summary"]["separations"])
          if (sp.is_object()) sp.erase("length_history");
      data["runs"].push_back(run);
    }
  }
  body += "<footer class=\"muted\"><p>Written by swarmform " SWARMFORM_VERSION
          " from the data embedded in this page (script#swarmform-data).</p></footer>\n";
  return render_html_page({input.title, body, data, kReportScript, ""});
}

}  // namespace swarmform::report
