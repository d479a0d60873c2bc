#include "robots/abba/io/trace_writer.hpp"

#include <fmt/format.h>

#include "robots/abba/core/network.hpp"

namespace abba::io {

std::string json_escape(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += ch;
    }
  }
  return out + "\"";
}

std::string trace_record(const Network& net) {
  std::string s;
  s.reserve(256);
  const std::uint64_t tick = net.current_tick();
  fmt::format_to(std::back_inserter(s), "{{\"tick\":{},\"step\":{},\"theta\":{},\"active\":", tick, net.steps(),
                 net.theta());
  s += net.active() == kNone ? std::string("null") : json_escape(net.cm_name(net.active()));
  s += ",\"A\":{";
  bool first = true;
  for (CmId m = 0; m < net.cm_slots(); ++m) {
    if (!net.cm_alive(m)) continue;
    fmt::format_to(std::back_inserter(s), "{}{}:{}", first ? "" : ",", json_escape(net.cm_name(m)), net.activation(m));
    first = false;
  }
  s += "},\"C\":{";
  first = true;
  for (FdId f = 0; f < net.fd_slots(); ++f) {
    if (!net.fd_alive(f)) continue;
    fmt::format_to(std::back_inserter(s), "{}{}:{}", first ? "" : ",", json_escape(net.fd_name(f)), net.confidence(f));
    first = false;
  }
  s += "},\"in\":{";
  first = true;
  for (CmId m = 0; m < net.cm_slots(); ++m) {
    if (!net.cm_alive(m)) continue;
    fmt::format_to(std::back_inserter(s), "{}{}:[{},{},{},{},{},{}]", first ? "" : ",", json_escape(net.cm_name(m)),
                   net.input(m, kSituation), net.input(m, kGoal), net.input(m, kProtection),
                   net.input(m, kSuccessor), net.input(m, kPredecessor), net.input(m, kConflictor));
    first = false;
  }
  s += "},\"W\":{";
  first = true;
  for (CmId m = 0; m < net.cm_slots(); ++m) {
    if (!net.cm_alive(m)) continue;
    bool any = false;
    for (const auto& e : net.correlations(m)) {
      if (e.w == 0.0 || !net.fd_alive(e.fd)) continue;
      if (!any) {
        fmt::format_to(std::back_inserter(s), "{}{}:{{", first ? "" : ",", json_escape(net.cm_name(m)));
        first = false;
      }
      fmt::format_to(std::back_inserter(s), "{}{}:{}", any ? "," : "", json_escape(net.fd_name(e.fd)), e.w);
      any = true;
    }
    if (any) s += "}";
  }
  s += "},\"ready\":[";
  first = true;
  // ready as of the selection; recomputed from the literals so that this stays const.
  for (CmId m = 0; m < net.cm_slots(); ++m) {
    if (!net.cm_alive(m)) continue;
    bool r = true;
    for (const Literal& l : net.preconditions(m)) r = r && net.holds(l);
    if (!r) continue;
    s += (first ? "" : ",") + json_escape(net.cm_name(m));
    first = false;
  }
  s += "],\"goals\":[";
  first = true;
  for (const auto& g : net.goals()) {
    s += (first ? "" : ",") +
         json_escape(net.literal_text(g.lit) + (g.kind == GoalKind::Permanent ? " (permanent)" : ""));
    first = false;
  }
  s += "]}";
  return s;
}

void TraceWriter::on_selection(const Network& net) {
  line_ = trace_record(net);
  out_ << line_ << '\n';
}

}  // namespace abba::io
