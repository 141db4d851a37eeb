// The local proof (SPEC 6): one row per condition with its result and its witness drawn.
// Drawn from `swarmform prove --format json`, whatever its exact shape: the conditions are
// the "conditions" list (or object), else the top-level objects that carry a status.
#include <algorithm>

#include <fmt/format.h>

#include "report/html_page.hpp"
#include "report/json_figures.hpp"
#include "report/report_sections.hpp"

namespace swarmform {

using nlohmann::json;

namespace {

bool has_status(const json& j) {
  return j.is_object() && (j.contains("status") || j.contains("holds") || j.contains("result") || j.contains("verdict"));
}

std::string status_text(const json& c) {
  for (const char* k : {"status", "result", "verdict"})
    if (c.contains(k) && c[k].is_string()) return c[k].get<std::string>();
  if (c.contains("needed") && c["needed"].is_boolean() && !c["needed"].get<bool>()) return "not needed";
  if (c.contains("holds") && c["holds"].is_boolean()) return c["holds"].get<bool>() ? "holds" : "fails";
  return "?";
}

std::string status_class(const std::string& s) {
  std::string l = s;
  for (auto& ch : l) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (l.find("not") != std::string::npos || l.find("skip") != std::string::npos) return "notneeded";
  if (l.find("fail") != std::string::npos || l == "false") return "fails";
  if (l.find("hold") != std::string::npos || l == "true" || l.find("pass") != std::string::npos) return "holds";
  return "";
}

std::vector<std::pair<std::string, const json*>> conditions_of(const json& proof) {
  std::vector<std::pair<std::string, const json*>> out;
  auto name_of = [](const json& c, const std::string& fallback) {
    for (const char* k : {"name", "condition", "id", "label"})
      if (c.contains(k) && c[k].is_string()) return c[k].get<std::string>();
    return fallback;
  };
  const json* list = proof.contains("conditions") ? &proof["conditions"] : nullptr;
  if (list && list->is_array()) {
    for (std::size_t i = 0; i < list->size(); ++i) out.emplace_back(name_of((*list)[i], fmt::format("#{}", i + 1)), &(*list)[i]);
  } else if (list && list->is_object()) {
    for (auto& [k, v] : list->items()) out.emplace_back(name_of(v, k), &v);
  } else {
    for (auto& [k, v] : proof.items())
      if (has_status(v)) out.emplace_back(name_of(v, k), &v);
  }
  return out;
}

}  // namespace

std::string proof_section(const ReportInput& input) {
  std::string out = "<section id=\"proof\">\n<h2>Local proof</h2>\n";
  if (!input.proof.available()) return out + unavailable_note(input.proof, "proof checker") + "</section>\n";
  const json& p = input.proof.data;
  const auto layout = report_layout(input);
  FigureContext ctx;
  ctx.layout = layout ? &*layout : nullptr;

  const auto conditions = conditions_of(p);
  std::vector<std::string> skip{"conditions", "layout", "actions", "behaviour", "pattern", "desired", "rules"};
  for (auto& [name, c] : conditions)
    for (auto& [k, v] : p.items())
      if (&v == c) skip.push_back(k);
  out += fields_table(p, skip);

  out += fmt::format("<table id=\"proof-table\" data-conditions=\"{}\">\n"
                     "<tr><th>condition</th><th>result</th><th>witness / details</th></tr>\n",
                     conditions.size());
  static const std::vector<std::string> meta{"name", "condition", "id", "label", "status", "holds", "result", "verdict"};
  for (auto& [name, c] : conditions) {
    const std::string status = status_text(*c);
    std::string details;
    if (c->is_object()) {
      for (const char* k : {"statement", "description", "text"})
        if (c->contains(k) && (*c)[k].is_string()) details += "<p>" + html_escape((*c)[k].get<std::string>()) + "</p>";
      json rest = json::object();
      for (auto& [k, v] : c->items())
        if (std::find(meta.begin(), meta.end(), k) == meta.end() && k != "statement" && k != "description" && k != "text")
          rest[k] = v;
      if (!rest.empty()) details += json_to_html("", rest, ctx);
    }
    out += fmt::format("<tr data-condition=\"{}\" data-status=\"{}\"><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>\n",
                       html_escape(name), html_escape(status), html_escape(name), status_class(status),
                       html_escape(status), details);
  }
  out += "</table>\n</section>\n";
  return out;
}

}  // namespace swarmform
