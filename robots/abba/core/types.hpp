#pragma once
// Plain identifiers and value types shared by every part of the ABBA core.
#include <cstdint>
#include <limits>
#include <string>

namespace abba {

using CmId = std::uint32_t;      // slot of a competence module; never reused, so stable
using FdId = std::uint32_t;      // slot of a feature detector; never reused
using MarkerId = std::uint32_t;  // slot of a marker (indexical)
inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// The network's global parameters (paper section 3.2). tick_s and steps_per_tick extend
// the schema: the length of a tick in deterministic mode and the spreading steps
// per tick.
struct Params {
  double pi = 20.0;
  double theta = 45.0;  // theta0, the initial and reset threshold
  double phi = 20.0;
  double gamma = 70.0;
  double delta = 50.0;
  double T = 0.5;
  double R = 0.1;
  double prior_strength = 10.0;
  double tick_s = 0.01;
  int steps_per_tick = 1;
};

// A precondition or goal as declared: an FD or a marker, possibly negated ("!X").
struct Literal {
  enum class Ref : std::uint8_t { Fd, Marker };
  Ref ref = Ref::Fd;
  std::uint32_t id = kNone;
  bool negated = false;
  friend bool operator==(const Literal&, const Literal&) = default;
};

enum class GoalKind : std::uint8_t { Once, Permanent };

struct Goal {
  Literal lit;
  GoalKind kind = GoalKind::Once;
};

// Indices of the six input terms of a spreading step, in the trace's order.
enum Term : int { kSituation = 0, kGoal, kProtection, kSuccessor, kPredecessor, kConflictor, kTermCount };

}  // namespace abba
