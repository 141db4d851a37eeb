#include "report/trace_classes.hpp"

#include <unordered_set>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "core/pattern.hpp"
#include "rules/rules_json.hpp"
#include "support/input_error.hpp"

namespace swarmform::report {

using support::InputError;
using core::ActionSpace;
using core::Cell;
using core::CellHash;
using core::Layout;
using core::Pattern;
using core::State;
using core::cells_from_json;
using core::layout_from_json;
using core::state_at;
using rules::Behaviour;
using rules::RuleSet;
using rules::StateClass;
using rules::behaviour_from_json;
using sim::Trace;

using nlohmann::json;

char class_code(const RuleSet& rules, State s) {
  if (s == 0) return 'n';
  switch (rules.state_class(s)) {
    case StateClass::desired: return 'd';
    case StateClass::blocked: return 'b';
    case StateClass::active: return 'a';
  }
  return 'n';
}

RuleSet rules_for_trace(const Trace& t) {
  const json& h = t.header;
  const std::string where = t.source + ": header";
  const json config = h.value("config", json::object());
  json layout_j = h.contains("layout") ? h["layout"] : config.value("layout", json("moore"));
  const Layout layout = layout_from_json(layout_j, where);
  Behaviour behaviour;
  if (h.contains("behaviour"))
    behaviour = behaviour_from_json(h["behaviour"], where);
  else if (config.contains("behaviour"))
    behaviour = behaviour_from_json(config["behaviour"], where);
  else if (config.contains("variant"))
    behaviour = behaviour_from_json(config["variant"], where);
  else
    behaviour = Behaviour::from_preset(t.kind == "continuous" ? "alt4" : "baseline");
  std::vector<State> desired;
  if (h.contains("desired")) {
    try {
      desired = h["desired"].get<std::vector<State>>();
    } catch (const json::exception&) {
      throw InputError(where + ": \"desired\" is not a list of state ids");
    }
  } else {
    auto cells = h.contains("pattern") ? cells_from_json(h["pattern"]) : std::nullopt;
    if (!cells || cells->empty()) throw InputError(where + ": neither \"desired\" nor a \"pattern\" of cells");
    try {
      desired = Pattern(*cells).desired_states(layout);
    } catch (const std::invalid_argument&) {
      throw InputError(where + ": the pattern holds a cell twice");
    }
  }
  for (State s : desired)
    if (s == 0 || s > layout.full_mask())
      throw InputError(fmt::format("{}: desired state {} is not a state of layout {}", where, s, layout.name()));
  return RuleSet(layout, ActionSpace::for_layout(layout), desired, behaviour);
}

TraceClasses classify_trace(const Trace& t, const RuleSet& rules) {
  TraceClasses out;
  out.rules_label = fmt::format("{}, {}", rules.layout().name(), rules.behaviour().label());
  const Layout& L = rules.layout();
  if (t.kind == "grid") {
    std::vector<Cell> pos = t.start;
    std::unordered_set<Cell, CellHash> occupied(pos.begin(), pos.end());
    std::string codes(pos.size(), 'n');
    auto classify_all = [&] {
      for (std::size_t i = 0; i < pos.size(); ++i) codes[i] = class_code(rules, state_at(L, occupied, pos[i]));
    };
    classify_all();
    out.per_frame.push_back(codes);
    const int reach = L.reach();
    for (const auto& m : t.moves) {
      occupied.erase(m.from);
      occupied.insert(m.to);
      pos[m.robot] = m.to;
      // Only robots near the old or the new cell can change state.
      for (std::size_t i = 0; i < pos.size(); ++i) {
        const Cell a = pos[i] - m.from, b = pos[i] - m.to;
        if ((std::abs(a.x) <= reach && std::abs(a.y) <= reach) || (std::abs(b.x) <= reach && std::abs(b.y) <= reach))
          codes[i] = class_code(rules, state_at(L, occupied, pos[i]));
      }
      out.per_frame.push_back(codes);
    }
  } else {
    for (const auto& f : t.frames) {
      std::string codes(t.robots, 'n');
      if (!f.state.empty())
        for (std::size_t i = 0; i < t.robots; ++i) {
          if (f.state[i] > L.full_mask())
            throw InputError(fmt::format("{}: state {} at t = {} is not a state of layout {}", t.source, f.state[i],
                                         f.t, L.name()));
          codes[i] = class_code(rules, f.state[i]);
        }
      out.per_frame.push_back(codes);
    }
  }
  return out;
}

}  // namespace swarmform::report
