#pragma once
// Joh's FD and CM types for ABBA's registry, so that config/networks/joh.yaml declares the
// network (paper section 2.2).
//   FDs: joh_vision_ok (VisionOk), joh_free_ahead (FreeAhead), joh_litter_in_view
//        (LitterInView), joh_bump (Bump), joh_flo_in_view (FloInView), joh_dump_announced
//        (DumpAnnounced), joh_flo_dumping (FloDumping: a dump Joh can watch), joh_pile_known
//        (PileKnown), joh_at_pile (AtPile).
//   CMs: joh_wander (obstacle avoidance on free space), joh_sonar_wander (on sonar alone),
//        joh_vacuum (servo on litter with the PID until driven over), joh_bump_reflex,
//        joh_track_flo, joh_look_for_flo, joh_goto_pile, joh_search_pile.
#include "robots/abba/core/registry.hpp"
#include "robots/joh/blackboard.hpp"

namespace joh {

void register_joh_types(abba::Registry& registry, Blackboard& bb);

}  // namespace joh
