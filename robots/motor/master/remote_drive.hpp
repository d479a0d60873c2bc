#pragma once
// The master's view of one drive node: brings it up (reset communication, boot-up, SDO
// configuration, NMT start, CiA 402 walk), consumes its heartbeat, TPDOs and EMCYs, and
// produces its RPDO each cycle.
#include <functional>
#include <optional>
#include <vector>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/emcy.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/master/health.hpp"
#include "robots/motor/master/master_config.hpp"
#include "robots/motor/master/sdo_client.hpp"

namespace motor::master {

class RemoteDrive {
 public:
  using Send = std::function<void(const pal::can::Frame&)>;
  RemoteDrive(const NodeSpec& spec, const MasterConfig& config, Send send);

  // Starts a bring-up from scratch: reset communication, then wait for the boot-up.
  void begin(Time now, const std::string& reason);

  void on_heartbeat(canopen::NmtState s, Time now);
  void on_emcy(const canopen::EmcyMessage& m, Time now);
  void on_sdo_response(const pal::can::Frame& f, Time now);
  // Returns an error message when the frame does not fit the layout we configured.
  std::optional<std::string> on_tpdo(int pdo, const pal::can::Frame& f, Time now);
  void update(Time now);

  // The RPDO (controlword + target) of this cycle, or nothing while PDOs are not running.
  std::optional<pal::can::Frame> rpdo(int32_t target, Time now);
  void new_cycle() { tpdo_mask_ = 0; }
  bool cycle_complete() const { return tpdo_mask_ == 0x3; }
  bool expects_tpdos() const;
  // Lockstep bookkeeping: whether an answer is owed to something sent to this node (an
  // SDO request, or a reset awaiting its boot-up), and how many answers have come.
  bool awaiting_reply() const { return sdo_.busy() || health_.phase == Phase::WaitBootUp; }
  uint64_t replies() const { return replies_; }

  const NodeSpec& spec() const { return spec_; }
  const DriveHealth& health() const { return health_; }
  bool ok() const { return health_.ok(); }
  double counts_per_rad() const;

  // Feedback from the TPDOs.
  std::optional<int32_t> position() const { return position_; }
  int32_t velocity() const { return velocity_; }
  uint64_t position_samples() const { return position_samples_; }
  // Bumped whenever positions restart (a bring-up): the odometry re-baselines.
  uint32_t epoch() const { return epoch_; }
  uint64_t sdo_timeouts() const { return sdo_.timeouts(); }

 private:
  void build_steps();
  void next_step(Time now);
  void fail(Time now, const std::string& why);
  void set_phase(Phase p, std::string reason);
  void on_statusword(uint16_t sw, Time now);

  NodeSpec spec_;
  const MasterConfig& config_;
  Send send_;
  SdoClient sdo_;
  DriveHealth health_;
  std::vector<SdoTransfer> steps_;
  size_t step_ = 0;
  Time deadline_{0};       // boot-up, enable or retry deadline depending on the phase
  bool heartbeat_watch_ = false;
  Time fault_since_{0};
  Time next_fault_reset_{0};
  uint16_t last_cw_ = 0;
  bool have_statusword_ = false;
  std::optional<int32_t> position_;
  int32_t velocity_ = 0;
  uint64_t position_samples_ = 0;
  uint32_t epoch_ = 0;
  uint8_t tpdo_mask_ = 0;
  uint64_t replies_ = 0;
};

}  // namespace motor::master
