#pragma once
// The recorder writes every LCM message it receives into an LCM log file, in the format
// of lcm-logger (lcm-logplayer and lcm-logplayer-gui play it). In lockstep it is also a
// participant: it acknowledges tick N only once it has written everything that arrived
// before SIM_CLOCK N, so the set can never outrun the record and a burst on a busy
// machine waits for the recorder instead of overflowing its socket (what lcm-logger
// lost under load: 1 to 12% of a lockstep run's ticks on a 2-core machine).
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "pal/lcm/node.hpp"
#include "pal/simtime/lockstep.hpp"
#include "pal/simtime/sim_clock.hpp"

namespace pal {

class Recorder {
 public:
  struct Options {
    std::string path;                 // the log file; created (or truncated)
    std::string channels = ".*";      // an LCM regex
    std::string name = "recorder";    // the lockstep participant's name
    bool lockstep = false;
    double flush_every_s = 0.5;       // a killed recorder loses at most this much
  };
  struct Stats {
    int64_t events = 0;
    int64_t bytes = 0;
    int64_t write_errors = 0;
    int64_t ticks = 0;                // SIM_CLOCK ticks seen (and, in lockstep, acknowledged)
    int64_t tick_gaps = 0;            // ticks that never arrived
    std::map<std::string, int64_t> per_channel;
  };

  // Throws pal::Error naming the path when the file cannot be created.
  Recorder(LcmNode& node, Options opt);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Call from the loop: keeps the lockstep registration alive and flushes the file.
  void service(int64_t wall_us);
  // Writes what is buffered to the file (also at destruction).
  void flush();
  // Tells the sim not to wait for this recorder any more (it is stopping).
  void leave() { participant_->leave(); }

  const Stats& stats() const { return stats_; }
  std::string stats_json() const;

 private:
  void write(const void* data, int size, const std::string& channel, int64_t recv_utime);

  LcmNode& node_;
  Options opt_;
  lcm::LogFile log_;
  SimClock clock_;
  std::unique_ptr<LockstepParticipant> participant_;
  Stats stats_;
  int64_t last_flush_us_ = 0;
};

}  // namespace pal
