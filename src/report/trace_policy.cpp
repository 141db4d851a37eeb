#include "report/trace_policy.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <fmt/format.h>

#include "core/pattern.hpp"
#include "support/input_error.hpp"

namespace swarmform::report {

using core::Cell;
using core::CellHash;
using core::State;
using nlohmann::json;

namespace {

double round6(double v) { return std::round(v * 1e6) / 1e6; }

}  // namespace

json trace_policy_json(const sim::Trace& t, const rules::RuleSet& rules, const rules::Policy& policy,
                       const std::string& source) {
  std::size_t non_uniform = 0;
  for (State s : policy.states()) non_uniform += !policy.uniform_at(s);
  json rows = json::object();
  auto note_row = [&](State s) {
    const std::string key = std::to_string(s);
    if (rows.contains(key)) return;
    json row = json::array();
    const auto& acts = policy.actions(s);
    for (std::size_t j = 0; j < acts.size(); ++j)
      row.push_back({acts[j], rules.actions().label(acts[j]), round6(policy.probabilities(s)[j]),
                     round6(1.0 / static_cast<double>(acts.size()))});
    rows[key] = row;
  };
  json d = {{"source", source}, {"nonUniform", non_uniform}};
  const auto& layout = rules.layout();
  if (t.kind == "grid") {
    std::vector<Cell> pos = t.start;
    std::unordered_set<Cell, CellHash> occupied(pos.begin(), pos.end());
    json moves = json::array();
    for (const auto& m : t.moves) {
      const State s = core::state_at(layout, occupied, m.from);
      int action = m.action;
      if (action < 0) {
        const auto& mv = rules.actions().moves();
        const core::Offset delta{m.to.x - m.from.x, m.to.y - m.from.y};
        const auto it = std::find(mv.begin(), mv.end(), delta);
        if (it == mv.end())
          throw support::InputError(fmt::format("{}: a move of robot {} from ({}, {}) to ({}, {}) is not an action of "
                                                "the action space {}",
                                                t.source, m.robot, m.from.x, m.from.y, m.to.x, m.to.y,
                                                rules.actions().name()));
        action = static_cast<int>(it - mv.begin());
      }
      const auto& acts = policy.actions(s);
      if (std::find(acts.begin(), acts.end(), action) == acts.end()) {
        moves.push_back({s, -1, nullptr});
      } else {
        note_row(s);
        moves.push_back({s, action, round6(policy.probability(s, action))});
      }
      occupied.erase(m.from);
      occupied.insert(m.to);
      pos[m.robot] = m.to;
    }
    d["moves"] = moves;
  } else {
    json acting = json::array();
    for (const auto& f : t.frames) {
      json now = json::array();
      for (std::size_t i = 0; i < f.acting.size() && i < f.state.size(); ++i)
        if (f.acting[i]) {
          now.push_back({i, f.state[i]});
          if (!policy.actions(f.state[i]).empty()) note_row(f.state[i]);
        }
      acting.push_back(now);
    }
    d["acting"] = acting;
  }
  d["rows"] = rows;
  return d;
}

}  // namespace swarmform::report
