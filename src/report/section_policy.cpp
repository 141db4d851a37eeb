// The policy of `swarmform report --policy` (docs/optimise.md, "report --policy"): what it
// changes against uniform (the most changed states drawn as local states), the exact
// expected moves of uniform and of the policy, and whether the report's runs ran with it.
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "report/html_page.hpp"
#include "report/report_sections.hpp"
#include "report/svg_cells.hpp"

namespace swarmform::report {

using support::html_escape;
using nlohmann::json;

namespace {

std::string moves(const json& v, const char* key) {
  if (!v.is_object() || !v.contains(key) || v[key].is_null()) return "—";
  if (v[key].is_number()) return fmt::format("{:.2f}", v[key].get<double>());
  return html_escape(v[key].is_string() ? v[key].get<std::string>() : v[key].dump());
}

// state -> action -> probability of a policy_json document.
std::map<long long, std::map<long long, double>> probabilities_of(const json& policy) {
  std::map<long long, std::map<long long, double>> out;
  if (!policy.is_object() || !policy.contains("states") || !policy["states"].is_array()) return out;
  for (const auto& st : policy["states"]) {
    if (!st.is_object() || !st.contains("actions") || !st["actions"].is_array()) continue;
    auto& row = out[st.value("state", -1LL)];
    for (const auto& a : st["actions"]) row[a.value("action", -1LL)] = a.value("probability", 0.0);
  }
  return out;
}

// How a run's manifest policy relates to the report's: "this policy", "uniform" or
// "another policy (k states differ)".
std::string run_policy(const json& run, const json& policy, std::size_t& same) {
  const json* m = run.contains("manifest") && run["manifest"].is_object() ? &run["manifest"] : nullptr;
  const json* p = nullptr;
  if (m && m->contains("policy") && (*m)["policy"].is_object()) p = &(*m)["policy"];
  if (m && !p && m->contains("configuration") && (*m)["configuration"].is_object() &&
      (*m)["configuration"].contains("policy") && (*m)["configuration"]["policy"].is_object())
    p = &(*m)["configuration"]["policy"];
  const auto ours = probabilities_of(policy);
  if (!p) {
    std::size_t skewed = 0;
    for (const auto& [s, row] : ours) {
      for (const auto& [a, q] : row)
        if (std::abs(q - 1.0 / static_cast<double>(row.size())) > 1e-12) {
          ++skewed;
          break;
        }
    }
    if (skewed == 0) ++same;
    return skewed == 0 ? "uniform (as this policy)" : "uniform, not this policy";
  }
  const auto theirs = probabilities_of(*p);
  std::size_t differ = 0;
  for (const auto& [s, row] : ours) {
    const auto it = theirs.find(s);
    bool d = it == theirs.end() || it->second.size() != row.size();
    for (const auto& [a, q] : row) {
      if (d) break;
      const auto jt = it->second.find(a);
      d = jt == it->second.end() || std::abs(jt->second - q) > 1e-12;
    }
    differ += d;
  }
  if (differ == 0) {
    ++same;
    return "this policy";
  }
  return fmt::format("another policy ({} states differ)", differ);
}

}  // namespace

std::string policy_section(const ReportInput& input) {
  if (!input.policy.available()) return "";
  const json& d = input.policy.data;
  const auto layout = report_layout(input);
  std::string out = fmt::format(
      "<section id=\"policy\" data-source=\"{}\" data-non-uniform=\"{}\">\n<h2>Policy: action probabilities</h2>\n",
      html_escape(d.value("source", std::string())), d.value("non_uniform_states", 0));
  out += fmt::format(
      "<p>The robots pick their actions by the policy <code>{}</code> instead of uniformly (docs/optimise.md): "
      "non-uniform in <strong>{}</strong> of its {} active states, every probability at least {:g} (smallest {:.3g}), "
      "so the allowed actions, and what the proof and uniqueness sections say, are unchanged.</p>\n",
      html_escape(d.value("source", std::string())), d.value("non_uniform_states", 0), d.value("states", 0),
      d.value("min_probability", 0.0), d.value("smallest_probability", 0.0));
  // The exact expected moves.
  const json& ex = d.contains("exact") ? d["exact"] : json::object();
  if (ex.value("measured", false)) {
    const json& u = ex["uniform_policy"];
    const json& p = ex["policy"];
    out += fmt::format(
        "<h3>Exact expected moves</h3>\n<p>The chain of the global analysis ({} arrangements, {} unknowns, {} "
        "transitions; {} store), solved for each policy.</p>\n<table id=\"policy-exact\">\n<tr><th>policy</th>"
        "<th class=\"num\">growth start</th><th class=\"num\">line</th><th class=\"num\">all starts</th></tr>\n",
        ex.value("arrangements", 0ULL), ex.value("unknowns", 0ULL), ex.value("transitions", 0ULL),
        html_escape(ex.value("store", std::string())));
    for (const auto& [name, v] : {std::pair<const char*, const json*>{"uniform", &u}, {"this policy", &p}})
      out += fmt::format("<tr data-policy=\"{0}\"><td>{0}</td><td class=\"num\">{1}</td><td class=\"num\">{2}</td>"
                         "<td class=\"num\">{3}</td></tr>\n",
                         name, moves(*v, "growth"), moves(*v, "line"), moves(*v, "uniform"));
    out += "</table>\n";
    if (u.contains("growth") && p.contains("growth") && u["growth"].is_number() && p["growth"].is_number() &&
        p["growth"].get<double>() > 0)
      out += fmt::format("<p class=\"speedup\">From the growth start: <strong>{:.2f}x</strong> {} expected moves than "
                         "uniform.</p>\n",
                         u["growth"].get<double>() >= p["growth"].get<double>()
                             ? u["growth"].get<double>() / p["growth"].get<double>()
                             : p["growth"].get<double>() / u["growth"].get<double>(),
                         u["growth"].get<double>() >= p["growth"].get<double>() ? "fewer" : "more");
  } else {
    out += fmt::format("<p class=\"unavailable\" id=\"policy-exact\">Exact expected moves not measured: {}.</p>\n",
                       html_escape(ex.value("why_not", std::string("not available"))));
  }
  // The states whose probabilities differ most from uniform.
  const bool uses = d.value("weight", std::string()) == "expected_uses";
  out += fmt::format("<h3>The states whose probabilities differ most from uniform</h3>\n<p>Ranked by total variation "
                     "from uniform{}.</p>\n<div class=\"policy-states\">\n",
                     uses ? " times the expected number of times the state acts from the growth start under this policy"
                          : "");
  if (d.contains("changed") && d["changed"].is_array())
    for (const auto& c : d["changed"]) {
      const auto s = c.value("state", 0U);
      out += fmt::format("<div class=\"figure policy-state\" data-state=\"{}\">", s);
      if (layout) {
        StateFigureOptions so;
        so.caption = fmt::format("state {}", s);
        out += state_svg(*layout, static_cast<core::State>(s), so);
      }
      out += fmt::format("<p>total variation {:.3f}{}</p>\n<table><tr><th>action</th><th class=\"num\">uniform</th>"
                         "<th class=\"num\">policy</th></tr>\n",
                         c.value("total_variation", 0.0),
                         uses ? fmt::format(", expected uses {:.4g}", c.value("expected_uses", 0.0)) : "");
      if (c.contains("actions") && c["actions"].is_array())
        for (const auto& a : c["actions"])
          out += fmt::format("<tr data-action=\"{}\"><td>{}</td><td class=\"num\">{:.3f}</td><td class=\"num\">{:.3f}"
                             "</td></tr>\n",
                             html_escape(a.value("label", std::string())), html_escape(a.value("label", std::string())),
                             a.value("before", 0.0), a.value("after", 0.0));
      out += "</table></div>\n";
    }
  out += "</div>\n";
  // The runs of the report: did they run with this policy?
  if (!input.runs.empty()) {
    std::size_t same = 0;
    std::string rows;
    for (const auto& run : input.runs) {
      const std::string how = run_policy(run, d.value("policy", json::object()), same);
      rows += fmt::format("<tr><td><code>{}</code></td><td>{}</td></tr>\n", html_escape(run.value("dir", std::string("?"))),
                          html_escape(how));
    }
    out += fmt::format("<h3>The report's runs</h3>\n<p>{} of {} ran with this policy.</p>\n<table id=\"policy-runs\">\n"
                       "<tr><th>run</th><th>policy it ran with (manifest.json)</th></tr>\n{}</table>\n",
                       same, input.runs.size(), rows);
  } else {
    out += "<p>No run directory in this report (add one with <code>--run DIR</code>, a batch of <code>grid --policy "
           "FILE</code> or <code>sim --policy FILE</code>, to see whether it ran with this policy).</p>\n";
  }
  out += "</section>\n";
  return out;
}

}  // namespace swarmform::report
