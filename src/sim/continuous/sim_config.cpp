#include "sim/continuous/sim_config.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/core_json.hpp"
#include "rules/behaviour.hpp"
#include "rules/rule_spec.hpp"
#include "support/input_error.hpp"

namespace swarmform::sim::continuous {

using support::InputError;
using core::cells_json;
using rules::Behaviour;

using nlohmann::json;

namespace {

double number(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_number()) throw InputError(fmt::format("{}: \"{}\" must be a number, not {}", where, key, j.dump()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(fmt::format("{}: \"{}\" must be finite", where, key));
  return v;
}

int integer(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_number_integer()) throw InputError(fmt::format("{}: \"{}\" must be a whole number, not {}", where, key, j.dump()));
  const auto v = j.get<long long>();
  if (v < 1 || v > 100000000) throw InputError(fmt::format("{}: \"{}\" must be between 1 and 1e8", where, key));
  return static_cast<int>(v);
}

std::string text(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_string()) throw InputError(fmt::format("{}: \"{}\" must be a string, not {}", where, key, j.dump()));
  return j.get<std::string>();
}

void require(bool ok, const std::string& where, const std::string& key, const std::string& what) {
  if (!ok) throw InputError(fmt::format("{}: \"{}\" {}", where, key, what));
}

PlacementConfig placement_from_json(const json& j, const std::string& where, PlacementConfig p) {
  if (!j.is_object()) throw InputError(fmt::format("{}: \"placement\" must be an object", where));
  for (auto& [key, value] : j.items()) {
    const std::string k = "placement." + key;
    if (key == "kind") p.kind = text(value, k, where);
    else if (key == "sigma") p.sigma = number(value, k, where);
    else if (key == "min_spacing") p.min_spacing = number(value, k, where);
    else if (key == "disc_radius") p.disc_radius = number(value, k, where);
    else if (key == "disc_radius_per_sqrt_robot") p.disc_radius_per_sqrt_robot = number(value, k, where);
    else if (key == "connect_range") p.connect_range = number(value, k, where);
    else if (key == "max_redraws") p.max_redraws = integer(value, k, where);
    else if (key == "file") p.file = text(value, k, where);
    else if (key == "jitter") p.jitter = number(value, k, where);
    else if (key == "cells") {
      if (!value.is_array()) throw InputError(fmt::format("{}: \"{}\" must be a list of [x, y]", where, k));
      p.cells.clear();
      for (auto& c : value) {
        if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer())
          throw InputError(fmt::format("{}: \"{}\": {} is not an [x, y] pair of whole numbers", where, k, c.dump()));
        p.cells.push_back({c[0].get<int>(), c[1].get<int>()});
      }
    } else {
      throw InputError(fmt::format("{}: unknown key \"{}\" (see swarmform sim --print-config)", where, k));
    }
  }
  return p;
}

}  // namespace

json SimConfig::to_json() const {
  json p = {{"kind", placement.kind},
            {"sigma", placement.sigma},
            {"min_spacing", placement.min_spacing},
            {"disc_radius", placement.disc_radius},
            {"disc_radius_per_sqrt_robot", placement.disc_radius_per_sqrt_robot},
            {"connect_range", placement.connect_range},
            {"max_redraws", placement.max_redraws},
            {"file", placement.file},
            {"cells", cells_json(placement.cells)},
            {"jitter", placement.jitter}};
  return {{"rho_sensor", rho_sensor},
          {"rho_des", rho_des},
          {"rho_safe", rho_safe},
          {"t_adj1", t_adj1},
          {"t_adj2", t_adj2},
          {"k_r", k_r},
          {"k_a", k_a},
          {"v_action", v_action},
          {"v_b", v_b},
          {"beta_des_deg", beta_des_deg},
          {"variant", variant},
          {"exempt", exempt},
          {"k_v", k_v},
          {"v_max", v_max},
          {"controller_rate_hz", controller_rate_hz},
          {"controller_rate_spread", controller_rate_spread},
          {"controller_jitter", controller_jitter},
          {"action_tolerance", action_tolerance},
          {"dt", dt},
          {"t_settle", t_settle},
          {"separation_check_interval", separation_check_interval},
          {"formed_criterion", formed_criterion},
          {"formed_tolerance", formed_tolerance},
          {"collision_radius", collision_radius},
          {"time_limit", time_limit},
          {"frame_interval", frame_interval},
          {"forensics_window", forensics_window},
          {"placement", p},
          {"profile", profile},
          {"dynamics", dynamics},
          {"saturation", saturation},
          {"alignment_set", alignment_set},
          {"alignment_mean", alignment_mean},
          {"rho_align_nearest", rho_align_nearest},
          {"motion_check", motion_check},
          {"state_north_overflow", state_north_overflow},
          {"action_timing", action_timing},
          {"slot_period", slot_period},
          {"slot_window", slot_window},
          {"slot_reset", slot_reset},
          {"slot_backoff", slot_backoff},
          {"action_kind", action_kind},
          {"push_gain", push_gain},
          {"push_duration", push_duration},
          {"action_clearance", action_clearance},
          {"link_guard", link_guard},
          {"rho_align_far", rho_align_far},
          {"keep_links", keep_links},
          {"range_barrier_gain", range_barrier_gain},
          {"range_barrier_start", range_barrier_start},
          {"noise_range_sd", noise_range_sd},
          {"noise_bearing_sd_deg", noise_bearing_sd_deg},
          {"noise_miss_probability", noise_miss_probability},
          {"noise_acting_flip_probability", noise_acting_flip_probability}};
}

static bool boolean(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_boolean()) throw InputError(fmt::format("{}: \"{}\" must be true or false, not {}", where, key, j.dump()));
  return j.get<bool>();
}

SimConfig SimConfig::from_json(const json& j, const std::string& where, SimConfig c) {
  if (!j.is_object()) throw InputError(fmt::format("{}: the configuration must be a JSON object", where));
  // A profile is the base the other keys override, wherever it stands in the object.
  if (auto it = j.find("profile"); it != j.end()) {
    const std::string name = text(*it, "profile", where);
    try {
      c = sim_profile(name);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: \"profile\": {}", where, e.what()));
    }
  }
  for (auto& item : j.items()) {
    // Not a structured binding: lambdas cannot capture those before clang 16 (the fuzz build).
    const std::string& key = item.key();
    const json& value = item.value();
    auto num = [&](double& field) { field = number(value, key, where); };
    auto word = [&](std::string& field) { field = text(value, key, where); };
    if (key == "profile") continue;
    else if (key == "dynamics") word(c.dynamics);
    else if (key == "saturation") word(c.saturation);
    else if (key == "alignment_set") word(c.alignment_set);
    else if (key == "alignment_mean") c.alignment_mean = boolean(value, key, where);
    else if (key == "rho_align_nearest") num(c.rho_align_nearest);
    else if (key == "motion_check") word(c.motion_check);
    else if (key == "state_north_overflow") c.state_north_overflow = boolean(value, key, where);
    else if (key == "action_timing") word(c.action_timing);
    else if (key == "slot_period") num(c.slot_period);
    else if (key == "slot_window") num(c.slot_window);
    else if (key == "slot_reset") num(c.slot_reset);
    else if (key == "slot_backoff") num(c.slot_backoff);
    else if (key == "action_kind") word(c.action_kind);
    else if (key == "push_gain") num(c.push_gain);
    else if (key == "push_duration") num(c.push_duration);
    else if (key == "action_clearance") c.action_clearance = boolean(value, key, where);
    else if (key == "link_guard") num(c.link_guard);
    else if (key == "rho_align_far") num(c.rho_align_far);
    else if (key == "keep_links") num(c.keep_links);
    else if (key == "range_barrier_gain") num(c.range_barrier_gain);
    else if (key == "range_barrier_start") num(c.range_barrier_start);
    else if (key == "noise_range_sd") num(c.noise_range_sd);
    else if (key == "noise_bearing_sd_deg") num(c.noise_bearing_sd_deg);
    else if (key == "noise_miss_probability") num(c.noise_miss_probability);
    else if (key == "noise_acting_flip_probability") num(c.noise_acting_flip_probability);
    else if (key == "exempt") word(c.exempt);
    else if (key == "rho_sensor") num(c.rho_sensor);
    else if (key == "rho_des") num(c.rho_des);
    else if (key == "rho_safe") num(c.rho_safe);
    else if (key == "t_adj1") num(c.t_adj1);
    else if (key == "t_adj2") num(c.t_adj2);
    else if (key == "k_r") num(c.k_r);
    else if (key == "k_a") num(c.k_a);
    else if (key == "v_action") num(c.v_action);
    else if (key == "v_b") num(c.v_b);
    else if (key == "k_v") num(c.k_v);
    else if (key == "v_max") num(c.v_max);
    else if (key == "controller_rate_hz") num(c.controller_rate_hz);
    else if (key == "controller_rate_spread") num(c.controller_rate_spread);
    else if (key == "controller_jitter") num(c.controller_jitter);
    else if (key == "action_tolerance") num(c.action_tolerance);
    else if (key == "dt") num(c.dt);
    else if (key == "separation_check_interval") num(c.separation_check_interval);
    else if (key == "t_settle") num(c.t_settle);
    else if (key == "formed_criterion") word(c.formed_criterion);
    else if (key == "formed_tolerance") num(c.formed_tolerance);
    else if (key == "collision_radius") num(c.collision_radius);
    else if (key == "time_limit") num(c.time_limit);
    else if (key == "frame_interval") num(c.frame_interval);
    else if (key == "forensics_window") num(c.forensics_window);
    else if (key == "variant") c.variant = text(value, key, where);
    else if (key == "beta_des_deg") {
      if (!value.is_array() || value.empty())
        throw InputError(fmt::format("{}: \"beta_des_deg\" must be a non-empty list of degrees", where));
      c.beta_des_deg.clear();
      for (auto& b : value) c.beta_des_deg.push_back(number(b, key, where));
    } else if (key == "placement") {
      c.placement = placement_from_json(value, where, c.placement);
    } else {
      throw InputError(fmt::format("{}: unknown key \"{}\" (see swarmform sim --print-config)", where, key));
    }
  }
  c.validate(where);
  return c;
}

SimConfig SimConfig::defaults() { return SimConfig{}; }

const std::vector<std::string>& sim_profile_names() {
  static const std::vector<std::string> names{"robust", "paper", "swarmulator-si"};
  return names;
}

SimConfig sim_profile(const std::string& name) {
  SimConfig c;
  if (name == "paper") return c;
  if (name == "swarmulator-si") {
    // The authors' simulator (docs/sim.md lists each value and where it was read).
    c.profile = name;
    c.controller_rate_hz = 30;
    c.controller_rate_spread = 0.02;
    c.controller_jitter = 0.1;
    c.dynamics = "stepped";
    c.k_v = 15;
    c.v_max = 1;
    c.saturation = "per_axis";
    c.alignment_set = "state";
    c.alignment_mean = true;
    c.rho_align_nearest = 0.9;
    c.motion_check = "state";
    c.state_north_overflow = true;
    c.separation_check_interval = 1.0;  // their logger's connectivity check, once a second
    c.action_timing = "slots";
    c.action_kind = "push";
    c.action_clearance = false;
    c.placement.kind = "gaussian";
    c.placement.sigma = 0.5;
    c.placement.min_spacing = 0.2;  // point robots of the authors may overlap at the start; ours would collide
    c.placement.connect_range = 0;  // connected within rho_sensor
    return c;
  }
  if (name == "robust") {
    // swarmform's default (docs/sim.md, "The default model"): the authors' mechanisms, rules
    // whose moves keep the local group in one N/E/S/W piece, exempt until the pattern is
    // unique, and the two safeguards that measurably keep links inside the sensing range.
    c = sim_profile("swarmulator-si");
    c.profile = name;
    c.variant = "alt4c";
    c.exempt = "auto";
    c.state_north_overflow = false;  // a quirk of their code, not a mechanism worth keeping
    c.separation_check_interval = 0;  // every world step: stricter than their logger
    c.keep_links = 1.55;
    c.range_barrier_gain = 1.0;
    c.range_barrier_start = 1.45;
    return c;
  }
  std::string list;
  for (auto& n : sim_profile_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("unknown profile \"{}\" (profiles: {})", name, list));
}

SimConfig SimConfig::from_json(const json& j, const std::string& where) { return from_json(j, where, SimConfig{}); }

void SimConfig::validate(const std::string& where) const {
  auto positive = [&](double v, const char* key) { require(v > 0, where, key, "must be > 0"); };
  positive(rho_sensor, "rho_sensor");
  positive(rho_des, "rho_des");
  require(rho_safe >= 0, where, "rho_safe", "must be >= 0");
  require(t_adj1 >= 0, where, "t_adj1", "must be >= 0");
  require(t_adj2 >= 0, where, "t_adj2", "must be >= 0");
  positive(k_r, "k_r");
  positive(k_a, "k_a");
  positive(v_action, "v_action");
  require(v_b >= 0, where, "v_b", "must be >= 0");
  positive(k_v, "k_v");
  positive(v_max, "v_max");
  positive(controller_rate_hz, "controller_rate_hz");
  require(controller_rate_spread >= 0 && controller_rate_spread < 1, where, "controller_rate_spread", "must be in [0, 1)");
  require(controller_jitter >= 0 && controller_jitter < 1, where, "controller_jitter", "must be in [0, 1)");
  positive(action_tolerance, "action_tolerance");
  positive(dt, "dt");
  require(dt <= 1, where, "dt", "must be at most 1 s");
  require(separation_check_interval == 0 || (separation_check_interval >= dt && separation_check_interval <= 3600), where,
          "separation_check_interval", "must be 0 (every world step) or between dt and 3600 s");
  require(t_settle >= 0, where, "t_settle", "must be >= 0");
  require(collision_radius >= 0, where, "collision_radius", "must be >= 0");
  positive(time_limit, "time_limit");
  require(frame_interval >= dt, where, "frame_interval", "must be at least dt");
  require(forensics_window >= 0 && forensics_window <= 600, where, "forensics_window", "must be in [0, 600] s");
  // The equilibrium v_r(rho) = 0 needs the sigmoid to reach k_r / rho for both distances.
  require(k_r <= rho_des, where, "k_r",
          fmt::format("must be at most rho_des ({}) so that v_r(rho_des) = 0 has a solution", rho_des));
  require(rho_sensor > std::sqrt(2.0) * rho_des, where, "rho_sensor",
          "must exceed sqrt(2) * rho_des so that diagonal neighbours are seen");
  std::set<double> allowed{0, 45, 90, 135};
  for (double b : beta_des_deg)
    require(allowed.count(b) > 0, where, "beta_des_deg", fmt::format("holds {}: only 0, 45, 90 and 135 are lattice bearings", b));
  try {
    (void)Behaviour::from_preset(variant);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: \"variant\": {}", where, e.what()));
  }
  require(placement.kind == "random" || placement.kind == "pattern" || placement.kind == "gaussian", where, "placement.kind",
          "must be \"random\", \"gaussian\" or \"pattern\"");
  positive(placement.sigma, "placement.sigma");
  auto one_of = [&](const std::string& v, const char* key, std::initializer_list<const char*> allowed) {
    std::string list;
    for (const char* a : allowed) {
      if (v == a) return;
      list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", a);
    }
    require(false, where, key, fmt::format("is \"{}\"; it must be one of {}", v, list));
  };
  one_of(dynamics, "dynamics", {"continuous", "stepped"});
  one_of(formed_criterion, "formed_criterion", {"positions", "states"});
  require(formed_tolerance > 0 && formed_tolerance < 0.5 * rho_des, where, "formed_tolerance", "must be in (0, rho_des / 2)");
  one_of(saturation, "saturation", {"length", "per_axis"});
  one_of(alignment_set, "alignment_set", {"all", "state"});
  one_of(motion_check, "motion_check", {"all", "state"});
  one_of(action_timing, "action_timing", {"paper", "slots"});
  one_of(action_kind, "action_kind", {"target", "push"});
  require(rho_align_nearest >= 0 && rho_align_nearest < rho_sensor, where, "rho_align_nearest", "must be in [0, rho_sensor)");
  positive(slot_period, "slot_period");
  require(slot_window > 0 && slot_window <= slot_period, where, "slot_window", "must be in (0, slot_period]");
  require(slot_reset >= 0 && slot_reset < slot_period, where, "slot_reset", "must be in [0, slot_period)");
  require(slot_backoff >= 0 && slot_reset - slot_backoff >= slot_window, where, "slot_backoff",
          "must be in [0, slot_reset - slot_window] (a back-off never lands in the window)");
  positive(push_gain, "push_gain");
  require(rho_align_far >= 0 && rho_align_far < rho_sensor, where, "rho_align_far", "must be in [0, rho_sensor) (0: off)");
  require(link_guard >= 0 && link_guard < rho_sensor, where, "link_guard", "must be in [0, rho_sensor) (0: off)");
  require(keep_links == 0 || (keep_links > std::sqrt(2.0) * rho_des && keep_links < rho_sensor), where, "keep_links",
          "must be 0 (off) or between sqrt(2) rho_des and rho_sensor");
  require(range_barrier_gain >= 0, where, "range_barrier_gain", "must be >= 0 (0: off)");
  require(range_barrier_start > std::sqrt(2.0) * rho_des && range_barrier_start < rho_sensor, where,
          "range_barrier_start", "must be between sqrt(2) rho_des and rho_sensor");
  if (!exempt.empty() && exempt != "auto" && exempt != "default") {
    try {
      (void)rules::parse_state_ids(exempt, "exempt");
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: \"exempt\": {} (or \"auto\", \"default\", \"\")", where, e.what()));
    }
  }
  positive(push_duration, "push_duration");
  // Written as !(v >= 0) so that a NaN (possible from code, not from JSON) fails too.
  require(!(noise_range_sd < 0) && std::isfinite(noise_range_sd), where, "noise_range_sd", "must be a finite number >= 0 (m)");
  require(!(noise_bearing_sd_deg < 0) && std::isfinite(noise_bearing_sd_deg) && noise_bearing_sd_deg <= 180, where,
          "noise_bearing_sd_deg", "must be in [0, 180] degrees");
  require(noise_miss_probability >= 0 && noise_miss_probability <= 1, where, "noise_miss_probability",
          "must be a probability in [0, 1]");
  require(noise_acting_flip_probability >= 0 && noise_acting_flip_probability <= 1, where,
          "noise_acting_flip_probability", "must be a probability in [0, 1]");
  // The stepped update v <- k_v h (v_cmd - v) stays bounded only for k_v h < 1.
  if (dynamics == "stepped")
    require(k_v / controller_rate_hz < 1, where, "k_v",
            fmt::format("must be below controller_rate_hz ({}) with dynamics \"stepped\" (k_v h < 1)", controller_rate_hz));
  require(placement.min_spacing >= 0, where, "placement.min_spacing", "must be >= 0");
  require(placement.min_spacing < rho_sensor, where, "placement.min_spacing", "must be below rho_sensor");
  require(placement.connect_range >= 0 && placement.connect_range <= rho_sensor, where, "placement.connect_range",
          "must be in [0, rho_sensor]");
  require(placement.disc_radius >= 0, where, "placement.disc_radius", "must be >= 0");
  positive(placement.disc_radius_per_sqrt_robot, "placement.disc_radius_per_sqrt_robot");
  require(placement.jitter >= 0, where, "placement.jitter", "must be >= 0");
  if (placement.kind == "pattern")
    require(!placement.cells.empty() || !placement.file.empty(), where, "placement.file", "is needed for placement kind \"pattern\"");
}

const std::vector<std::pair<std::string, std::string>>& sim_config_documentation() {
  static const std::vector<std::pair<std::string, std::string>> doc{
      {"rho_sensor", "m, sensing range (paper: 1.6)"},
      {"rho_des", "m, desired distance on N/E/S/W bearings; diagonals use sqrt(2) rho_des (paper: 1)"},
      {"rho_safe", "m, a neighbour this near stops an action and is the only one aligned to (paper: 0.3)"},
      {"t_adj1", "s, a robot acts only after no neighbour has acted for this long (paper: 2)"},
      {"t_adj2", "s, alignment after an action, completed or interrupted (paper: 9)"},
      {"k_r", "repulsion gain of v_r (paper: 1)"},
      {"k_a", "attraction gain of v_r (paper: 5)"},
      {"v_action", "m/s, speed of an action (paper: 1)"},
      {"v_b", "m/s, bearing alignment gain (paper: 10)"},
      {"beta_des_deg", "allowed bearings in degrees, modulo 180, subset of 0,45,90,135 (paper: all four)"},
      {"variant", "behaviour preset of the rules: baseline, alt1..alt4, alt4c (paper: alt4)"},
      {"exempt", "exemption list of the rules: \"\" (the variant's), none, auto (grown until the pattern is unique) or ids"},
      {"k_v", "1/s, velocity tracking gain: dv/dt = k_v (v_cmd - v)"},
      {"v_max", "m/s, the commanded velocity is scaled down to this length"},
      {"controller_rate_hz", "mean controller rate"},
      {"controller_rate_spread", "each robot's own rate is uniform in rate*(1 +- spread)"},
      {"controller_jitter", "each controller period is uniform in period*(1 +- jitter)"},
      {"action_tolerance", "m, an action is complete when the robot is this near its lattice point (or has passed it)"},
      {"dt", "s, world step: trial ends, smallest distance and frames are evaluated every step"},
      {"separation_check_interval", "s between the checks that end a trial as separated (0: every world step; the authors' simulator: 1)"},
      {"t_settle", "s, the formed condition must hold this long"},
      {"formed_criterion", "positions (states desired, none acting, and the positions the pattern within formed_tolerance) or states (sensed states only)"},
      {"formed_tolerance", "m, largest deviation of a pattern link from 1 m / sqrt(2) m for formed (positions)"},
      {"collision_radius", "m, two robots nearer than this end the trial as a collision"},
      {"time_limit", "s of simulated time before the trial ends as time_limit"},
      {"frame_interval", "s of simulated time between trace frames (--trace)"},
      {"forensics_window", "s of history kept to describe a separation (the broken link's length, who acted); 0: none"},
      {"placement.kind", "random (scattered in a disc), gaussian (normal coordinates), both redrawn until connected; or pattern (lattice points of a file)"},
      {"placement.sigma", "m, deviation of each start coordinate (gaussian)"},
      {"placement.min_spacing", "m, smallest start distance between robots (random)"},
      {"placement.disc_radius", "m, radius of the start disc; 0: sqrt(N) * disc_radius_per_sqrt_robot"},
      {"placement.disc_radius_per_sqrt_robot", "m, see disc_radius"},
      {"placement.connect_range", "m, random starts are redrawn until the pairs nearer than this connect all robots (0: rho_sensor)"},
      {"placement.max_redraws", "whole arrangements drawn before giving up (random)"},
      {"placement.file", "pattern file of the start (kind pattern); read into cells"},
      {"placement.cells", "lattice points of the start (kind pattern), x East, y North"},
      {"placement.jitter", "m, each start coordinate moved by uniform [-jitter, jitter]"},
      {"profile", "named set of values the other keys override: robust (default), paper, swarmulator-si (--profile)"},
      {"dynamics", "continuous (dv/dt = k_v (v_cmd - v), exact) or stepped (one update per tick, h = 1/rate, as the authors' agent)"},
      {"saturation", "length (|v_cmd| <= v_max) or per_axis (each axis within +-v_max)"},
      {"alignment_set", "all (every robot within rho_sensor) or state (the nearest robot of each sector)"},
      {"alignment_mean", "true: average the alignment terms of the neighbours instead of summing them"},
      {"rho_align_nearest", "m, when the nearest robot is nearer than this only it is aligned to (paper: rho_safe)"},
      {"motion_check", "all (a robot acting anywhere in range holds a robot still) or state (only the sensed state's robots)"},
      {"state_north_overflow", "true: the state's robots also hold every robot of the N sector west of due North (the authors' template fill)"},
      {"action_timing", "paper (t_adj1 quiet, t_adj2 after an action) or slots (private counter: act only in its window)"},
      {"slot_period", "s, period of the slot counter (slots)"},
      {"slot_window", "s, actions only while the counter is below this (slots)"},
      {"slot_reset", "s, the counter is set to this (and frozen) while motion is seen (slots)"},
      {"slot_backoff", "s, random back-off: on first seeing motion the counter is set to slot_reset minus U(0, this) (slots; 0 off)"},
      {"action_kind", "target (move to the next lattice point at v_action) or push (push_gain x direction per axis, timed)"},
      {"push_gain", "m/s per unit of the move direction (push)"},
      {"push_duration", "s, longest push; with slots a push also ends when the window closes (push)"},
      {"action_clearance", "true: start only with every neighbour farther than rho_safe, interrupt when one comes nearer"},
      {"rho_align_far", "m, when the farthest neighbour is farther than this only it is aligned to (0: off; a safeguard beyond the paper)"},
      {"keep_links", "m, a mover ends its action when a robot that will neighbour its target is farther than this or lost (0: off; a safeguard beyond the paper)"},
      {"range_barrier_gain", "extra attraction gain (rho - start) / (rho_sensor - rho) beyond range_barrier_start (0: off; a safeguard beyond the paper)"},
      {"range_barrier_start", "m, where the range barrier starts"},
      {"link_guard", "m, while aligning never move away from a neighbour farther than this (0: off; a safeguard beyond the paper)"},
      {"noise_range_sd", "m, deviation of the normal error of each measured range (0: exact; docs/noise.md)"},
      {"noise_bearing_sd_deg", "degrees, deviation of the normal error of each measured bearing (0: exact)"},
      {"noise_miss_probability", "probability that a neighbour within range is missed by a reading (0: never)"},
      {"noise_acting_flip_probability", "probability that a reading inverts whether a neighbour is acting (0: never)"},
  };
  return doc;
}

}  // namespace swarmform::sim::continuous
