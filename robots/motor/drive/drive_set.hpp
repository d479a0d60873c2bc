#pragma once
// The drive nodes of one robot's bus (node 1 left wheel, 2 right wheel, 3 tool) behind one
// frame entry point, as one `drive_node` process plays them.
#include <memory>
#include <vector>

#include "robots/motor/drive/drive_node.hpp"

namespace motor::drive {

class DriveSet {
 public:
  // `hardware[i]` drives `configs[i]`; both outlive nothing here but must outlive the set.
  DriveSet(const std::vector<DriveConfig>& configs, const std::vector<MotorHardware*>& hardware, DriveNode::Send send);

  void power_on(Time now);
  // Offers the frame to every node. Returns false (and counts it) when no node took it.
  bool on_frame(const pal::can::Frame& f, Time now);
  void update(Time now);

  size_t size() const { return nodes_.size(); }
  DriveNode& node(size_t i) { return *nodes_.at(i); }
  DriveNode* by_id(canopen::NodeId id);
  uint64_t unclaimed_frames() const { return unclaimed_; }

 private:
  std::vector<std::unique_ptr<DriveNode>> nodes_;
  uint64_t unclaimed_ = 0;
};

}  // namespace motor::drive
