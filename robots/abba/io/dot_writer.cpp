#include "robots/abba/io/dot_writer.hpp"

#include <fmt/format.h>

#include <sstream>

#include "robots/abba/core/network.hpp"

namespace abba::io {
namespace {

std::string id(const std::string& prefix, const std::string& name) {
  std::string out = "\"" + prefix + ":";
  for (char c : name) out += (c == '"' || c == '\\') ? '_' : c;
  return out + "\"";
}

std::string label(const std::string& name) {
  std::string out;
  for (char c : name) out += (c == '"' || c == '\\') ? '_' : c;
  return out;
}

}  // namespace

void write_dot(Network& net, std::ostream& out, const DotOptions& options) {
  out << "digraph abba {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\", fontsize=10];\n";
  for (FdId f = 0; f < net.fd_slots(); ++f) {
    if (!net.fd_alive(f)) continue;
    out << "  " << id("fd", net.fd_name(f)) << " [shape=box, style=rounded, label=\"" << label(net.fd_name(f))
        << "\"];\n";
  }
  for (CmId m = 0; m < net.cm_slots(); ++m) {
    if (!net.cm_alive(m)) continue;
    out << "  " << id("cm", net.cm_name(m)) << " [shape=box, label=\"" << label(net.cm_name(m)) << "\"];\n";
  }
  for (std::size_t g = 0; g < net.goals().size(); ++g) {
    const Goal& goal = net.goals()[g];
    const std::string text = net.literal_text(goal.lit);
    const std::string gid = id("goal", std::to_string(g));
    out << "  " << gid << " [shape=ellipse, label=\"goal: " << label(text)
        << (goal.kind == GoalKind::Permanent ? " (permanent)" : "") << "\"];\n";
    const std::string target = goal.lit.ref == Literal::Ref::Fd ? id("fd", net.fd_name(goal.lit.id))
                                                                 : id("marker", net.marker_name(goal.lit.id));
    out << "  " << target << " -> " << gid << " [style=bold, arrowhead=none];\n";
  }
  for (MarkerId k = 0; k < net.marker_count(); ++k) {
    out << "  " << id("marker", net.marker_name(k)) << " [shape=box, style=\"rounded,dashed\", label=\""
        << label(net.marker_name(k)) << "\"];\n";
    if (net.marker_binding(k) != kNone) {
      out << "  " << id("marker", net.marker_name(k)) << " -> " << id("fd", net.fd_name(net.marker_binding(k)))
          << " [style=dotted, label=\"bound\"];\n";
    }
  }
  // Precondition links: FD -> CM, white square at the CM.
  for (CmId m = 0; m < net.cm_slots(); ++m) {
    if (!net.cm_alive(m)) continue;
    for (const Literal& l : net.preconditions(m)) {
      const std::string src = l.ref == Literal::Ref::Fd ? id("fd", net.fd_name(l.id)) : id("marker", net.marker_name(l.id));
      out << "  " << src << " -> " << id("cm", net.cm_name(m)) << " [arrowhead=obox"
          << (l.negated ? ", style=dashed, label=\"not\"" : "") << "];\n";
    }
  }
  if (!options.derived) {
    for (CmId m = 0; m < net.cm_slots(); ++m) {
      if (!net.cm_alive(m)) continue;
      for (const auto& e : net.correlations(m)) {
        if (e.w == 0.0 || !net.fd_alive(e.fd)) continue;
        out << "  " << id("cm", net.cm_name(m)) << " -> " << id("fd", net.fd_name(e.fd))
            << fmt::format(" [style=dashed, label=\"{:.2f}{}\"];\n", e.w, e.fixed ? " (fixed)" : "");
      }
    }
  } else {
    auto lit = [&](const Link& l) { return (l.negated ? "!" : "") + label(net.fd_name(l.fd)); };
    for (const Link& l : net.successor_links()) {
      out << "  " << id("cm", net.cm_name(l.from)) << " -> " << id("cm", net.cm_name(l.to))
          << fmt::format(" [color=black, label=\"succ {} {:.2f}\"];\n", lit(l), l.weight);
    }
    for (const Link& l : net.predecessor_links()) {
      out << "  " << id("cm", net.cm_name(l.from)) << " -> " << id("cm", net.cm_name(l.to))
          << fmt::format(" [style=dotted, color=gray40, label=\"pred {} {:.2f}\"];\n", lit(l), l.weight);
    }
    for (const Link& l : net.conflictor_links()) {
      // Drawn from x (who inhibits) to n (the undoer), as inhibition flows.
      out << "  " << id("cm", net.cm_name(l.to)) << " -> " << id("cm", net.cm_name(l.from))
          << fmt::format(" [color=red, arrowhead=tee, label=\"confl {} {:.2f}\"];\n", lit(l), l.weight);
    }
  }
  out << "}\n";
}

std::string dot_string(Network& net, const DotOptions& options) {
  std::ostringstream ss;
  write_dot(net, ss, options);
  return ss.str();
}

}  // namespace abba::io
