#pragma once
// Graphviz of a network in the paper's notation (Figures 7-9): CMs as rectangles, FDs as
// rounded rectangles, precondition links FD -> CM ending in a white square (dashed for
// negative preconditions, labelled "not"), correlation links CM -> FD dashed with their
// values, goals as ellipses on their FD. With derived links: successor (solid, normal
// head), predecessor (dotted) and conflictor (red, tee head) links between CMs.
#include <ostream>
#include <string>

namespace abba {
class Network;
}

namespace abba::io {

struct DotOptions {
  bool derived = false;  // draw the activation links instead of the correlation links
};

void write_dot(Network& net, std::ostream& out, const DotOptions& options = {});
std::string dot_string(Network& net, const DotOptions& options = {});

}  // namespace abba::io
