#include "report/view_page.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "report/html_page.hpp"
#include "report/svg_cells.hpp"
#include "report/view_script.hpp"
#include "support/input_error.hpp"

namespace swarmform::report {

using support::html_escape;
using core::cells_from_json;
using sim::Trace;

using nlohmann::json;

namespace {

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

json view_data(const Trace& t, const TraceClasses& classes, const json* policy) {
  json d;
  if (policy) d["policy"] = *policy;
  d["kind"] = t.kind;
  d["source"] = t.source;
  d["robots"] = t.robots;
  d["frameCount"] = t.frame_count();
  d["outcome"] = t.outcome;
  d["end"] = t.end;
  d["rules"] = classes.rules_label;
  d["classes"] = classes.per_frame;
  d["trial"] = t.header.value("trial", json(nullptr));
  d["seed"] = t.header.value("seed", json(nullptr));
  d["pattern"] = t.header.value("pattern", json::array());
  double minx = 1e300, maxx = -1e300, miny = 1e300, maxy = -1e300;
  // The largest width and height of the swarm in any one frame (the follow camera's size).
  double extent_x = 0, extent_y = 0;
  auto frame_extent = [&](const auto& points) {
    double a = 1e300, b = -1e300, c = 1e300, e = -1e300;
    for (const auto& p : points) {
      a = std::min(a, static_cast<double>(p[0]));
      b = std::max(b, static_cast<double>(p[0]));
      c = std::min(c, static_cast<double>(p[1]));
      e = std::max(e, static_cast<double>(p[1]));
    }
    if (!points.empty()) {
      extent_x = std::max(extent_x, b - a);
      extent_y = std::max(extent_y, e - c);
    }
  };
  auto extend = [&](double x, double y) {
    minx = std::min(minx, x);
    maxx = std::max(maxx, x);
    miny = std::min(miny, y);
    maxy = std::max(maxy, y);
  };
  if (t.kind == "grid") {
    json start = json::array();
    for (auto c : t.start) {
      start.push_back({c.x, c.y});
      extend(c.x, c.y);
    }
    // Each move as robot, from x, from y, to x, to y (flat, to keep long traces small).
    json moves = json::array();
    for (const auto& m : t.moves) {
      for (int v : {static_cast<int>(m.robot), m.from.x, m.from.y, m.to.x, m.to.y}) moves.push_back(v);
      extend(m.to.x, m.to.y);
    }
    d["grid"] = {{"start", start}, {"moves", moves}};
    // Frame extents, replaying the moves (each move changes one robot).
    std::vector<std::array<int, 2>> now;
    for (auto c : t.start) now.push_back({c.x, c.y});
    frame_extent(now);
    for (const auto& m : t.moves) {
      now[m.robot] = {m.to.x, m.to.y};
      frame_extent(now);
    }
  } else {
    json times = json::array(), pos = json::array(), acting = json::array();
    for (const auto& f : t.frames) {
      times.push_back(round3(f.t));
      json flat = json::array();
      for (auto p : f.pos) {
        flat.push_back(round3(p[0]));
        flat.push_back(round3(p[1]));
        extend(p[0], p[1]);
      }
      pos.push_back(flat);
      frame_extent(f.pos);
      std::string a(t.robots, '0');
      for (std::size_t i = 0; i < f.acting.size(); ++i) a[i] = f.acting[i] ? '1' : '0';
      acting.push_back(a);
    }
    d["continuous"] = {{"t", times}, {"pos", pos}, {"acting", acting},
                       {"frameInterval", t.header.value("frame_interval_s", json(nullptr))},
                       {"rhoSensor", t.header.contains("config") && t.header["config"].is_object()
                                         ? t.header["config"].value("rho_sensor", json(nullptr))
                                         : json(nullptr)}};
  }
  // A continuous trial that did not form: where it failed (the frame at or just before the
  // end, or before the separation the simulator recorded), and how (the link that broke,
  // who was acting; docs/trace-format.md).
  if (t.kind == "continuous" && t.outcome != "formed" && !t.frames.empty()) {
    json f = {{"outcome", t.outcome}};
    const json* sep = t.end.contains("separation") && t.end["separation"].is_object() ? &t.end["separation"] : nullptr;
    double when = t.frames.back().t;
    if (t.end.contains("time_s") && t.end["time_s"].is_number()) when = t.end["time_s"].get<double>();
    if (sep && sep->contains("time_s") && (*sep)["time_s"].is_number()) when = (*sep)["time_s"].get<double>();
    std::size_t frame = 0;
    for (std::size_t i = 0; i < t.frames.size(); ++i)
      if (t.frames[i].t <= when + 1e-9) frame = i;
    f["time_s"] = when;
    f["frame"] = frame;
    if (sep) {
      for (const char* k : {"link", "acting_at_break", "acted_in_window", "part_of_first", "length_history"})
        if (sep->contains(k)) f[k] = (*sep)[k];
      if (f.contains("link") && (!f["link"].is_array() || f["link"].size() != 2 ||
                                 f["link"][0].get<std::size_t>() >= t.robots || f["link"][1].get<std::size_t>() >= t.robots))
        throw support::InputError(fmt::format("{}: the end record's separation.link is not two robot indices", t.source));
    }
    d["failure"] = f;
  }
  d["bounds"] = {minx, miny, maxx, maxy};
  d["extent"] = {extent_x, extent_y};
  return d;
}

std::string view_html(const Trace& t, const TraceClasses& classes, const json* policy) {
  const std::string title = fmt::format("swarmform view: {} trace{}", t.kind,
                                        t.header.contains("trial") ? fmt::format(" (trial {})", t.header["trial"].dump()) : "");
  std::string body;
  body += "<h1>" + html_escape(title) + "</h1>\n";
  body += fmt::format("<p class=\"muted\"><code>{}</code> · {} robots · {} frames · rules: {}</p>\n", html_escape(t.source),
                      t.robots, t.frame_count(), html_escape(classes.rules_label));
  body += R"html(<div id="controls">
<button id="play" type="button">Play</button>
<button id="step-back" type="button" title="previous frame">&#9664; step</button>
<button id="step-forward" type="button" title="next frame">step &#9654;</button>
<button id="to-failure" type="button" title="the moment the trial failed" hidden>to the failure</button>
<label>speed <select id="speed"></select></label>
<label title="keep the swarm in view when it wanders far"><input id="follow" type="checkbox"> follow the swarm</label>
<input id="scrub" type="range" min="0" value="0" step="1" aria-label="frame">
<span id="frame-label"></span>
</div>
<div id="panels"><div id="stage"></div>
)html";
  // The target pattern, drawn from the header, beside the scene.
  if (auto cells = cells_from_json(t.header.value("pattern", nlohmann::json::array())); cells && !cells->empty()) {
    CellFigureOptions co;
    co.title = "target pattern";
    co.cell_px = cells->size() > 40 ? 12 : 20;
    co.fill = "#2e9d4a";
    body += "<div class=\"figure\" id=\"target-pattern\">" + cells_svg(*cells, co) + "</div>\n";
  }
  body += R"html(</div>
<div id="legend"></div>
<div id="policy-info" hidden></div>
<p id="outcome"></p>
<div id="failure"></div>
)html";
  const std::string css = R"css(
#controls { display: flex; flex-wrap: wrap; gap: 0.5em; align-items: center; margin: 0.5em 0; }
#scrub { flex: 1 1 300px; }
#frame-label { font-variant-numeric: tabular-nums; min-width: 14em; }
#panels { display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
#stage svg { border: 1px solid #ccc; background: #fff; max-width: 100%; height: auto; }
#legend span { margin-right: 1.2em; }
#legend i { display: inline-block; width: 0.9em; height: 0.9em; border-radius: 50%; margin-right: 0.3em; vertical-align: -0.1em; }
#outcome { font-weight: 600; }
#failure p { color: #b3261e; font-weight: 600; margin: 0.3em 0; }
#failure svg { border: 1px solid #ddd; background: #fff; }
#policy-info { margin: 0.5em 0; }
#policy-info table { border-collapse: collapse; margin-top: 0.3em; }
#policy-info td, #policy-info th { padding: 0.1em 0.6em; border-bottom: 1px solid #eee; text-align: right; }
#policy-info tr.chosen td { font-weight: 700; background: #eef3ff; }
)css";
  return render_html_page({title, body, view_data(t, classes, policy), view_script(), css});
}

}  // namespace swarmform::report
