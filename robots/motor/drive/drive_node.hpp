#pragma once
// One CiA 402 drive as a CANopen node: object dictionary, NMT slave with boot-up, SDO server,
// PDOs (RPDO applied at once or on SYNC, TPDO on SYNC or by event), heartbeat producer,
// heartbeat consumer of the master (abort connection option 0x6007), EMCY producer, device
// control and profile velocity mode. Pure logic: frames in through on_frame(), frames out
// through the send callback, time passed in; it never sleeps, reads a clock or owns a socket.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/emcy.hpp"
#include "robots/motor/canopen/nmt.hpp"
#include "robots/motor/canopen/pdo.hpp"
#include "robots/motor/canopen/time.hpp"
#include "robots/motor/drive/device_control.hpp"
#include "robots/motor/drive/drive_config.hpp"
#include "robots/motor/drive/motor_hardware.hpp"
#include "robots/motor/drive/object_dictionary.hpp"
#include "robots/motor/drive/velocity_profile.hpp"

namespace motor::drive {

using canopen::Time;

// Abort connection option codes (0x6007): what a lost master (heartbeat) or NMT stop / reset
// communication does to an enabled drive.
namespace abort_connection_option {
constexpr int16_t kNoAction = 0;
constexpr int16_t kFault = 1;
constexpr int16_t kDisableVoltage = 2;
constexpr int16_t kQuickStop = 3;
}  // namespace abort_connection_option

struct DriveStats {
  uint64_t frames = 0;          // all frames offered
  uint64_t ignored = 0;         // frames for other nodes or services this node does not consume
  uint64_t rejected = 0;        // malformed frames (wrong DLC, RTR, extended, bad command)
  uint64_t sdo_requests = 0;
  uint64_t sdo_aborts_sent = 0;
  uint32_t last_abort_code = 0;
  uint64_t rpdos_applied = 0;
  uint64_t pdo_length_errors = 0;
  uint64_t tpdos_sent = 0;
  uint64_t syncs = 0;
  uint64_t emcys_sent = 0;
  uint64_t heartbeat_timeouts = 0;  // master heartbeat lost
  std::string last_rejection;       // why the last frame was rejected
};

class DriveNode {
 public:
  using Send = std::function<void(const pal::can::Frame&)>;
  using TransitionObserver = std::function<void(const Transition&)>;

  DriveNode(DriveConfig config, MotorHardware& hardware, Send send);
  DriveNode(const DriveNode&) = delete;
  DriveNode& operator=(const DriveNode&) = delete;

  // Power on: initialisation, boot-up message, pre-operational.
  void power_on(Time now);
  // Power off: the node falls silent (no heartbeat, no answers) and the power stage is off.
  void power_off();
  // Returns true when the frame concerned this node (addressed to it or broadcast).
  bool on_frame(const pal::can::Frame& f, Time now);
  // Runs timers, ramps and the hardware I/O; call at the drive's control rate (e.g. 1 kHz).
  void update(Time now);

  const DriveConfig& config() const { return config_; }
  canopen::NodeId id() const { return config_.node_id; }
  bool powered() const { return powered_; }
  canopen::NmtState nmt_state() const { return nmt_; }
  State state() const { return control_.state(); }
  uint16_t statusword() const;
  double velocity_demand() const { return profile_.demand(); }  // increments/s
  const DriveStats& stats() const { return stats_; }
  ObjectDictionary& od() { return od_; }
  const ObjectDictionary& od() const { return od_; }
  void set_transition_observer(TransitionObserver o) { observer_ = std::move(o); }

  // Unit conversions between the drive's increments and the hardware's radians.
  double counts_to_rad(double counts) const;
  double rad_to_counts(double rad) const;

 private:
  struct Pdo {
    bool valid = false;
    uint32_t cob_id = 0;
    uint8_t transmission_type = 255;
    canopen::PdoLayout layout;
    // TPDO state
    int sync_count = 0;
    std::optional<std::vector<uint32_t>> last_sent;
    Time last_sent_time{0};
    Time next_event{0};
    // RPDO state: a synchronous RPDO waits for the next SYNC
    std::optional<std::vector<uint32_t>> pending;
  };

  void build_dictionary();
  void add_pdo_objects(int pdo, bool receive);
  std::optional<canopen::SdoAbort> validate_pdo_cob(int pdo, bool receive, uint32_t raw) const;
  std::optional<canopen::SdoAbort> validate_mapping_count(int pdo, bool receive, uint32_t raw) const;
  std::optional<canopen::SdoAbort> validate_mapping_entry(int pdo, bool receive, uint32_t raw) const;
  void rebuild_pdos();

  void reset_communication(Time now);
  void reset_application();
  void enter_nmt(canopen::NmtState s);
  void on_nmt(const pal::can::Frame& f, Time now);
  void on_sync(const pal::can::Frame& f, Time now);
  void on_sdo(const pal::can::Frame& f);
  void on_rpdo(int pdo, const pal::can::Frame& f);
  void on_heartbeat(const pal::can::Frame& f, Time now);
  void apply_rpdo(const Pdo& p, const std::vector<uint32_t>& values);
  void send_tpdo(Pdo& p, const std::vector<uint32_t>& values, Time now);
  std::vector<uint32_t> sample(const Pdo& p) const;

  void reject(std::string why);
  void send(const pal::can::Frame& f);
  void emcy(uint16_t code);
  void set_error_flag(bool& flag, bool on, uint16_t code);
  void refresh_status();
  void raise_fault(uint16_t code);
  void abort_connection(uint16_t cause);
  void record(const std::vector<Transition>& ts);
  void on_controlword(uint16_t cw);
  void read_hardware();
  void run_profile(double dt);
  uint8_t error_register() const;

  DriveConfig config_;
  MotorHardware& hw_;
  Send send_;
  ObjectDictionary od_;
  DeviceControl control_;
  VelocityProfile profile_;
  TransitionObserver observer_;
  DriveStats stats_;

  bool powered_ = false;
  canopen::NmtState nmt_ = canopen::NmtState::BootUp;
  std::optional<Time> last_update_;
  Time now_{0};  // latest time seen, for OD write hooks that schedule
  Time next_heartbeat_{0};
  std::array<Pdo, 4> rpdo_{};
  std::array<Pdo, 4> tpdo_{};

  // Heartbeat consumer of 0x1016:01 (the master).
  std::optional<Time> consumer_last_;
  bool consumer_lost_ = false;

  // Active errors, for 0x1001 and the "error reset" EMCY.
  uint16_t device_fault_ = 0;   // the fault's EMCY code while in fault reaction / fault
  bool heartbeat_error_ = false;
  bool pdo_error_ = false;
  bool limit_active_ = false;
};

}  // namespace motor::drive
