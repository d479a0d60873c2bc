#include "pal/recorder/recorder.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "pal/core/error.hpp"

namespace pal {

Recorder::Recorder(LcmNode& node, Options opt) : node_(node), opt_(std::move(opt)), log_(opt_.path, "w") {
  if (!log_.good()) throw Error("recorder: cannot create the log file '{}'", opt_.path);
  // Subscribed before the participant, so that LCM hands SIM_CLOCK N to the file before
  // the participant acknowledges it. The queue is deep: the recorder must not drop a
  // message because its handler was descheduled for a moment.
  node_.subscribe_raw(opt_.channels,
      [this](const void* data, int size, const std::string& channel, int64_t recv_utime) {
        write(data, size, channel, recv_utime);
      }, 100000);
  participant_ = std::make_unique<LockstepParticipant>(node_, opt_.name, opt_.lockstep, clock_);
  participant_->on_tick([this](const cleaning::sim_clock_t&) { ++stats_.ticks; });
}

Recorder::~Recorder() { flush(); }

void Recorder::write(const void* data, int size, const std::string& channel, int64_t recv_utime) {
  lcm::LogEvent ev;
  ev.eventnum = stats_.events;
  ev.timestamp = recv_utime;
  ev.channel = channel;
  ev.datalen = size;
  ev.data = const_cast<void*>(data);   // LogFile::writeEvent only reads it
  if (log_.writeEvent(&ev) != 0) {
    if (stats_.write_errors++ == 0)
      spdlog::error("recorder: cannot write to '{}' (disk full?): messages are being lost", opt_.path);
    return;
  }
  ++stats_.events;
  stats_.bytes += size;
  ++stats_.per_channel[channel];
}

void Recorder::service(int64_t wall_us) {
  participant_->keep_registered(wall_us);
  stats_.tick_gaps = participant_->gaps();
  if (wall_us - last_flush_us_ >= static_cast<int64_t>(opt_.flush_every_s * 1e6)) {
    last_flush_us_ = wall_us;
    flush();
  }
}

void Recorder::flush() {
  if (FILE* f = log_.getFilePtr(); f && std::fflush(f) != 0 && stats_.write_errors++ == 0)
    spdlog::error("recorder: cannot flush '{}'", opt_.path);
}

std::string Recorder::stats_json() const {
  nlohmann::json j;
  j["path"] = opt_.path;
  j["lockstep"] = opt_.lockstep;
  j["events"] = stats_.events;
  j["bytes"] = stats_.bytes;
  j["write_errors"] = stats_.write_errors;
  j["ticks"] = stats_.ticks;
  j["tick_gaps"] = stats_.tick_gaps;
  j["decode_errors"] = node_.decode_errors();
  j["per_channel"] = stats_.per_channel;
  return j.dump(2);
}

}  // namespace pal
