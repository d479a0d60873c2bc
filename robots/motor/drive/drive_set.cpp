#include "robots/motor/drive/drive_set.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>

namespace motor::drive {

DriveSet::DriveSet(const std::vector<DriveConfig>& configs, const std::vector<MotorHardware*>& hardware,
                   DriveNode::Send send) {
  if (configs.size() != hardware.size())
    throw std::invalid_argument(fmt::format("DriveSet: {} configs but {} motors", configs.size(), hardware.size()));
  std::set<int> ids;
  for (size_t i = 0; i < configs.size(); ++i) {
    if (!hardware[i]) throw std::invalid_argument(fmt::format("DriveSet: no motor for node {}", configs[i].node_id));
    if (!ids.insert(configs[i].node_id).second)
      throw std::invalid_argument(fmt::format("DriveSet: node id {} used twice", configs[i].node_id));
    nodes_.push_back(std::make_unique<DriveNode>(configs[i], *hardware[i], send));
  }
}

void DriveSet::power_on(Time now) {
  for (auto& n : nodes_) n->power_on(now);
}

bool DriveSet::on_frame(const pal::can::Frame& f, Time now) {
  bool taken = false;
  for (auto& n : nodes_) taken = n->on_frame(f, now) || taken;
  if (!taken) ++unclaimed_;
  return taken;
}

void DriveSet::update(Time now) {
  for (auto& n : nodes_) n->update(now);
}

DriveNode* DriveSet::by_id(canopen::NodeId id) {
  for (auto& n : nodes_)
    if (n->id() == id) return n.get();
  return nullptr;
}

}  // namespace motor::drive
