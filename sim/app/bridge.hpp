#pragma once
// The sim's LCM side: the drive interface (DRIVE_CMD_<R> in, DRIVE_STATE_<R> out), the
// sensors at their rates, the camera and its model, truth, litter and metrics. The world
// itself knows nothing of LCM; this is the only code that joins the two.
#include <cstdint>
#include <string>
#include <vector>

#include <memory>

#include "pal/unit/unit.hpp"
#include "sim/world/flo_meter.hpp"
#include "sim/world/world.hpp"

namespace sim_app {

struct Rates {
  double whiskers_hz = 100, sonar_hz = 10, bump_hz = 100, truth_hz = 20, litter_hz = 2, metrics_hz = 2,
         camera_model_hz = 1;
  bool camera = true;
  // A drive that has gone quiet (its process died) stops its wheels after this long, as a
  // real drive's power stage does when its controller is gone.
  double drive_timeout_s = 0.05;
};

class Bridge {
 public:
  Bridge(pal::Unit& unit, cleaning::sim::World& world, Rates rates);
  // Advances the world by one tick and publishes what is due at its end (before the
  // tick's clock message, so a participant has a tick's data when it sees the tick).
  void tick(int64_t tick, int64_t sim_utime, int64_t tick_us);
  // The final measurements, published at the last tick and written by the caller.
  void publish_metrics(int64_t sim_utime);
  std::string metrics_json() const;
  int64_t camera_frames() const { return frames_; }
  int64_t commands() const { return commands_; }

 private:
  static std::string upper(const std::string& s);
  bool due(double hz, int64_t sim_utime, int64_t tick_us) const;
  void publish_drive_state(int r, int64_t utime);
  void publish_sensors(int r, int64_t sim_utime, int64_t tick_us);

  pal::Unit& unit_;
  cleaning::sim::World& world_;
  Rates rates_;
  std::vector<std::string> names_, upper_;
  int64_t frames_ = 0, commands_ = 0, last_frame_ = -1;
  std::vector<double> last_command_t_;  // sim time of each robot's last DRIVE_CMD (-1: none yet)
  std::vector<bool> drive_stopped_;
  size_t upsets_logged_ = 0;  // World::upsets() already named in the log
  std::unique_ptr<cleaning::sim::FloMeter> flo_meter_;  // LANDMARK_FLO and wall following vs truth
};

}  // namespace sim_app
