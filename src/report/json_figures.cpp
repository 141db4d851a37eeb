#include "report/json_figures.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "report/html_page.hpp"
#include "report/svg_cells.hpp"

namespace swarmform::report {

using support::html_escape;
using core::Cell;
using core::State;
using core::cells_from_json;

using nlohmann::json;

namespace {

// Long lists (e.g. every failing state of a large layout) are cut on the page; the JSON
// data block of the page keeps them whole.
constexpr std::size_t kMaxListedScalars = 300;
constexpr std::size_t kMaxMatrixRows = 200;

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_ascii_rows(const json& j) {
  if (!j.is_array() || j.empty()) return false;
  bool robot = false;
  for (const auto& r : j) {
    if (!r.is_string()) return false;
    for (char c : r.get<std::string>()) {
      if (c == '#' || c == 'X' || c == 'x' || c == 'o' || c == '@')
        robot = true;
      else if (c != '.' && c != ' ')
        return false;
    }
  }
  return robot;
}

// A multi-line ASCII string ("##.\n.#.").
std::optional<std::vector<std::string>> ascii_lines(const json& j) {
  if (!j.is_string()) return std::nullopt;
  const std::string s = j.get<std::string>();
  if (s.find('\n') == std::string::npos && s.find('#') == std::string::npos) return std::nullopt;
  std::vector<std::string> rows;
  std::size_t start = 0;
  while (start <= s.size()) {
    auto end = s.find('\n', start);
    if (end == std::string::npos) end = s.size();
    if (end > start) rows.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  json arr = rows;
  if (!is_ascii_rows(arr)) return std::nullopt;
  return rows;
}

}  // namespace

bool is_state_key(const std::string& key) {
  const std::string k = lower(key);
  if (k.find("cell") != std::string::npos || k.find("count") != std::string::npos ||
      k.find("number") != std::string::npos || k.find("size") != std::string::npos)
    return false;
  if (k.find("state") != std::string::npos || k.find("clique") != std::string::npos) return true;
  static const char* names[] = {"s",       "from",    "to",      "source", "target",    "observer", "blocked",
                                "desired", "active",  "static",  "witness", "reached", "unreached", "unreachable",
                                "path",    "neighbour", "neighbor", "mover", "after",   "before",    "successor"};
  return std::find(std::begin(names), std::end(names), k) != std::end(names);
}

std::optional<std::vector<State>> states_from_json(const json& j) {
  if (j.is_number_unsigned() || (j.is_number_integer() && j.get<long long>() > 0)) return std::vector<State>{j.get<State>()};
  if (!j.is_array() || j.empty()) return std::nullopt;
  std::vector<State> ids;
  for (const auto& v : j) {
    if (!(v.is_number_unsigned() || (v.is_number_integer() && v.get<long long>() > 0))) return std::nullopt;
    ids.push_back(v.get<State>());
  }
  return ids;
}

std::optional<std::vector<Cell>> arrangement_from_json(const json& j) {
  if (j.is_array() && !j.empty() && j[0].is_array()) return cells_from_json(j);
  if (is_ascii_rows(j)) return cells_from_ascii(j.get<std::vector<std::string>>());
  if (auto rows = ascii_lines(j)) return cells_from_ascii(*rows);
  if (j.is_object()) {
    for (const char* k : {"cells", "arrangement", "robots_at"})
      if (j.contains(k))
        if (auto c = cells_from_json(j[k])) return c;
    if (j.contains("ascii")) return arrangement_from_json(j["ascii"]);
  }
  return std::nullopt;
}

std::string json_scalar_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_null()) return "—";
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return v.dump();
}

std::string json_to_html(const std::string& key, const json& value, const FigureContext& ctx) {
  // States by id, drawn with the layout.
  if (!key.empty() && is_state_key(key) && ctx.layout) {
    if (auto ids = states_from_json(value)) {
      const State full = ctx.layout->full_mask();
      if (std::all_of(ids->begin(), ids->end(), [&](State s) { return s <= full; })) {
        std::string out = "<div class=\"figures\">";
        std::size_t shown = 0;
        for (State s : *ids) {
          if (shown++ == ctx.max_items) {
            out += fmt::format("<span class=\"muted\">… and {} more: ", ids->size() - ctx.max_items);
            for (std::size_t i = ctx.max_items; i < ids->size() && i < ctx.max_items + kMaxListedScalars; ++i)
              out += fmt::format("{} ", (*ids)[i]);
            if (ids->size() > ctx.max_items + kMaxListedScalars) out += "…";
            out += "</span>";
            break;
          }
          StateFigureOptions so;
          so.cell_px = ctx.state_cell_px;
          out += "<div class=\"figure\">" + state_svg(*ctx.layout, s, so) + "</div>";
        }
        return out + "</div>";
      }
    }
  }
  // A witness's character map ("drawing": rows of @ # C o . + X).
  if ((key == "drawing" || key == "map") && value.is_string()) {
    std::vector<std::string> rows;
    const std::string text = value.get<std::string>();
    for (std::size_t start = 0; start < text.size();) {
      auto end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      rows.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    return "<div class=\"figure\">" + char_map_svg(rows) + "</div>";
  }
  // Matrices (e.g. the link-direction matrix D and match matrix M): a table.
  {
    const std::string k = lower(key);
    const bool matrix_key = k.find("matri") != std::string::npos || key == "D" || key == "M";
    if (matrix_key && value.is_array() && !value.empty() &&
        std::all_of(value.begin(), value.end(), [](const json& row) {
          return row.is_array() && std::all_of(row.begin(), row.end(), [](const json& v) {
                   return v.is_primitive() || (v.is_array() && std::all_of(v.begin(), v.end(), [](const json& x) {
                                                 return x.is_primitive();
                                               }));
                 });
        })) {
      std::string out = "<table class=\"matrix\">";
      std::size_t rows = 0;
      for (const auto& row : value) {
        if (rows++ == kMaxMatrixRows) break;
        out += "<tr>";
        for (const auto& v : row) {
          std::string cell;
          if (v.is_array())
            for (std::size_t i = 0; i < v.size(); ++i) {
              if (i) cell += ',';
              cell += json_scalar_text(v[i]);
            }
          else
            cell = json_scalar_text(v);
          out += "<td class=\"num\">" + html_escape(cell) + "</td>";
        }
        out += "</tr>";
      }
      out += "</table>";
      if (value.size() > kMaxMatrixRows)
        out += fmt::format("<p class=\"muted\">first {} of {} rows</p>", kMaxMatrixRows, value.size());
      return out;
    }
  }
  // Arrangements.
  if (value.is_array() || value.is_string() || (value.is_object() && (value.contains("cells") || value.contains("ascii")))) {
    if (auto cells = arrangement_from_json(value); cells && !cells->empty()) {
      CellFigureOptions co;
      co.cell_px = ctx.arrangement_cell_px;
      std::string out = "<div class=\"figure\">" + cells_svg(*cells, co);
      if (value.is_object())
        for (auto& [k, v] : value.items())
          if (k != "cells" && k != "ascii" && k != "robots" && k != "width" && k != "height" && v.is_primitive())
            out += "<div>" + html_escape(k) + ": " + html_escape(json_scalar_text(v)) + "</div>";
      return out + "</div>";
    }
  }
  if (value.is_object()) {
    std::string out = "<table class=\"fields\">";
    for (auto& [k, v] : value.items())
      out += "<tr><th>" + html_escape(k) + "</th><td>" + json_to_html(k, v, ctx) + "</td></tr>";
    return out + "</table>";
  }
  if (value.is_array()) {
    if (value.empty()) return "<span class=\"muted\">(none)</span>";
    const bool scalars = std::all_of(value.begin(), value.end(), [](const json& v) { return v.is_primitive(); });
    if (scalars) {
      std::string out;
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (i == kMaxListedScalars) {
          out += fmt::format(" … ({} in all)", value.size());
          break;
        }
        if (i) out += ", ";
        out += html_escape(json_scalar_text(value[i]));
      }
      return out;
    }
    // A list of arrangements or objects: each drawn, side by side when they are pictures.
    std::string out = "<div class=\"figures\">";
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (i == ctx.max_items) {
        out += fmt::format("<div class=\"muted\">… and {} more (all of them are in the JSON data of this page)</div>",
                           value.size() - ctx.max_items);
        break;
      }
      out += "<div class=\"figure\">" + json_to_html(key, value[i], ctx) + "</div>";
    }
    return out + "</div>";
  }
  return html_escape(json_scalar_text(value));
}

}  // namespace swarmform::report
