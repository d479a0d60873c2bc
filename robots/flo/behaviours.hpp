#pragma once
// Flo's FD and CM types for ABBA's registry (Figure 8): registered by name so that
// config/networks/flo.yaml declares the network.
//   FDs: flo_left_wall (ObstacleOnLeft), flo_front_hit (FrontHit); Timer is the builtin
//        timer, Cleaning a scripted condition (the goal).
//   CMs: flo_follow, flo_dump (key `timer`: the FD it restarts), flo_reverse_turn, flo_stop.
#include "robots/abba/core/registry.hpp"
#include "robots/flo/blackboard.hpp"

namespace flo {

void register_flo_types(abba::Registry& registry, Blackboard& bb);

}  // namespace flo
