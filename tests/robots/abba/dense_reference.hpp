#pragma once
// A straightforward dense implementation of ABBA-SPEC.md's spreading step and selection:
// correlations and preconditions as |CM| x |FD| matrices, every link found by scanning
// them in every step. It is the benchmark's baseline and the unit tests' oracle for the
// sparse core (same results up to the order of floating-point sums).
#include <array>
#include <cstdint>
#include <vector>

#include "robots/abba/core/network.hpp"

namespace abba::dense {

struct DenseNetwork {
  Params params;
  int ncm = 0, nfd = 0;
  std::vector<double> W;       // ncm x nfd correlations
  std::vector<std::int8_t> P;  // ncm x nfd: +1 precondition f, -1 precondition !f, 0 none
  std::vector<double> C;       // nfd confidences
  struct Goal {
    int fd;
    bool negated;
    bool permanent;
  };
  std::vector<Goal> goals;
  std::vector<double> A;
  std::array<std::vector<double>, kTermCount> terms;
  int active = -1;
  double theta = 0.0;

  void step();
  // Selection as the spec states (without learning): returns the active CM afterwards.
  int select();
  bool ready(int m) const;

 private:
  double w(int m, int f) const { return W[static_cast<std::size_t>(m) * nfd + f]; }
  std::int8_t p(int m, int f) const { return P[static_cast<std::size_t>(m) * nfd + f]; }
};

// Copies a network whose literals all name FDs (no markers); CM and FD slots must be alive.
DenseNetwork from_network(Network& net);

// A random network of ncm scripted CMs and nfd scripted FDs: 1..5 preconditions (3 on
// average, random sign) and 1..5 correlations in [-1,1] per CM, random confidences, and
// n_goals goals (every third permanent). Deterministic for a seed.
std::unique_ptr<Network> random_network(int ncm, int nfd, unsigned seed, int n_goals = 10);

}  // namespace abba::dense
