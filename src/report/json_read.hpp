#pragma once
// Reading back the JSON forms of json_common (layout, behaviour) and simple shapes (cells),
// for pages built from JSON documents and trace headers.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cell.hpp"
#include "core/layout.hpp"
#include "rules/behaviour.hpp"

namespace swarmform {

// A layout from its name ("moore") or from layout_json ({"name":..,"links":[[dx,dy],..]}).
// Throws InputError naming `where` when it is neither.
Layout layout_from_json(const nlohmann::json& j, const std::string& where);
// A behaviour from a preset name or from behaviour_json (preset, then each rule field given).
Behaviour behaviour_from_json(const nlohmann::json& j, const std::string& where);
// [[x,y],...] as cells; nullopt when j has another shape.
std::optional<std::vector<Cell>> cells_from_json(const nlohmann::json& j);

}  // namespace swarmform
