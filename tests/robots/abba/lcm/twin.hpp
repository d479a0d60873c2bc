#pragma once
// The same network run in the test thread, with the same changes made through the API at
// the same steps: what the robot's network must be, number for number.
#include <functional>
#include <map>
#include <memory>

#include "harness.hpp"

namespace abba::lcm::test {

class Twin {
 public:
  explicit Twin(const std::string& network = "flo_sweep_dump.yaml") : net(load(network)) {}
  // Runs change on the network when it has done `step` spreading steps (before the next tick).
  void at(std::uint64_t step, std::function<void(Network&)> change) { changes_[step] = std::move(change); }
  const Snapshot& at_step(std::uint64_t step) {
    while (net->steps() < step) {
      apply_due();
      net->tick();
    }
    apply_due();
    net->snapshot(snap_);
    return snap_;
  }
  std::unique_ptr<Network> net;

 private:
  void apply_due() {
    auto it = changes_.find(net->steps());
    if (it != changes_.end() && !done_.count(it->first)) {
      it->second(*net);
      done_[it->first] = true;
    }
  }
  std::map<std::uint64_t, std::function<void(Network&)>> changes_;
  std::map<std::uint64_t, bool> done_;
  Snapshot snap_;
};

}  // namespace abba::lcm::test
