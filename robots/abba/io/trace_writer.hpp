#pragma once
// The JSONL trace: one object per selection (per tick in deterministic mode), with tick,
// step, theta, active, A, C, in (the six terms of the last step), W (non-zero
// correlations), and, beyond the fields, ready and goals. Doubles are printed in
// their shortest form that reads back to the same bits.
#include <ostream>
#include <string>

#include "robots/abba/core/observer.hpp"

namespace abba::io {

class TraceWriter final : public Observer {
 public:
  explicit TraceWriter(std::ostream& out) : out_(out) {}
  void on_selection(const Network& net) override;

 private:
  std::ostream& out_;
  std::string line_;
};

// One trace record for the network's current state.
std::string trace_record(const Network& net);
std::string json_escape(const std::string& s);

}  // namespace abba::io
