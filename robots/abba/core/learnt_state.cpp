#include "robots/abba/core/learnt_state.hpp"

#include "robots/abba/core/errors.hpp"
#include "robots/abba/core/network.hpp"

namespace abba {

LearntState export_learnt(const Network& net) {
  LearntState st;
  st.removed_fds = net.removed_declared_fds();
  st.removed_cms = net.removed_declared_cms();
  for (FdId f = 0; f < net.fd_slots(); ++f) {
    if (net.fd_alive(f) && !net.fd_declared(f)) st.added_fds.push_back(net.fd_spec(f));
  }
  for (MarkerId m = 0; m < net.marker_count(); ++m) {
    const FdId b = net.marker_binding(m);
    st.markers.push_back({net.marker_name(m), b == kNone ? std::string() : net.fd_name(b)});
  }
  for (CmId c = 0; c < net.cm_slots(); ++c) {
    if (!net.cm_alive(c)) continue;
    LearntState::Preconditions p{net.cm_name(c), {}};
    for (const Literal& l : net.preconditions(c)) p.pre.push_back(net.literal_text(l));
    if (!net.cm_declared(c)) {
      CmSpec spec = net.cm_spec(c);
      spec.pre = p.pre;
      spec.corr.clear();
      spec.fixed.clear();
      st.added_cms.push_back(std::move(spec));
    }
    st.preconditions.push_back(std::move(p));
    for (const CorrEntry& e : net.correlations(c)) {
      if (!net.fd_alive(e.fd)) continue;
      st.correlations.push_back({net.cm_name(c), net.fd_name(e.fd), e.counts, e.w, e.fixed});
    }
  }
  return st;
}

void import_learnt(Network& net, const LearntState& st, const Registry& registry) {
  for (const auto& name : st.removed_cms) {
    if (CmId c = net.cm_id(name); c != kNone) net.remove_cm(c);
  }
  for (const auto& name : st.removed_fds) {
    if (FdId f = net.fd_id(name); f != kNone) net.remove_fd(f);
  }
  for (const auto& spec : st.added_fds) {
    if (net.fd_id(spec.name) == kNone) net.add_fd(spec, registry);
  }
  for (const auto& m : st.markers) {
    MarkerId id = net.marker_id(m.name);
    if (id == kNone) id = net.add_marker(m.name);
    FdId f = kNone;
    if (!m.fd.empty()) {
      f = net.fd_id(m.fd);
      if (f == kNone) throw ConfigError("markers." + m.name, "undefined FD '" + m.fd + "'");
    }
    net.bind_marker(id, f);
  }
  for (const auto& spec : st.added_cms) {
    if (net.cm_id(spec.name) == kNone) {
      CmSpec s = spec;
      s.pre.clear();  // restored below with the other CMs' sets
      net.add_cm(s, registry);
    }
  }
  for (const auto& p : st.preconditions) {
    const CmId c = net.cm_id(p.cm);
    if (c == kNone) throw ConfigError("preconditions." + p.cm, "undefined CM '" + p.cm + "'");
    for (const Literal& l : std::vector<Literal>(net.preconditions(c))) net.remove_precondition(c, l);
    for (std::size_t i = 0; i < p.pre.size(); ++i) {
      Literal lit;
      try {
        lit = net.parse_literal(p.pre[i]);
      } catch (const ConfigError& e) {
        throw ConfigError("preconditions." + p.cm + "[" + std::to_string(i) + "]", e.message());
      }
      net.add_precondition(c, lit);
    }
  }
  for (const auto& e : st.correlations) {
    const CmId c = net.cm_id(e.cm);
    const FdId f = net.fd_id(e.fd);
    if (c == kNone) throw ConfigError("correlations." + e.cm, "undefined CM '" + e.cm + "'");
    if (f == kNone) throw ConfigError("correlations." + e.cm + "." + e.fd, "undefined FD '" + e.fd + "'");
    net.set_correlation_counts(c, f, e.counts, e.fixed, e.w);
  }
}

}  // namespace abba
