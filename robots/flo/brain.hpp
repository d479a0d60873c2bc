#pragma once
// Flo's controller without I/O: per control tick it takes the sensors, checks the left
// whiskers (WhiskerMonitor), updates the wall estimate and the landmark detectors, runs
// one deterministic tick of its ABBA network (a fixed number of spreading steps,
// params.steps_per_tick) and returns the command of the active CM. main.cpp feeds it from
// LCM and the motor bus; tests feed it from the world in-process.
// Safety: while the motors are not ready the network is held (nothing is learnt from a
// robot that cannot move) and the command is zero; while a left whisker is stuck Flo
// stops rather than follow walls blind (the network goes on, so ObstacleOnLeft's fall is
// seen), and carries on once the whisker moves again.
// Islands: following walls with the wall on its left, Flo turns right (-2 pi) round the
// room; having turned a full +2 pi left within island_travel it is circling furniture in the
// middle of the room, whose "walls" hold none of the wall zone's litter. It then leaves it:
// turns right by a quarter turn and drives straight off until something touches. A door
// (its open leaf, or its gap) is left the same way: it leads out of the room.
// Wedged (StuckMonitor: the wheels slip, the sonar sees no turn) Flo backs straight out.
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "robots/abba/core/network.hpp"
#include "robots/abba/core/registry.hpp"
#include "robots/flo/blackboard.hpp"
#include "robots/flo/config.hpp"
#include "robots/flo/landmarks.hpp"
#include "robots/flo/stuck_monitor.hpp"
#include "robots/flo/whisker_monitor.hpp"

namespace flo {

class Brain {
 public:
  // Loads the network file (errors name file:line:column and key).
  Brain(const FloConfig& cfg, const std::string& network_path);

  Command step(const Sensors& s);

  abba::Network& network() { return *net_; }
  const abba::Registry& registry() const { return registry_; }
  const Blackboard& blackboard() const { return bb_; }
  // The active CM's name, "" when none.
  std::string active() const;
  // Why Flo is not moving on its own: "" when it is, else e.g. "whisker left_rear stuck".
  const std::string& halted() const { return halted_; }
  // The landmarks recognised in the last step.
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const WhiskerMonitor& whiskers() const { return monitor_; }

 private:
  Blackboard bb_;
  abba::Registry registry_;
  std::unique_ptr<abba::Network> net_;
  WhiskerMonitor monitor_;
  LandmarkDetector detector_;
  std::vector<Landmark> landmarks_;
  void island(const Sensors& s);
  std::string halted_;
  // Islands: (odometer, net turn while following) every few cm; the escape manoeuvre.
  std::deque<std::pair<double, double>> turns_;
  double odometer_ = 0, net_turn_ = 0;
  enum class Escape { None, Turn, Drive } escape_ = Escape::None;
  double escape_turned_ = 0, escape_from_ = 0;
  double escape_turn_ = M_PI / 2;  // how far right to turn (open_side.hpp)
  std::uint64_t islands_ = 0, doors_left_ = 0, wedged_ = 0;
  StuckMonitor stuck_;
  double last_wedged_t_ = -1e9;  // the last wedge the monitor noticed (backing out or not)
  double backout_until_ = -1;
  std::vector<double> last_sonar_;

 public:
  std::uint64_t islands() const { return islands_; }
  // Doors recognised and left (not followed through).
  std::uint64_t doors_left() const { return doors_left_; }
  // Times Flo found itself wedged and backed out.
  std::uint64_t wedged() const { return wedged_; }

 private:
  bool first_ = true;
  double last_x_ = 0, last_y_ = 0, last_theta_ = 0, last_t_ = 0;
};

}  // namespace flo
