#pragma once
// The canbus subcommands; each returns the process exit status.
#include <cstdint>
#include <string>
#include <vector>

namespace canbus {

struct DumpOptions {
  std::string url;
  std::vector<std::string> filters;
  bool timestamps = false;
  uint64_t count = 0;    // stop after this many frames (0: never)
  double seconds = 0;    // stop after this long (0: never)
};

struct SendOptions {
  std::string url;
  std::vector<std::string> frames;
};

struct StatOptions {
  std::string url;
  std::vector<std::string> filters;
  double seconds = 0;     // 0: until interrupted
  double interval = 1.0;  // seconds between rate lines
  uint64_t count = 0;     // stop once this many frames were counted (0: never)
  double idle = 0;        // stop this long after the last frame (0: never)
  uint64_t bitrate = 500000;
};

struct GenOptions {
  std::string url;
  double rate = 1000;  // frames per second, 0: as fast as the bus takes them
  uint64_t count = 1000;
  std::string id = "100";
  int dlc = 8;
};

int dump(const DumpOptions& o);
int send(const SendOptions& o);
int stat(const StatOptions& o);
int gen(const GenOptions& o);

}  // namespace canbus
