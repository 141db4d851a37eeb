#pragma once
// One continuous-time trial: a World, one Sensor, a Controller per robot on its own clock.
//
// Time advances from event to event, in order: the controllers' ticks (each robot has its
// own rate, a random phase and a jittered period) and the world steps every dt, at which the
// ends are checked and frames recorded. Ties go world step first, then lower robot index.
// Everything random comes from Rngs seeded by the trial seed, so a seed fixes the run.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/pattern.hpp"
#include "rules/policy.hpp"
#include "rules/rule_set.hpp"
#include "sim/continuous/controller.hpp"
#include "sim/continuous/rng.hpp"
#include "sim/continuous/sensor.hpp"
#include "sim/continuous/sensor_noise.hpp"
#include "sim/continuous/sim_config.hpp"
#include "sim/continuous/tick_queue.hpp"
#include "sim/continuous/world.hpp"

namespace swarmform::sim::continuous {

enum class SimOutcome : unsigned char { running, formed, separated, collision, time_limit };
const char* to_string(SimOutcome o);

struct SimFrame {
  double time = 0;
  std::vector<Vec2> positions;
  std::vector<unsigned char> acting;
  std::vector<core::State> states;
};

// What happened when the swarm separated (docs/sim.md, "Separation forensics").
struct SeparationRecord {
  double time = 0;
  // The link that broke: two robots within rho_sensor at the previous world step, farther
  // apart now, in different parts (the nearest such pair when several broke at once).
  std::uint32_t robot_a = 0, robot_b = 0;
  // That link's length over the last forensics_window seconds, one sample per world step.
  std::vector<double> history_time, history_length;
  std::vector<std::uint32_t> acting_at_break;   // robots executing an action at the break
  std::vector<std::uint32_t> acted_in_window;   // robots acting at some world step of the window
  std::vector<std::uint32_t> part_of_a;         // the robots on robot_a's side after the break
};

struct SimStats {
  SimOutcome outcome = SimOutcome::running;
  double end_time = 0;          // simulated time when the trial ended
  double formed_time = 0;       // formed: when the formed condition first held (and then held)
  // When every robot first sensed a desired state with none acting, held for t_settle (the
  // states criterion; -1 never). It can come before formed_time, or alone (a squeezed shape).
  double states_formed_time = -1;
  std::size_t actions_started = 0;
  std::size_t actions_completed = 0;
  std::size_t actions_interrupted = 0;
  std::size_t actions_concurrent = 0;  // started while another robot (out of sight) was acting
  double min_distance = 0;      // smallest distance between two robots at any world step
  std::size_t controller_ticks = 0;
  std::optional<SeparationRecord> separation;  // outcome separated (with forensics_window > 0)
};

// The robot motion model a configuration describes (World's MotionModel).
MotionModel motion_model(const SimConfig& config);

class Simulation {
 public:
  // One PatternController per robot (drawing actions by `policy`, null: uniform), or the
  // given controllers; all seeded from `seed`.
  Simulation(const SimConfig& config, std::shared_ptr<const rules::RuleSet> rules, std::vector<Vec2> start,
             std::uint64_t seed, std::shared_ptr<const rules::Policy> policy = nullptr);
  Simulation(const SimConfig& config, std::shared_ptr<const rules::RuleSet> rules, std::vector<Vec2> start,
             std::uint64_t seed, std::vector<std::unique_ptr<Controller>> controllers);

  // Runs until an end or the time limit. With set_stop_at_end(false) only the time limit (or
  // advance_to's argument) stops it; the first end is still recorded in stats().
  SimOutcome run();
  // Processes every event up to time t.
  void advance_to(double t);

  double time() const { return now_; }
  const World& world() const { return world_; }
  const Sensor& sensor() const { return sensor_; }
  const SimStats& stats() const { return stats_; }
  const Controller& controller(std::size_t i) const { return *controllers_[i]; }
  void set_stop_at_end(bool stop) { stop_at_end_ = stop; }
  // The desired pattern, for the positional formed check (formed_criterion "positions").
  // Without it only the sensed states are checked.
  void set_pattern(core::Pattern pattern) { pattern_ = std::move(pattern); }
  // Without North (docs/method.md §10; the rule set must be without North): robot i's own
  // North is the world's turned clockwise by headings[i] quarter turns. Its controller gets
  // its reading in that frame (offsets, sectors, state, odometry) and its command is turned
  // back into the world's. The positional formed check then accepts any turn of the pattern.
  void set_headings(std::vector<int> headings);
  const std::vector<int>& headings() const { return headings_; }
  // Called with a frame now, then every frame_interval, and at the end of run().
  void set_frame_sink(std::function<void(const SimFrame&)> sink);
  SimFrame frame() const;

 private:
  void world_step(double t);
  void controller_tick(std::uint32_t robot, double t);
  double next_period(std::uint32_t robot);
  bool states_formed_now() const;
  bool positions_formed_now() const;
  bool connected_now() const;
  void end(SimOutcome outcome, double t);
  void record_step(double t);
  SeparationRecord separation_record(double t);

  SimConfig config_;
  std::shared_ptr<const rules::RuleSet> rules_;
  World world_;
  Sensor sensor_;
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::vector<double> period_;     // each robot's own mean period
  std::vector<Rng> clock_rng_;     // each robot's clock jitter
  SensorNoise noise_;              // the sensing errors of the configuration
  std::vector<Rng> noise_rng_;     // each robot's sensing errors (empty without noise)
  TickQueue ticks_;
  std::uint64_t step_index_ = 0;   // world steps done: next step at (step_index_ + 1) dt
  double now_ = 0;
  double formed_since_ = -1;       // start of the current formed stretch, -1 none
  double states_since_ = -1;       // start of the current stretch of the states criterion
  double separation_checks_ = 0;   // separation checks done (separation_check_interval > 0)
  std::optional<core::Pattern> pattern_;
  std::vector<int> headings_;  // empty: every robot in the world's frame
  double next_frame_ = 0;
  double last_frame_time_ = -1;
  void emit_frame();
  bool stop_at_end_ = true;
  bool ended_ = false;
  SimStats stats_;
  SensorReading reading_;  // reused by every tick
  // Union-find over robot indices, for the connectivity of the sensing graph (storage
  // reused by every world step).
  struct Components {
    std::vector<std::uint32_t> parent;
    std::size_t count = 0;
    void reset(std::size_t n) {
      parent.resize(n);
      for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
      count = n;
    }
    std::uint32_t find(std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    }
    void join(std::uint32_t a, std::uint32_t b) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      parent[a > b ? a : b] = a > b ? b : a;
      --count;
    }
  };
  Components components_;
  std::vector<unsigned char> within_;  // per listed pair of the world: within rho_sensor at the last step
  std::uint64_t within_version_ = 0;    // the world's pairs_version() that within_ refers to
  std::function<void(const SimFrame&)> frame_sink_;
  // The last world steps (positions and acting flags), for the separation forensics: a ring
  // of forensics_window / dt + 1 snapshots, slot k of the flat arrays at k * robots. One
  // allocation on huge pages where the system allows, not one per snapshot: for 1,000 robots
  // the snapshots' first-touch page faults were 20 % of a 5 s span (docs/sim.md, "Speed").
  std::vector<double> history_time_;
  std::vector<Vec2> history_positions_;
  std::vector<unsigned char> history_acting_;
  std::size_t history_next_ = 0, history_size_ = 0;
  // The ring slot k snapshots back (k = 1: the last one recorded).
  std::size_t history_slot_back(std::size_t k) const {
    return (history_next_ + history_time_.size() - k) % history_time_.size();
  }
};

}  // namespace swarmform::sim::continuous
