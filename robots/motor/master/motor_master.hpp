#pragma once
// The CANopen master a robot controller uses. Robot code sees wheels and a tool: it commands
// wheel and tool speeds and reads wheel feedback, odometry and health; this class turns that
// into NMT, SDO, SYNC and PDO frames. Pure logic: frames in through on_frame(), frames out
// through the send callback, time passed in; call update() at least at the control rate.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/time.hpp"
#include "robots/motor/master/health.hpp"
#include "robots/motor/master/master_config.hpp"
#include "robots/motor/master/odometry.hpp"
#include "robots/motor/master/remote_drive.hpp"

namespace motor::master {

struct WheelFeedback {
  bool valid = false;     // the drive is operational and has reported
  double position = 0.0;  // rad, as the drive's encoder counts (restarts when the drive does)
  double velocity = 0.0;  // rad/s
};

struct OdometryEstimate {
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // x, y, theta
  double distance = 0.0;                                  // m travelled by the base centre
};

// When the last SYNC went out and when the last of the expected TPDOs came back.
struct CycleTiming {
  uint64_t cycle = 0;
  Time sync_sent{0};
  std::optional<Time> all_tpdos;
};

class MotorMaster {
 public:
  using Send = std::function<void(const pal::can::Frame&)>;

  MotorMaster(MasterConfig config, Send send);
  MotorMaster(const MotorMaster&) = delete;
  MotorMaster& operator=(const MotorMaster&) = delete;

  // Begins bringing every node up and starts the SYNC and heartbeat producers.
  void start(Time now);
  void on_frame(const pal::can::Frame& f, Time now);
  void update(Time now);

  // Commands, in rad/s at the output shaft; clamped to the configured maxima. Ignored (and
  // cleared) while the robot is stopped, so a stale command never restarts it.
  void command_wheels(double left, double right);
  void command_tool(double velocity);

  WheelFeedback wheel(Role side) const;
  OdometryEstimate odometry() const;
  void reset_odometry(const Pose2& pose = {});
  const MasterHealth& health() const { return health_; }
  bool ready() const { return health_.ready; }
  const CycleTiming& last_cycle() const { return cycle_; }
  // Lockstep: true once every answer owed for the cycle whose SYNC was just sent is in:
  // the TPDOs of that SYNC, and the replies to requests sent before it. A controller
  // acknowledges its sim tick only then, so each tick sees the same frames on every run
  // (requests sent after the SYNC are answered in the next cycle, before its TPDOs).
  bool cycle_settled() const { return unsettled_reason().empty(); }
  // What the cycle still waits for ("" when settled), for logs.
  std::string unsettled_reason() const;
  const MasterConfig& config() const { return config_; }
  // Called once per completed cycle (all TPDOs of the expected nodes in).
  void set_cycle_observer(std::function<void(const CycleTiming&)> f) { cycle_observer_ = std::move(f); }

 private:
  RemoteDrive* drive(Role r);
  const RemoteDrive* drive(Role r) const;
  RemoteDrive* by_id(canopen::NodeId id);
  void malformed(const std::string& why);
  void run_cycle(Time now);
  void track_odometry();
  void refresh_health();
  void check_cycle_complete(Time now);

  MasterConfig config_;
  Send send_;
  std::vector<std::unique_ptr<RemoteDrive>> drives_;
  MasterHealth health_;
  DiffDriveOdometry odom_;
  bool started_ = false;
  Time next_sync_{0};
  Time next_heartbeat_{0};
  CycleTiming cycle_;
  bool cycle_reported_ = true;
  std::function<void(const CycleTiming&)> cycle_observer_;

  double cmd_left_ = 0.0, cmd_right_ = 0.0, cmd_tool_ = 0.0;
  // Odometry bookkeeping per wheel (0 left, 1 right).
  struct WheelTrack {
    std::optional<int32_t> last;
    uint32_t epoch = 0;
    uint64_t samples = 0;
    int64_t pending = 0;  // counts rolled since the last integration
    bool fresh = false;
    bool resumed = false;  // a new epoch: the next count tells whether the drive restarted
  };
  std::array<WheelTrack, 2> track_{};
  std::vector<uint64_t> owed_replies_;  // per drive: replies() needed to settle the cycle
};

}  // namespace motor::master
