#include "report/json_read.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace swarmform {

using nlohmann::json;

std::optional<std::vector<Cell>> cells_from_json(const json& j) {
  if (!j.is_array()) return std::nullopt;
  std::vector<Cell> cells;
  cells.reserve(j.size());
  for (const auto& c : j) {
    if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer()) return std::nullopt;
    cells.push_back({c[0].get<int>(), c[1].get<int>()});
  }
  return cells;
}

Layout layout_from_json(const json& j, const std::string& where) {
  try {
    if (j.is_string()) return Layout::parse(j.get<std::string>());
    if (j.is_object()) {
      if (j.contains("links")) {
        auto links = cells_from_json(j["links"]);
        if (!links || links->empty()) throw InputError(fmt::format("{}: layout links are not a list of [dx,dy]", where));
        const std::string name = j.value("name", std::string("offsets"));
        // A built-in name gives the built-in layout (same offsets, its own action space).
        try {
          Layout named = Layout::parse(name);
          if (named.offsets() == *links) return named;
        } catch (const InputError&) {
        }
        return Layout::from_offsets(*links, name);
      }
      if (j.contains("name") && j["name"].is_string()) return Layout::parse(j["name"].get<std::string>());
    }
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  }
  throw InputError(fmt::format("{}: 'layout' is neither a layout name nor a layout object", where));
}

Behaviour behaviour_from_json(const json& j, const std::string& where) {
  try {
    if (j.is_string()) return Behaviour::from_preset(j.get<std::string>());
    if (!j.is_object()) throw InputError("'behaviour' is neither a preset name nor an object");
    const std::string preset = j.value("preset", std::string("baseline"));
    Behaviour b = Behaviour::from_preset(preset == "imported" ? std::string("baseline") : preset);
    if (j.contains("no_repeat")) b.no_repeat = j["no_repeat"].get<bool>();
    if (j.contains("max_neighbours")) {
      if (j["max_neighbours"].is_null())
        b.max_neighbours.reset();
      else
        b.max_neighbours = j["max_neighbours"].get<int>();
    }
    if (j.contains("require_cardinal")) b.require_cardinal = j["require_cardinal"].get<bool>();
    if (j.contains("exempt")) {
      if (j["exempt"].is_null())
        b.exempt.reset();
      else
        b.exempt = j["exempt"].get<std::vector<State>>();
    }
    return b;
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", where, e.what()));
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: malformed behaviour ({})", where, e.what()));
  }
}

}  // namespace swarmform
