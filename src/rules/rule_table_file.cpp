#include "rules/rule_table_file.hpp"

#include <bit>
#include <charconv>
#include <set>

#include <fmt/format.h>

#include "support/input_error.hpp"

namespace swarmform::rules {

using support::InputError;
using core::ActionMask;
using core::ActionSpace;
using core::Layout;
using core::State;

std::string write_swarmulator_table(const RuleSet& rules) {
  if (!rules.tabulated())
    throw InputError(fmt::format("swarmulator format: layout {} has too many states to list", rules.layout().name()));
  std::string out;
  for (State s = 1; s <= rules.layout().full_mask(); ++s) {
    const ActionMask mask = rules.actions_of(s);
    if (!mask) continue;
    out += std::to_string(s);
    for (ActionMask m = mask; m; m &= m - 1) out += ' ' + std::to_string(std::countr_zero(m));
    out += '\n';
  }
  return out;
}

std::vector<std::pair<State, ActionMask>> parse_swarmulator_table(std::string_view text, const std::string& source,
                                                                  const Layout& layout, const ActionSpace& actions) {
  std::vector<std::pair<State, ActionMask>> table;
  std::set<State> seen;
  int line_no = 0;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte-order mark
  for (std::size_t start = 0; start < text.size();) {
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos || line.starts_with('#')) continue;
    std::vector<std::pair<std::uint64_t, int>> numbers;  // value, column
    for (std::size_t i = 0; i < line.size();) {
      if (line[i] == ' ' || line[i] == '\t') {
        ++i;
        continue;
      }
      std::uint64_t value = 0;
      auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + line.size(), value);
      const int col = static_cast<int>(i) + 1;
      if (ec != std::errc() || (ptr != line.data() + line.size() && *ptr != ' ' && *ptr != '\t'))
        throw InputError(fmt::format("{}:{}:{}: expected a whole number", source, line_no, col));
      numbers.push_back({value, col});
      i = static_cast<std::size_t>(ptr - line.data());
    }
    const auto [id, id_col] = numbers[0];
    if (id == 0 || id > layout.full_mask())
      throw InputError(fmt::format("{}:{}:{}: state id {} does not exist in layout {} (1 to {})", source, line_no,
                                   id_col, id, layout.name(), layout.full_mask()));
    if (!seen.insert(id).second)
      throw InputError(fmt::format("{}:{}:{}: state {} is listed twice", source, line_no, id_col, id));
    if (numbers.size() == 1)
      throw InputError(fmt::format("{}:{}:{}: state {} has no actions (leave such states out)", source, line_no,
                                   id_col, id));
    ActionMask mask = 0;
    for (std::size_t k = 1; k < numbers.size(); ++k) {
      const auto [a, col] = numbers[k];
      if (a >= static_cast<std::uint64_t>(actions.size()))
        throw InputError(fmt::format("{}:{}:{}: action {} does not exist (0 to {})", source, line_no, col, a,
                                     actions.size() - 1));
      mask |= ActionMask{1} << a;
    }
    table.push_back({id, mask});
  }
  // An empty rule set is never what was meant (an empty file, or a pattern file, whose lines
  // all start with '#', read as comments).
  if (table.empty())
    throw InputError(fmt::format("{}: no rule lines: not a swarmulator rule table (one line per state: the state id, "
                                 "then its action numbers, e.g. \"3 0 4\"; '#' starts a comment)",
                                 source));
  return table;
}

}  // namespace swarmform::rules
