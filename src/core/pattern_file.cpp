#include "core/pattern_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "support/input_error.hpp"
#include "support/text_file.hpp"

namespace swarmform::core {

using support::InputError;
using support::read_text_file;

namespace {

std::string describe_byte(unsigned char c) {
  if (c == '\t') return "a tab";
  if (c >= 0x20 && c < 0x7f) return fmt::format("'{}'", static_cast<char>(c));
  return fmt::format("byte 0x{:02x}", c);
}

}  // namespace

PatternFile parse_pattern_text(std::string_view text, const std::string& source) {
  // A UTF-8 byte-order mark (some editors write one) is not part of the picture.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  if (text.empty()) throw InputError(fmt::format("{}: empty pattern file", source));
  std::vector<std::pair<Cell, SourcePosition>> robots;
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start <= text.size();) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (!text.empty() && text.back() == '\n') lines.pop_back();

  // Rows are the non-comment lines; the first is the northernmost.
  int row = 0;
  std::vector<int> row_of_line(lines.size(), -1);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto line = lines[i];
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines[i] = line;
    if (line.starts_with(';')) continue;
    row_of_line[i] = row++;
  }
  if (static_cast<std::size_t>(row) > PatternLimits::kMaxRows)
    throw InputError(fmt::format("{}: {} rows; the limit is {} rows", source, row, PatternLimits::kMaxRows));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (row_of_line[i] < 0) continue;
    const auto line = lines[i];
    const int line_no = static_cast<int>(i) + 1;
    if (line.size() > PatternLimits::kMaxColumns)
      throw InputError(fmt::format("{}:{}:{}: line is {} columns wide; the limit is {} columns", source,
                                   line_no, PatternLimits::kMaxColumns + 1, line.size(),
                                   PatternLimits::kMaxColumns));
    for (std::size_t col = 0; col < line.size(); ++col) {
      const unsigned char c = static_cast<unsigned char>(line[col]);
      const SourcePosition pos{line_no, static_cast<int>(col) + 1};
      if (c == '#' || c == 'X' || c == 'x' || c == 'o') {
        robots.push_back({Cell{static_cast<int>(col), -row_of_line[i]}, pos});
        if (robots.size() > PatternLimits::kMaxRobots)
          throw InputError(fmt::format("{}:{}:{}: more than {} robots; the limit is {} robots", source,
                                       pos.line, pos.column, PatternLimits::kMaxRobots,
                                       PatternLimits::kMaxRobots));
      } else if (c != '.' && c != ' ') {
        throw InputError(fmt::format(
            "{}:{}:{}: {} is not allowed (a robot is '#', 'X', 'x' or 'o'; empty is '.' or ' '; "
            "comment lines start with ';')",
            source, pos.line, pos.column, describe_byte(c)));
      }
    }
  }
  if (robots.empty()) throw InputError(fmt::format("{}: no robots in the pattern", source));
  if (robots.size() == 1)
    throw InputError(fmt::format("{}:{}:{}: the pattern has a single robot; it needs at least 2", source,
                                 robots[0].second.line, robots[0].second.column));

  std::vector<Cell> cells;
  for (auto& r : robots) cells.push_back(r.first);
  PatternFile result;
  result.source = source;
  result.pattern = Pattern(cells);
  // Map normalised cells back to file positions (normalising only translates).
  int min_x = cells[0].x, min_y = cells[0].y;
  for (auto c : cells) {
    min_x = std::min(min_x, c.x);
    min_y = std::min(min_y, c.y);
  }
  result.positions.resize(cells.size());
  for (auto& r : robots) {
    const Cell n{r.first.x - min_x, r.first.y - min_y};
    const auto& pc = result.pattern.cells();
    const auto idx = std::lower_bound(pc.begin(), pc.end(), n) - pc.begin();
    result.positions[static_cast<std::size_t>(idx)] = r.second;
  }
  return result;
}

PatternFile parse_pattern_text(std::string_view text, const std::string& source, const Layout& layout) {
  auto result = parse_pattern_text(text, source);
  const int bad = result.pattern.first_unconnected(layout);
  if (bad >= 0) {
    const auto p = result.positions[static_cast<std::size_t>(bad)];
    const auto q = result.positions[0];
    throw InputError(fmt::format(
        "{}:{}:{}: the pattern is not connected under layout {}: this robot cannot be reached from the "
        "robot at line {}, column {}",
        source, p.line, p.column, layout.name(), q.line, q.column));
  }
  return result;
}

PatternFile load_pattern_file(const std::string& path, const Layout& layout) {
  return parse_pattern_text(read_text_file(path, "pattern file"), path, layout);
}

}  // namespace swarmform::core
