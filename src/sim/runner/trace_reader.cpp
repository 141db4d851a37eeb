#include "sim/runner/trace_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "support/input_error.hpp"
#include "support/text_file.hpp"

namespace swarmform::sim {

using support::InputError;
using support::read_text_file;
using core::Cell;
using core::CellHash;
using core::State;
using core::cells_from_json;

using nlohmann::json;

namespace {

struct LineError {
  const std::string& source;
  std::size_t line;
  [[noreturn]] void operator()(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", source, line, what));
  }
};

Cell cell_field(const json& j, const char* key, const LineError& fail) {
  if (!j.contains(key)) fail(fmt::format("missing \"{}\"", key));
  const json& c = j[key];
  if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer())
    fail(fmt::format("\"{}\" is not a cell [x,y] of integers", key));
  return {c[0].get<int>(), c[1].get<int>()};
}

// A JSON whole number that T holds: get<T>() of a fraction converts it, and of a number out of
// T's range is undefined behaviour.
template <class T>
bool whole_number_in(const json& v) {
  if (v.is_number_unsigned()) return std::in_range<T>(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::in_range<T>(v.get<std::int64_t>());
  return false;
}

std::vector<Cell> cells_field(const json& j, const char* key, const LineError& fail) {
  if (!j.contains(key)) fail(fmt::format("missing \"{}\"", key));
  auto cells = cells_from_json(j[key]);
  if (!cells) fail(fmt::format("\"{}\" is not a list of cells [x,y]", key));
  return *cells;
}

void parse_grid_record(Trace& t, const json& j, std::unordered_map<Cell, std::size_t, CellHash>& at,
                       std::vector<Cell>& now, const LineError& fail) {
  if (!j.contains("step") || !j["step"].is_number_integer()) fail("a move record needs \"step\"");
  const auto step = j["step"].get<long long>();
  if (step != static_cast<long long>(t.moves.size()) + 1)
    fail(fmt::format("step {} out of order (expected {})", step, t.moves.size() + 1));
  if (!j.contains("robot") || !j["robot"].is_number_integer()) fail("a move record needs \"robot\"");
  const auto robot = j["robot"].get<long long>();
  if (robot < 0 || static_cast<std::size_t>(robot) >= t.robots)
    fail(fmt::format("robot {} is not one of the {} robots of the start", robot, t.robots));
  TraceMove m;
  m.robot = static_cast<std::size_t>(robot);
  m.from = cell_field(j, "from", fail);
  m.to = cell_field(j, "to", fail);
  if (j.contains("action") && j["action"].is_number_integer()) m.action = j["action"].get<int>();
  if (now[m.robot] != m.from)
    fail(fmt::format("robot {} moves from ({},{}) but stands at ({},{})", robot, m.from.x, m.from.y, now[m.robot].x,
                     now[m.robot].y));
  if (at.count(m.to)) fail(fmt::format("robot {} moves onto occupied cell ({},{})", robot, m.to.x, m.to.y));
  at.erase(m.from);
  at[m.to] = m.robot;
  now[m.robot] = m.to;
  t.moves.push_back(m);
}

ContinuousFrame parse_frame(const Trace& t, const json& j, const LineError& fail) {
  ContinuousFrame f;
  if (!j["t"].is_number()) fail("\"t\" is not a number");
  f.t = j["t"].get<double>();
  if (!j.contains("pos") || !j["pos"].is_array()) fail("a frame needs \"pos\"");
  for (const auto& p : j["pos"]) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) fail("\"pos\" holds a non-[x,y] entry");
    const double x = p[0].get<double>(), y = p[1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(y)) fail("\"pos\" holds a non-finite coordinate");
    f.pos.push_back({x, y});
  }
  if (f.pos.size() != t.robots) fail(fmt::format("frame has {} positions, the header says {} robots", f.pos.size(), t.robots));
  if (j.contains("acting")) {
    if (j["acting"].is_array())
      for (const auto& v : j["acting"])
        if (!whole_number_in<int>(v)) fail("\"acting\" holds an entry that is not a whole number");
    f.acting = j["acting"].get<std::vector<int>>();
    if (f.acting.size() != t.robots) fail("\"acting\" does not have one entry per robot");
  }
  if (j.contains("state")) {
    if (j["state"].is_array())
      for (const auto& v : j["state"])
        if (!whole_number_in<State>(v)) fail("\"state\" holds an entry that is not a state id");
    f.state = j["state"].get<std::vector<State>>();
    if (f.state.size() != t.robots) fail("\"state\" does not have one entry per robot");
  }
  if (!t.frames.empty() && f.t < t.frames.back().t) fail("frame time goes backwards");
  return f;
}

}  // namespace

std::vector<Cell> Trace::grid_positions(std::size_t frame) const {
  std::vector<Cell> pos = start;
  for (std::size_t k = 0; k < frame && k < moves.size(); ++k) pos[moves[k].robot] = moves[k].to;
  return pos;
}

Trace parse_trace(std::string_view text, const std::string& source) {
  Trace t;
  t.source = source;
  std::unordered_map<Cell, std::size_t, CellHash> at;
  std::vector<Cell> now;
  std::size_t line_no = 0, start = 0;
  bool have_header = false, have_end = false;
  while (start < text.size()) {
    auto stop = text.find('\n', start);
    if (stop == std::string_view::npos) stop = text.size();
    std::string_view line = text.substr(start, stop - start);
    start = stop + 1;
    ++line_no;
    const LineError fail{t.source, line_no};
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    if (have_end) fail("a record after the end record");
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      fail(fmt::format("not a JSON object ({})", e.what()));
    }
    if (!j.is_object()) fail("not a JSON object");
    try {
      if (!have_header) {
        if (!j.contains("kind") || !j["kind"].is_string()) fail("the first line must be a header with \"kind\"");
        t.kind = j["kind"].get<std::string>();
        t.header = j;
        if (t.kind == "grid") {
          t.start = cells_field(j, "start", fail);
          t.robots = t.start.size();
          if (t.robots == 0) fail("\"start\" holds no robot");
          for (std::size_t i = 0; i < t.start.size(); ++i)
            if (!at.emplace(t.start[i], i).second)
              fail(fmt::format("two robots start on ({},{})", t.start[i].x, t.start[i].y));
          now = t.start;
        } else if (t.kind == "continuous") {
          if (!j.contains("robots") || !j["robots"].is_number_integer() || j["robots"].get<long long>() < 1)
            fail("a continuous header needs \"robots\" (a positive count)");
          t.robots = j["robots"].get<std::size_t>();
        } else {
          fail(fmt::format("unknown trace kind \"{}\" (grid or continuous)", t.kind));
        }
        have_header = true;
        continue;
      }
      if (j.contains("end")) {
        if (!j["end"].is_string()) fail("\"end\" is not a string");
        t.end = j;
        t.outcome = j["end"].get<std::string>();
        have_end = true;
        if (t.kind == "grid") {
          if (j.contains("steps") && j["steps"].get<long long>() != static_cast<long long>(t.moves.size()))
            fail(fmt::format("the end record says {} steps, the trace has {} moves", j["steps"].get<long long>(),
                             t.moves.size()));
          if (j.contains("final")) {
            auto final_cells = cells_field(j, "final", fail);
            auto a = final_cells, b = now;
            std::sort(a.begin(), a.end());
            std::sort(b.begin(), b.end());
            if (a != b) fail("the final arrangement differs from the one the moves lead to");
          }
        }
        continue;
      }
      if (t.kind == "grid")
        parse_grid_record(t, j, at, now, fail);
      else if (j.contains("t"))
        t.frames.push_back(parse_frame(t, j, fail));
      else
        fail("neither a frame (\"t\") nor an end record (\"end\")");
    } catch (const json::exception& e) {
      fail(fmt::format("malformed record ({})", e.what()));
    }
  }
  if (!have_header) throw InputError(fmt::format("{}: empty trace (no header line)", source));
  if (!have_end)
    throw InputError(fmt::format("{}:{}: no end record (was the run interrupted?)", source, line_no));
  if (t.kind == "continuous" && t.frames.empty()) throw InputError(fmt::format("{}: the trace has no frame", source));
  return t;
}

Trace read_trace(const std::filesystem::path& path) {
  return parse_trace(read_text_file(path.string(), "trace"), path.string());
}

}  // namespace swarmform::sim
