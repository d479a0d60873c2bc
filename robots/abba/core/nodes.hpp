#pragma once
// The two kinds of node a network is made of (paper 3.1). Robots implement these; the
// network only calls them at the points the spec's tick order names.
#include <cstdint>

#include "robots/abba/core/types.hpp"

namespace abba {

class Network;

// What an FD sees when it updates: the network's clock (sim or wall time, supplied by
// whoever runs the network) and the tick count.
struct FdContext {
  double now_s = 0.0;
  std::uint64_t tick = 0;
};

// A feature detector delivers one condition with a confidence in [0,1].
class FeatureDetector {
 public:
  virtual ~FeatureDetector() = default;
  // Called at step 1 of every tick (100 Hz in real-time mode); returns the confidence.
  virtual double update(const FdContext& ctx) = 0;
  // Sets the condition from outside (a script, a scripted CM's effects, a GUI). Returns
  // false for FDs that read only their sensors.
  virtual bool set(double /*confidence*/, const FdContext& /*ctx*/) { return false; }
};

// What a CM sees while it runs. It may set FDs through the network (a scripted CM's
// effects); it must not add or remove nodes from inside these calls.
struct CmContext {
  double now_s = 0.0;
  std::uint64_t tick = 0;
  std::uint64_t ticks_active = 0;  // iterations so far in this activation, this one included
  Network& net;
};

enum class CmStatus : std::uint8_t { Running, Finished };

// A competence module: activated when selected, iterated at the control rate while it is
// active, deactivated when it loses the selection or stops being ready.
class CompetenceModule {
 public:
  virtual ~CompetenceModule() = default;
  virtual void activate(CmContext& /*ctx*/) {}
  // Finished asks the network to deactivate it at the next selection (one learning
  // sample); it may then be selected again at once if it is still the winner.
  virtual CmStatus iterate(CmContext& ctx) = 0;
  virtual void deactivate(CmContext& /*ctx*/) {}
};

}  // namespace abba
