// `abba_netnode`: one network as a unit of its own, ticked on the unit's clock in a
// scripted world, with its state on LCM, its commands obeyed and its learnt state kept.
// For watching a network in lcm-spy and steering it by hand:
//   abba_netnode config/networks/flo_sweep_dump.yaml --robot flo
//       --set abba.learnt_file=/tmp/flo.learnt.yaml
#include <memory>

#include <spdlog/spdlog.h>

#include "pal/unit/unit.hpp"
#include "robots/abba/io/network_yaml.hpp"
#include "robots/abba/lcm/network_node.hpp"

int main(int argc, char** argv) {
  pal::UnitMain m("abba_netnode", "abba_netnode: an ABBA network on LCM (ABBA_STATE_<ROBOT>, ABBA_COMMAND_<ROBOT>)");
  std::string network;
  std::string robot = "flo";
  m.app().add_option("network", network, "network YAML")->required();
  m.app().add_option("--robot", robot, "robot name (channel suffix)")->capture_default_str();
  const abba::Registry registry = abba::Registry::with_builtins();
  std::unique_ptr<abba::Network> net;
  std::unique_ptr<abba::lcm::NetworkNode> node;
  return m.run(argc, argv, [&](pal::Unit& u) {
    net = abba::io::load_network_file(network, registry);
    node = std::make_unique<abba::lcm::NetworkNode>(u, *net, registry, abba::lcm::NodeOptions::from_params(u.params(), robot));
    u.every(1.0 / net->params().tick_s, "abba_tick", [&](int64_t) { net->tick(); });
    spdlog::info("{}: {} CMs, {} FDs, ticking at {} Hz", network, net->cm_count(), net->fd_count(), 1.0 / net->params().tick_s);
  });
}
