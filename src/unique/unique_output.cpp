#include "unique/unique_output.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "core/rotation.hpp"
#include "rules/rules_json.hpp"
#include "unique/row_transfer_count.hpp"

namespace swarmform::unique {

using core::Pattern;
using core::State;
using core::layout_json;
using core::pattern_json;
using nlohmann::json;
using rules::rules_config_json;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string static_summary(const UniqueReport& r) {
  const auto n = r.statics->size();
  if (r.rules) {
    std::uint64_t desired = 0;
    for (State s : r.rules->desired())
      if (r.statics->contains(s)) ++desired;
    return fmt::format("{} states: {} desired + {} blocked", n, desired, n - desired);
  }
  if (r.statics->is_all()) return fmt::format("every state ({}): counting fixed polyplets", n);
  return fmt::format("{} states ({})", n, r.static_source);
}

}  // namespace

std::vector<const Pattern*> counter_examples(const UniqueReport& r) {
  std::vector<const Pattern*> out;
  for (const auto& p : r.result->arrangements)
    if (!r.desired || !(r.result->up_to_turns ? core::turn_between(p, *r.desired) >= 0 : p == *r.desired))
      out.push_back(&p);
  return out;
}

namespace {

int orbit_of(const UniqueSearchResult& res, const Pattern* p) {
  const auto i = static_cast<std::size_t>(p - res.arrangements.data());
  return i < res.orbit_sizes.size() ? res.orbit_sizes[i] : 1;
}

}  // namespace

std::string patterns_side_by_side(const std::vector<const Pattern*>& patterns, const std::vector<std::string>& labels,
                                  std::size_t width) {
  std::string out;
  std::size_t i = 0;
  while (i < patterns.size()) {
    // Take as many pictures as fit in `width` columns (at least one).
    std::vector<std::vector<std::string>> block;
    std::vector<std::size_t> widths;
    std::size_t used = 0;
    while (i < patterns.size()) {
      auto pic = lines_of(patterns[i]->ascii());
      pic.insert(pic.begin(), labels[i]);
      std::size_t w = 0;
      for (const auto& l : pic) w = std::max(w, l.size());
      if (!block.empty() && used + w + 3 > width) break;
      used += w + 3;
      widths.push_back(w);
      block.push_back(std::move(pic));
      ++i;
    }
    std::size_t rows = 0;
    for (const auto& pic : block) rows = std::max(rows, pic.size());
    for (std::size_t row = 0; row < rows; ++row) {
      std::string line;
      for (std::size_t k = 0; k < block.size(); ++k) {
        const std::string cell = row < block[k].size() ? block[k][row] : "";
        line += cell + std::string(widths[k] - cell.size() + (k + 1 < block.size() ? 3 : 0), ' ');
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
    out += "\n";
  }
  return out;
}

std::string unique_report_text(const UniqueReport& r) {
  const auto& res = *r.result;
  std::string out;
  if (r.desired) out += fmt::format("pattern       {} ({} robots)\n", r.pattern_source, r.desired->size());
  out += fmt::format("layout        {}\n", r.layout->name());
  if (r.rules) out += fmt::format("behaviour     {}\n", r.rules->behaviour().label());
  out += fmt::format("S_static      {}\n", static_summary(r));
  out += fmt::format("robots        {}\n", r.robots);
  if (res.up_to_turns)
    out += fmt::format("arrangements  {}{} up to rotation and translation, no North ({} up to translation){}\n",
                       res.complete ? "" : "at least ", res.count, res.fixed_count,
                       r.desired ? (res.desired_found ? " (the desired pattern, in some turn, is one of them)"
                                                      : " (none is the desired pattern in any turn)")
                                 : "");
  else
    out += fmt::format("arrangements  {}{}{}\n", res.complete ? "" : "at least ", res.count,
                       r.desired ? (res.desired_found ? " (the desired pattern is one of them)" : " (none is the desired pattern)")
                                 : "");
  const std::uint64_t total_others = res.count - (res.desired_found ? 1 : 0);
  if (!res.complete) {
    out += fmt::format("outcome       undetermined: the search stopped early (--time-limit or --first); {}\n",
                       total_others > 0 ? "but a counter-example was found, so the desired pattern is NOT unique"
                                        : "no counter-example found so far");
    if (res.desired_found && total_others > 0) out += fmt::format("              (at least: {})\n", to_string(res.outcome));
    if (res.by_rows)
      out += "              the count by rows ran out of time: a longer --time-limit (or none) gives it exactly\n";
    else if (r.layout && row_count_unsupported(*r.layout, r.robots).empty())
      out += "              the exact count without visiting every arrangement: --method rows (docs/unique.md)\n";
  } else {
    out += fmt::format("outcome       {}\n", r.desired ? to_string(res.outcome) : "(no desired pattern given)");
  }
  if (res.by_rows) {
    out += fmt::format("count         by rows: {:.3f} s, {} row states, {} thread{}; the arrangements shown are the "
                       "first {} the search finds ({} nodes)\n",
                       res.row_seconds, res.row_states, r.threads, r.threads == 1 ? "" : "s", res.arrangements.size(),
                       res.nodes);
    if (res.up_to_turns && res.complete)
      out += fmt::format("              classes by Burnside's lemma: ({} + {} that a half turn keeps + 2 x {} that a "
                         "quarter turn keeps) / 4 = {}\n",
                         res.fixed_count, res.half_turn_symmetric, res.quarter_turn_symmetric, res.count);
    if (res.method_asked == CountMethod::automatic)
      out += fmt::format("              (chosen by --method auto: Knuth's estimate of the search is {:.3g} nodes, "
                         "{:.0f} or more; --method search visits every arrangement)\n",
                         res.estimated_nodes, kRowsFromNodes);
    const auto narrow = std::accumulate(res.by_width.begin(), res.by_width.end(), std::uint64_t{0});
    const auto wide = std::accumulate(res.wide_by_height.begin(), res.wide_by_height.end(), std::uint64_t{0});
    if (res.row_shorter_side)
      out += fmt::format("              split: {} at least as tall as wide, {} wider than tall (transposed)\n", narrow,
                         wide);
    else if (res.row_split_height >= static_cast<int>(r.robots))
      out += fmt::format("              split: {} at most {} wide, {} wider (transposed)\n", narrow,
                         res.row_split_width, wide);
    else if (res.row_split_height > 0)
      out += fmt::format("              split: {} at most {} wide, {} wider and at most {} tall (transposed), {} "
                         "wider and taller (by the search)\n",
                         narrow, res.row_split_width, wide, res.row_split_height, res.wide_and_tall);
  }
  else
    out += fmt::format("search        {:.3f} s, {} nodes, {} thread{}\n", res.seconds, res.nodes, r.threads,
                       r.threads == 1 ? "" : "s");
  const auto others = counter_examples(r);
  if (total_others > 0) {
    const std::size_t shown = std::min<std::size_t>(r.show, others.size());
    out += fmt::format("\n{} {}", r.desired ? "counter-examples" : "arrangements", total_others);
    if (shown == 0)
      out += " (--show K draws the first K; --format json lists them)";
    else if (shown < total_others)
      out += fmt::format(" (the first {} drawn; --show K for more, --format json lists them)", shown);
    out += "\n";
    if (shown > 0) {
      std::vector<const Pattern*> pics(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(shown));
      std::vector<std::string> labels;
      for (std::size_t i = 0; i < shown; ++i)
        labels.push_back(res.up_to_turns ? fmt::format("#{} (x{})", i + 1, orbit_of(res, pics[i]))
                                         : fmt::format("#{}", i + 1));
      if (res.up_to_turns) out += "(xK: the class holds K arrangements up to translation, its turns)\n";
      out += '\n';
      out += patterns_side_by_side(pics, labels);
    }
  }
  if (r.matrices) {
    out += '\n';
    out += matrices_text(*r.matrices);
  }
  return out;
}

namespace {

// A counter-example as the report lists it.
json counter_example_json(const UniqueSearchResult& res, const Pattern* p) {
  auto pj = pattern_json(*p);
  if (res.up_to_turns) pj["turns_in_class"] = orbit_of(res, p);
  return pj;
}

// Stands for the list in the document that write_unique_report_json streams (a string that no
// report holds: dump escapes the control characters).
constexpr const char* kListPlaceholder = "\x01counter-examples\x01";

// unique_report_json, with the first `listed` counter-examples; with `placeholder` the list is
// kListPlaceholder instead (its items are written one by one).
json report_json(const UniqueReport& r, std::size_t listed, bool placeholder) {
  const auto& res = *r.result;
  json j;
  if (r.desired) {
    j["pattern_file"] = r.pattern_source;
    j["desired_pattern"] = pattern_json(*r.desired);
  }
  if (r.rules) j["rules"] = rules_config_json(*r.rules);
  else j["layout"] = layout_json(*r.layout);
  json statics = {{"source", r.static_source}, {"count", r.statics->size()}};
  if (r.statics->size() <= 100000) statics["ids"] = r.statics->list();
  j["static_states"] = statics;
  j["robots"] = r.robots;
  j["count"] = res.count;
  j["up_to_turns"] = res.up_to_turns;
  j["arrangements_up_to_translation"] = res.fixed_count;
  j["desired_found"] = res.desired_found;
  j["complete"] = res.complete;
  // Settled even by an incomplete search: one counter-example is enough.
  j["not_unique"] = r.desired && res.count > (res.desired_found ? 1u : 0u);
  if (r.desired && res.complete) {
    j["outcome"] = to_string(res.outcome);
    j["outcome_id"] = outcome_id(res.outcome);
  } else {
    j["outcome"] = nullptr;
    j["outcome_id"] = nullptr;
  }
  const auto others = counter_examples(r);
  const std::size_t n = std::min(listed, others.size());
  j["counter_examples_total"] = res.count - (res.desired_found ? 1 : 0);
  j["counter_examples_listed"] = n;
  if (placeholder) {
    j["counter_examples"] = kListPlaceholder;
  } else {
    json list = json::array();
    for (std::size_t i = 0; i < n; ++i) list.push_back(counter_example_json(res, others[i]));
    j["counter_examples"] = std::move(list);
  }
  j["search"] = {{"seconds", res.seconds}, {"nodes", res.nodes}, {"threads", r.threads}};
  j["search"]["method"] = res.up_to_turns ? (res.by_root_class ? "root class" : "leaf filter") : "search";
  j["search"]["method_asked"] = to_string(res.method_asked);
  // --method auto: Knuth's estimate of the search's nodes that chose the method (null: none made).
  j["search"]["estimated_nodes"] = res.estimated_nodes >= 0 ? json(res.estimated_nodes) : json();
  if (res.by_rows) {
    // The count by rows; the listed arrangements come from a search stopped once it had them.
    j["search"]["method"] = "rows";
    j["search"]["row_states"] = res.row_states;
    j["search"]["row_seconds"] = res.row_seconds;
    j["search"]["split_width"] = res.row_split_width;
    j["search"]["split_height"] = res.row_split_height;
    j["search"]["shorter_side"] = res.row_shorter_side;
    j["search"]["by_width"] = res.by_width;  // [w], w <= split_width: the arrangements w columns wide
    // [h], h <= split_height: those wider than split_width, h rows tall (counted transposed)
    j["search"]["wide_by_height"] = res.wide_by_height;
    j["search"]["wide_and_tall"] = res.wide_and_tall;  // wider and taller than the split: by the search
    if (res.up_to_turns) {
      // The classes by Burnside's lemma: count = (arrangements_up_to_translation + half + 2 quarter) / 4.
      j["search"]["half_turn_symmetric"] = res.half_turn_symmetric;
      j["search"]["quarter_turn_symmetric"] = res.quarter_turn_symmetric;
    }
  }
  if (r.matrices) j["matrices"] = matrices_json(*r.matrices);
  return j;
}

}  // namespace

nlohmann::json unique_report_json(const UniqueReport& r, std::size_t listed) { return report_json(r, listed, false); }

void write_unique_report_json(const UniqueReport& r, std::size_t listed, const std::function<void(std::string_view)>& write) {
  const std::string head = report_json(r, listed, true).dump(2);
  const std::string mark = json(kListPlaceholder).dump();
  const std::size_t at = head.find(mark);
  write(std::string_view(head).substr(0, at));
  // As dump(2) writes an array of objects at the first level: each item's own dump(2) indented
  // by four spaces, the closing bracket by two (tested against dump(2) of the whole document).
  const auto list = counter_examples(r);
  const std::size_t n = std::min(listed, list.size());
  if (n == 0) {
    write("[]");
  } else {
    write("[\n");
    for (std::size_t i = 0; i < n; ++i) {
      std::string item = counter_example_json(*r.result, list[i]).dump(2);
      std::string out = "    ";
      out.reserve(item.size() + item.size() / 8 + 8);
      for (char c : item) {
        out += c;
        if (c == '\n') out += "    ";
      }
      out += i + 1 < n ? ",\n" : "\n";
      write(out);
    }
    write("  ]");
  }
  write(std::string_view(head).substr(at + mark.size()));
}

json subtree_result_json(std::size_t index, const SubtreeResult& r) {
  json arrangements = json::array();
  for (const auto& p : r.arrangements) arrangements.push_back(core::cells_json(p.cells()));
  return {{"task", index},
          {"count", r.count},
          {"fixed_count", r.fixed_count},
          {"nodes", r.nodes},
          {"desired_found", r.desired_found},
          {"arrangements", arrangements},
          {"orbit_sizes", r.orbit_sizes}};
}

std::optional<SubtreeResult> subtree_result_from_json(const json& j, std::size_t& index) {
  try {
    SubtreeResult r;
    index = j.at("task").get<std::size_t>();
    r.count = j.at("count").get<std::uint64_t>();
    r.fixed_count = j.at("fixed_count").get<std::uint64_t>();
    r.nodes = j.at("nodes").get<std::uint64_t>();
    r.desired_found = j.at("desired_found").get<bool>();
    for (const auto& a : j.at("arrangements")) {
      auto cells = core::cells_from_json(a);
      if (!cells) return std::nullopt;
      r.arrangements.emplace_back(std::move(*cells));
    }
    r.orbit_sizes = j.at("orbit_sizes").get<std::vector<int>>();
    if (r.orbit_sizes.size() != r.arrangements.size()) return std::nullopt;
    return r;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

}  // namespace swarmform::unique
