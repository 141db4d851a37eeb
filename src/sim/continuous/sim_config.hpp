#pragma once
// Every parameter of the continuous simulator (docs/method.md §9) in one place, with the defaults of
// the paper (section 7) where it gives them and documented choices where it does not
// (docs/sim.md). Read from and written to JSON; unknown keys and bad values are InputErrors.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cell.hpp"

namespace swarmform::sim::continuous {

struct PlacementConfig {
  // "random": scattered in a disc, redrawn until the sensing graph is connected.
  // "pattern": robots at the cells of `cells` (a pattern file), scaled by rho_des, plus jitter.
  // "gaussian": every coordinate normal with mean 0 and deviation `sigma` (a tight cluster
  // that the repulsion spreads, as in the authors' simulator), redrawn until connected.
  std::string kind = "random";
  double sigma = 0.5;           // m, deviation of each coordinate (gaussian)
  double min_spacing = 0.5;     // m, no two robots nearer at the start (random)
  double disc_radius = 0.0;     // m; 0: sqrt(N) * disc_radius_per_sqrt_robot
  double disc_radius_per_sqrt_robot = 0.75;  // m
  double connect_range = 1.2;   // m, redrawn until pairs nearer than this connect everyone; 0: rho_sensor
  int max_redraws = 100000;     // draws of a whole arrangement before giving up
  std::string file;             // pattern file the cells came from (kind "pattern")
  std::vector<core::Cell> cells;      // lattice points (kind "pattern"); filled from `file`
  double jitter = 0.0;          // m, each coordinate moved by a uniform draw in [-jitter, jitter]
};

struct SimConfig {
  // Paper, section 7.
  double rho_sensor = 1.6;   // m, sensing range
  double rho_des = 1.0;      // m, desired distance on N/E/S/W bearings (diagonals: sqrt(2) rho_des)
  double rho_safe = 0.3;     // m
  double t_adj1 = 2.0;       // s, quiet alignment before an action
  double t_adj2 = 9.0;       // s, alignment after an action
  double k_r = 1.0;          // repulsion gain
  double k_a = 5.0;          // attraction gain
  double v_action = 1.0;     // m/s
  double v_b = 10.0;         // m/s, bearing alignment gain
  std::vector<double> beta_des_deg{0, 45, 90, 135};  // allowed bearings (mod 180)
  std::string variant = "alt4";  // behaviour preset of the rules
  // The rules' exemption list: "" (the variant's own), "none", "auto" (grown until the pattern
  // is unique; resolved by the command before the run) or state ids "162,25".
  std::string exempt;
  // Robot model and controller clocks (not in the paper).
  double k_v = 15.0;                 // 1/s, dv/dt = k_v (v_cmd - v)
  double v_max = 1.0;                // m/s, bound on |v_cmd| (alignment and action)
  double controller_rate_hz = 20.0;  // mean controller rate
  double controller_rate_spread = 0.1;  // each robot's rate uniform in rate*(1 +- spread)
  double controller_jitter = 0.1;    // each period uniform in period*(1 +- jitter)
  double action_tolerance = 0.05;    // m, an action is complete this near its lattice point
  // World and trial ends.
  double dt = 0.02;                  // s, world step: ends, smallest distance and frames are checked each step
  double t_settle = 5.0;             // s, formed must hold this long
  // s between the checks that end a trial as separated (0: every world step). The authors'
  // simulator checks once a second, so a split that heals between two checks goes unseen.
  double separation_check_interval = 0;
  // "positions": formed when the sensed states are desired, none acts and the positions are
  // the pattern with every link within formed_tolerance of its lattice length; "states":
  // the sensed states alone (a squeezed shape then counts).
  std::string formed_criterion = "positions";
  double formed_tolerance = 0.1;     // m
  double collision_radius = 0.1;     // m, two robots nearer than this collide
  double time_limit = 20000.0;       // s of simulated time
  double frame_interval = 0.5;       // s between trace frames
  double forensics_window = 10.0;    // s of history kept for the record of a separation (0: none)
  PlacementConfig placement;

  // Mechanism switches (docs/sim.md, "Profiles and switches"). The values here are the
  // paper-literal model; a profile sets several at once.
  std::string profile = "paper";     // the profile these values started from (see sim_profiles)
  // Robot motion: "continuous" solves dv/dt = k_v (v_cmd - v) exactly between ticks;
  // "stepped" updates once per controller tick with h = 1/controller_rate_hz, as the
  // authors' particle agent does: a = k_v (v_cmd - v), v <- a h, p <- p + v h + a h^2 / 2,
  // and the robot stays put between its ticks.
  std::string dynamics = "continuous";
  // Command bound: "length" scales the command down to |v| <= v_max; "per_axis" clamps
  // each axis to [-v_max, v_max].
  std::string saturation = "length";
  // Which robots the alignment law uses: "all" within rho_sensor, or "state": only the
  // nearest robot of each sector (the robots that make up the sensed state).
  std::string alignment_set = "all";
  bool alignment_mean = false;       // average the neighbours' terms instead of summing them
  double rho_align_nearest = 0.3;    // m, nearest robot nearer than this: only it is aligned to (paper: rho_safe)
  // Whose motion holds a robot still: "all" robots within rho_sensor, or "state" robots only.
  std::string motion_check = "all";
  // The authors' simulator's template fill (docs/sim.md, "The North-sector overflow"): with
  // it, the "state" robots of alignment_set and motion_check also hold every robot of the
  // N sector west of due North (bearing in [337.5, 360) degrees), not only the sector's nearest.
  bool state_north_overflow = false;
  // When a robot may start an action: "paper" (Algorithm 1: after t_adj1 without motion in
  // sight, and not within t_adj2 after its last action) or "slots" (a private counter of
  // period slot_period from a random phase; actions only while it is below slot_window;
  // seeing motion sets it to slot_reset and freezes it).
  std::string action_timing = "paper";
  double slot_period = 7.2333;       // s (217 updates at 30 Hz)
  double slot_window = 1.7667;       // s (53 updates at 30 Hz)
  double slot_reset = 3.6;           // s
  // A random back-off (a safeguard beyond the paper, docs/sim.md): when a robot starts seeing
  // motion, its counter is set to slot_reset minus a uniform draw in [0, slot_backoff), so
  // that robots held by the same mover do not all open their windows together. 0: off.
  double slot_backoff = 0;           // s
  // What an action is: "target" (move at v_action to the lattice point one step away;
  // complete there) or "push" (command push_gain times the move direction, per axis,
  // bounded by the saturation, for push_duration or until the slot window closes; no target).
  std::string action_kind = "target";
  double push_gain = 10.0;           // m/s per unit of move direction
  double push_duration = 1.7667;     // s, longest push (slots: also ends when the window closes)
  // Algorithm 1's clearance: start only when every neighbour is farther than rho_safe, and
  // interrupt an action when one comes nearer.
  bool action_clearance = true;
  // Safeguard (beyond the paper): while aligning, a robot never moves away from a neighbour
  // farther than this (the component of its command away from that neighbour is removed),
  // so alignment cannot stretch a link past the sensing range. 0: off.
  double link_guard = 0;
  // Safeguard (beyond the paper): when the farthest neighbour is farther than this (and none
  // is nearer than rho_align_nearest), only it is aligned to, so a stretched link recovers
  // first. 0: off.
  double rho_align_far = 0;
  // Safeguard (beyond the paper): at the start of an action the mover notes the robots of its
  // state that will be its lattice neighbours at the target; it ends the action as soon as
  // one of them is farther than this or no longer sensed. 0: off.
  double keep_links = 0;
  // Safeguard (beyond the paper): a neighbour farther than range_barrier_start adds
  // range_barrier_gain (rho - start) / (rho_sensor - rho) to its attraction, so alignment
  // pulls harder the nearer a link comes to the sensing range. 0: off.
  double range_barrier_gain = 0;
  double range_barrier_start = 1.45;

  // Sensing errors (docs/noise.md; all 0: the perfect sensor of the paper). Drawn per reading
  // from each robot's own stream; only the controllers see them, never the ground truth.
  double noise_range_sd = 0;                 // m, deviation of the normal error of a measured range
  double noise_bearing_sd_deg = 0;           // degrees, of a measured bearing
  double noise_miss_probability = 0;         // a neighbour within range is not sensed
  double noise_acting_flip_probability = 0;  // a neighbour's acting flag is read inverted

  // Defaults as JSON (what --print-config prints).
  static SimConfig defaults();
  nlohmann::json to_json() const;
  // `base` overridden by the keys of `j`; `where` names the source in errors.
  static SimConfig from_json(const nlohmann::json& j, const std::string& where, SimConfig base);
  static SimConfig from_json(const nlohmann::json& j, const std::string& where);
  // Checks ranges and relations (InputError naming the key).
  void validate(const std::string& where) const;
};

// The named profiles: "robust" (swarmform's default: the authors' mechanisms, the alt4c rules
// exempt until unique, and both safeguards; docs/sim.md), "paper" (the paper-literal model,
// also the field defaults above) and "swarmulator-si" (the mechanisms of the authors'
// simulator). Unknown names: InputError.
const std::vector<std::string>& sim_profile_names();
// The profile `swarmform sim` starts from when none is named.
inline constexpr const char* kDefaultSimProfile = "robust";
SimConfig sim_profile(const std::string& name);

// A description of every key (for --print-config comments and docs).
const std::vector<std::pair<std::string, std::string>>& sim_config_documentation();

}  // namespace swarmform::sim::continuous
