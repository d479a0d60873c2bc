#pragma once
// An expedited SDO client for one server node: one transfer at a time, a timeout with
// retries, and an abort (0x05040000) sent to the server when it finally gives up.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "pal/can/frame.hpp"
#include "robots/motor/canopen/cob_id.hpp"
#include "robots/motor/canopen/time.hpp"

namespace motor::master {

using canopen::Time;

struct SdoTransfer {
  bool upload = false;  // read from the server; else download (write)
  uint16_t index = 0;
  uint8_t sub = 0;
  uint32_t value = 0;  // download value
  uint8_t size = 4;    // download size in bytes
  std::string describe() const;  // "write 0x6060:00 = 0x3" / "read 0x1000:00"
};

struct SdoOutcome {
  bool ok = false;
  uint32_t value = 0;       // upload data
  uint32_t abort_code = 0;  // set when the server aborted, or 0x05040000 on time-out
  std::string error;        // what failed, for health
};

class SdoClient {
 public:
  using Send = std::function<void(const pal::can::Frame&)>;
  SdoClient(canopen::NodeId server, Send send, Time timeout, int retries);

  bool busy() const { return active_.has_value(); }
  void start(const SdoTransfer& t, Time now);  // throws std::logic_error when busy
  void cancel() { active_.reset(); }
  // A frame on 0x580+server; returns the outcome when it ends the transfer.
  std::optional<SdoOutcome> on_response(const pal::can::Frame& f);
  // Time-outs and retries.
  std::optional<SdoOutcome> update(Time now);
  uint64_t stale_responses() const { return stale_; }
  uint64_t timeouts() const { return timeouts_; }

 private:
  void transmit(Time now);
  canopen::NodeId server_;
  Send send_;
  Time timeout_;
  int retries_;
  std::optional<SdoTransfer> active_;
  int attempts_ = 0;
  Time deadline_{0};
  uint64_t stale_ = 0;
  uint64_t timeouts_ = 0;
};

}  // namespace motor::master
