// lcm_recorder: the run's record. Like lcm-logger, plus lockstep (see recorder.hpp) and
// a summary of what it wrote. Stops on SIGINT/SIGTERM, after writing what had arrived.
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "pal/core/clock.hpp"
#include "pal/posix/signals.hpp"
#include "pal/recorder/recorder.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lcm_recorder: writes every LCM message into an LCM log (lcm-logger's format)"};
  pal::Recorder::Options opt;
  std::string url = pal::kDefaultLcmUrl, stats_out;
  app.add_option("file", opt.path, "the log file to write (truncated)")->required();
  app.add_option("--lcm-url", url, "the LCM bus");
  app.add_option("--channels", opt.channels, "an LCM channel regex (default: every channel)");
  app.add_flag("--lockstep", opt.lockstep, "take part in the sim's lockstep: the sim waits for the record");
  app.add_option("--name", opt.name, "the lockstep participant's name");
  app.add_option("--flush-every", opt.flush_every_s, "seconds between flushes to disk")->check(CLI::PositiveNumber);
  app.add_option("--stats-out", stats_out, "write what was recorded (JSON) here at the end");
  CLI11_PARSE(app, argc, argv);

  try {
    pal::install_stop_signals();
    pal::LcmNode node(url);
    pal::Recorder rec(node, opt);
    spdlog::info("recording {} on {} into {}{}", opt.channels, url, opt.path, opt.lockstep ? " (lockstep)" : "");
    while (!pal::stop_requested()) {
      node.handle(50);
      rec.service(pal::monotonic_us());
    }
    node.drain();   // what had arrived before the stop is part of the record
    rec.leave();
    rec.flush();
    const auto& s = rec.stats();
    spdlog::info("stopped: {} messages ({} bytes) on {} channels, {} ticks, {} tick gaps, {} write errors",
                 s.events, s.bytes, s.per_channel.size(), s.ticks, s.tick_gaps, s.write_errors);
    if (!stats_out.empty()) {
      std::ofstream f(stats_out);
      if (!f) throw pal::Error("--stats-out {}: cannot write", stats_out);
      f << rec.stats_json() << "\n";
    }
    return s.write_errors ? 1 : 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
