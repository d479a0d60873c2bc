#pragma once
// What a network has learnt or been changed into at run time, as plain data: correlation
// counts, nodes added and removed, current preconditions, marker bindings. Applied onto a
// network freshly built from the same declaration, it restores the learnt network.
#include <string>
#include <vector>

#include "robots/abba/core/correlation.hpp"
#include "robots/abba/core/registry.hpp"
#include "robots/abba/core/spec.hpp"

namespace abba {

class Network;

struct LearntState {
  std::vector<std::string> removed_fds;
  std::vector<std::string> removed_cms;
  std::vector<FdSpec> added_fds;
  std::vector<CmSpec> added_cms;  // with their current preconditions, without correlations
  struct Marker {
    std::string name;
    std::string fd;  // "" when unbound
  };
  std::vector<Marker> markers;
  struct Preconditions {
    std::string cm;
    std::vector<std::string> pre;  // "X" / "!X"
  };
  std::vector<Preconditions> preconditions;  // every CM's current set
  struct Corr {
    std::string cm;
    std::string fd;
    CorrCounts counts;
    double w = 0.0;
    bool fixed = false;
  };
  std::vector<Corr> correlations;
};

LearntState export_learnt(const Network& net);
// Throws ConfigError naming the entry when the state does not fit the network (an
// unknown CM or FD name, an unknown type).
void import_learnt(Network& net, const LearntState& state, const Registry& registry);

}  // namespace abba
