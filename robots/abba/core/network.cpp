// Structure of a network: nodes, names, literals, correlations, goals, markers, snapshot.
#include "robots/abba/core/network.hpp"

#include <algorithm>
#include <cmath>

#include "robots/abba/core/errors.hpp"

namespace abba {

Network::Network(Params params) : params_(params), theta_(params.theta) {}

Network::~Network() = default;

void Network::set_params(const Params& p) {
  params_ = p;
  dirty_ = true;
}

void Network::grow_cm_arrays() {
  const std::size_t n = cms_.size();
  a_.resize(n, 0.0);
  for (auto& t : terms_) t.resize(n, 0.0);
  ready_.resize(n, 0);
  blocked_.resize(n, 0);
}

void Network::grow_fd_arrays() {
  const std::size_t n = fds_.size();
  c_.resize(n, 0.0);
  holds_fd_.resize(n, 0);
}

// ---- names and literals ----

CmId Network::cm_id(const std::string& name) const {
  auto it = cm_names_.find(name);
  return it == cm_names_.end() ? kNone : it->second;
}

FdId Network::fd_id(const std::string& name) const {
  auto it = fd_names_.find(name);
  return it == fd_names_.end() ? kNone : it->second;
}

MarkerId Network::marker_id(const std::string& name) const {
  auto it = marker_names_.find(name);
  return it == marker_names_.end() ? kNone : it->second;
}

Literal Network::parse_literal(const std::string& text) const { return resolve_name(text, ""); }

Literal Network::resolve_name(const std::string& text, const std::string& key) const {
  const auto [name, negated] = parse_literal_name(text);
  Literal lit;
  lit.negated = negated;
  if (FdId f = fd_id(name); f != kNone) {
    lit.ref = Literal::Ref::Fd;
    lit.id = f;
    return lit;
  }
  if (MarkerId m = marker_id(name); m != kNone) {
    lit.ref = Literal::Ref::Marker;
    lit.id = m;
    return lit;
  }
  throw ConfigError(key, "undefined FD or marker '" + name + "'");
}

std::string Network::literal_text(const Literal& lit) const {
  const std::string& name = lit.ref == Literal::Ref::Fd ? fds_.at(lit.id).spec.name : markers_.at(lit.id).name;
  return (lit.negated ? "!" : "") + name;
}

std::uint32_t Network::resolve(const Literal& lit) const {
  FdId f = lit.id;
  if (lit.ref == Literal::Ref::Marker) f = lit.id < markers_.size() ? markers_[lit.id].fd : kNone;
  if (f == kNone || f >= fds_.size() || !fds_[f].alive) return kNone;
  return 2u * f + (lit.negated ? 1u : 0u);
}

bool Network::holds(const Literal& lit) const {
  const std::uint32_t r = resolve(lit);
  return r != kNone && lit_holds(r);
}

// ---- nodes ----

FdId Network::add_fd(const FdSpec& spec, const Registry& registry) {
  if (spec.name.empty()) throw ConfigError("name", "an FD needs a name");
  if (fd_id(spec.name) != kNone || marker_id(spec.name) != kNone) {
    throw ConfigError("name", "duplicate FD or marker name '" + spec.name + "'");
  }
  return add_fd(spec, registry.make_fd(spec, *this));
}

FdId Network::add_fd(const FdSpec& spec, std::unique_ptr<FeatureDetector> impl) {
  if (spec.name.empty()) throw ConfigError("name", "an FD needs a name");
  if (fd_id(spec.name) != kNone || marker_id(spec.name) != kNone) {
    throw ConfigError("name", "duplicate FD or marker name '" + spec.name + "'");
  }
  if (!(spec.init >= 0.0 && spec.init <= 1.0)) throw ConfigError("init", "confidence must be in [0,1]");
  const FdId id = static_cast<FdId>(fds_.size());
  FdSlot slot;
  slot.spec = spec;
  slot.impl = std::move(impl);
  slot.alive = true;
  fds_.push_back(std::move(slot));
  grow_fd_arrays();
  c_[id] = spec.init;
  holds_fd_[id] = spec.init > params_.T ? 1 : 0;
  fd_names_[spec.name] = id;
  ++alive_fds_;
  dirty_ = true;
  return id;
}

CmId Network::add_cm(const CmSpec& spec, const Registry& registry) {
  if (spec.name.empty()) throw ConfigError("name", "a CM needs a name");
  if (cm_id(spec.name) != kNone) throw ConfigError("name", "duplicate CM name '" + spec.name + "'");
  if (!spec.effects.empty() && spec.type != "scripted") {
    throw ConfigError("effects", "only scripted CMs have effects (type is '" + spec.type + "')");
  }
  // Validate names before the factory runs, so that errors name the spec's own keys.
  for (std::size_t i = 0; i < spec.pre.size(); ++i) resolve_name(spec.pre[i], "pre[" + std::to_string(i) + "]");
  return add_cm_impl(spec, registry.make_cm(spec, *this));
}

CmId Network::add_cm(const CmSpec& spec, std::unique_ptr<CompetenceModule> impl) {
  if (spec.name.empty()) throw ConfigError("name", "a CM needs a name");
  if (cm_id(spec.name) != kNone) throw ConfigError("name", "duplicate CM name '" + spec.name + "'");
  return add_cm_impl(spec, std::move(impl));
}

CmId Network::add_cm_impl(const CmSpec& spec, std::unique_ptr<CompetenceModule> impl) {
  CmSlot slot;
  for (std::size_t i = 0; i < spec.pre.size(); ++i) {
    const Literal lit = resolve_name(spec.pre[i], "pre[" + std::to_string(i) + "]");
    if (std::find(slot.pre.begin(), slot.pre.end(), lit) == slot.pre.end()) slot.pre.push_back(lit);
  }
  std::vector<std::pair<FdId, double>> priors;
  for (const auto& [name, w] : spec.corr) {
    const FdId f = fd_id(name);
    if (f == kNone) throw ConfigError("corr." + name, "undefined FD '" + name + "'");
    if (!(w >= -1.0 && w <= 1.0)) throw ConfigError("corr." + name, "correlation must be in [-1,1]");
    priors.emplace_back(f, w);
  }
  std::vector<FdId> fixed;
  for (std::size_t i = 0; i < spec.fixed.size(); ++i) {
    const FdId f = fd_id(spec.fixed[i]);
    if (f == kNone) throw ConfigError("fixed[" + std::to_string(i) + "]", "undefined FD '" + spec.fixed[i] + "'");
    fixed.push_back(f);
  }
  const CmId id = static_cast<CmId>(cms_.size());
  slot.spec = spec;
  slot.impl = std::move(impl);
  slot.alive = true;
  cms_.push_back(std::move(slot));
  grow_cm_arrays();
  cm_names_[spec.name] = id;
  ++alive_cms_;
  for (const auto& [f, w] : priors) set_correlation(id, f, w, false);
  for (FdId f : fixed) {
    CorrEntry& e = corr_entry(cms_[id], f);
    e.fixed = true;
  }
  dirty_ = true;
  return id;
}

void Network::remove_cm(CmId cm) {
  if (!cm_alive(cm)) return;
  if (active_ == cm) deactivate(cm);
  if (manual_cm_ == cm) manual_cm_ = kNone;
  CmSlot& slot = cms_[cm];
  if (slot.declared) removed_cms_.push_back(slot.spec.name);
  cm_names_.erase(slot.spec.name);
  slot.alive = false;
  slot.impl.reset();
  slot.pre.clear();
  slot.corr.clear();
  a_[cm] = 0.0;
  for (auto& t : terms_) t[cm] = 0.0;
  ready_[cm] = 0;
  --alive_cms_;
  dirty_ = true;
}

void Network::remove_fd(FdId fd) {
  if (!fd_alive(fd)) return;
  for (auto& slot : cms_) {
    std::erase_if(slot.pre, [&](const Literal& l) { return l.ref == Literal::Ref::Fd && l.id == fd; });
    std::erase_if(slot.corr, [&](const CorrEntry& e) { return e.fd == fd; });
  }
  for (std::size_t i = goals_.size(); i-- > 0;) {
    if (goals_[i].lit.ref == Literal::Ref::Fd && goals_[i].lit.id == fd) {
      goals_.erase(goals_.begin() + static_cast<std::ptrdiff_t>(i));
      goal_held_.erase(goal_held_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  for (auto& m : markers_) {
    if (m.fd == fd) m.fd = kNone;
  }
  FdSlot& slot = fds_[fd];
  if (slot.declared) removed_fds_.push_back(slot.spec.name);
  fd_names_.erase(slot.spec.name);
  slot.alive = false;
  slot.impl.reset();
  c_[fd] = 0.0;
  holds_fd_[fd] = 0;
  --alive_fds_;
  dirty_ = true;
}

MarkerId Network::add_marker(const std::string& name, FdId bound) {
  if (name.empty()) throw ConfigError("name", "a marker needs a name");
  if (fd_id(name) != kNone || marker_id(name) != kNone) {
    throw ConfigError("name", "duplicate FD or marker name '" + name + "'");
  }
  if (bound != kNone && !fd_alive(bound)) throw ConfigError("fd", "marker bound to an undefined FD");
  const MarkerId id = static_cast<MarkerId>(markers_.size());
  markers_.push_back(MarkerSlot{name, bound});
  marker_names_[name] = id;
  dirty_ = true;
  return id;
}

void Network::bind_marker(MarkerId marker, FdId fd) {
  if (marker >= markers_.size()) throw ConfigError("marker", "undefined marker");
  if (fd != kNone && !fd_alive(fd)) throw ConfigError("fd", "marker bound to an undefined FD");
  markers_[marker].fd = fd;
  dirty_ = true;
}

void Network::add_precondition(CmId cm, const Literal& lit) {
  if (!cm_alive(cm)) throw ConfigError("cm", "undefined CM");
  auto& pre = cms_[cm].pre;
  if (std::find(pre.begin(), pre.end(), lit) == pre.end()) pre.push_back(lit);
  dirty_ = true;
}

bool Network::remove_precondition(CmId cm, const Literal& lit) {
  if (!cm_alive(cm)) return false;
  const bool removed = std::erase(cms_[cm].pre, lit) > 0;
  dirty_ = dirty_ || removed;
  return removed;
}

void Network::set_goal(const Literal& lit, GoalKind kind) {
  for (auto& g : goals_) {
    if (g.lit == lit) {
      g.kind = kind;
      dirty_ = true;
      return;
    }
  }
  goals_.push_back(Goal{lit, kind});
  goal_held_.push_back(holds(lit) ? 1 : 0);
  dirty_ = true;
}

bool Network::drop_goal(const Literal& lit) {
  for (std::size_t i = 0; i < goals_.size(); ++i) {
    if (goals_[i].lit == lit) {
      goals_.erase(goals_.begin() + static_cast<std::ptrdiff_t>(i));
      goal_held_.erase(goal_held_.begin() + static_cast<std::ptrdiff_t>(i));
      dirty_ = true;
      return true;
    }
  }
  return false;
}

void Network::mark_declared() {
  for (auto& s : cms_) s.declared = s.alive;
  for (auto& s : fds_) s.declared = s.alive;
  removed_cms_.clear();
  removed_fds_.clear();
}

// ---- correlations ----

CorrEntry& Network::corr_entry(CmSlot& slot, FdId fd) {
  auto it = std::lower_bound(slot.corr.begin(), slot.corr.end(), fd,
                             [](const CorrEntry& e, FdId f) { return e.fd < f; });
  if (it == slot.corr.end() || it->fd != fd) {
    CorrEntry e;
    e.fd = fd;
    it = slot.corr.insert(it, e);
  }
  return *it;
}

const CorrEntry* Network::correlation_entry(CmId cm, FdId fd) const {
  const auto& corr = cms_.at(cm).corr;
  auto it = std::lower_bound(corr.begin(), corr.end(), fd, [](const CorrEntry& e, FdId f) { return e.fd < f; });
  return it != corr.end() && it->fd == fd ? &*it : nullptr;
}

double Network::correlation(CmId cm, FdId fd) const {
  const CorrEntry* e = correlation_entry(cm, fd);
  return e == nullptr ? 0.0 : e->w;
}

void Network::set_correlation(CmId cm, FdId fd, double w, bool fixed) {
  if (!cm_alive(cm)) throw ConfigError("cm", "undefined CM");
  if (!fd_alive(fd)) throw ConfigError("fd", "undefined FD");
  if (!(w >= -1.0 && w <= 1.0)) throw ConfigError("corr", "correlation must be in [-1,1]");
  CorrEntry& e = corr_entry(cms_[cm], fd);
  e.counts = prior_counts(w, params_.prior_strength);
  e.w = w;  // exactly w (see prior_counts)
  e.fixed = fixed;
  dirty_ = true;
}

void Network::set_correlation_counts(CmId cm, FdId fd, const CorrCounts& counts, bool fixed, double w) {
  if (!cm_alive(cm)) throw ConfigError("cm", "undefined CM");
  if (!fd_alive(fd)) throw ConfigError("fd", "undefined FD");
  CorrEntry& e = corr_entry(cms_[cm], fd);
  e.counts = counts;
  e.fixed = fixed;
  e.w = w;
  dirty_ = true;
}

// ---- introspection ----

void Network::set_activation(CmId cm, double a) {
  if (!cm_alive(cm)) throw ConfigError("cm", "undefined CM");
  if (!(a >= 0.0)) throw ConfigError("activation", "must be >= 0");
  a_[cm] = a;
}

bool Network::ready(CmId cm) {
  ensure_derived();
  compute_ready();
  return cm_alive(cm) && ready_[cm] != 0;
}

std::vector<Link> Network::successor_links() {
  ensure_derived();
  return succ_links_;
}

std::vector<Link> Network::predecessor_links() {
  ensure_derived();
  std::vector<Link> out = succ_links_;
  for (auto& l : out) std::swap(l.from, l.to);
  return out;
}

std::vector<Link> Network::conflictor_links() {
  ensure_derived();
  return conf_links_;
}

Divisors Network::divisors(CmId cm) {
  ensure_derived();
  return divisors_.at(cm);
}

void Network::snapshot(Snapshot& out) {
  ensure_derived();
  compute_ready();
  out.tick = ticks_;
  out.step = steps_;
  out.theta = theta_;
  out.active = active_name();
  out.cm.clear();
  out.activation.clear();
  out.ready.clear();
  out.inputs.clear();
  out.fd.clear();
  out.confidence.clear();
  out.corr.clear();
  out.goals.clear();
  std::vector<std::int32_t> fd_index(fds_.size(), -1);
  for (FdId f = 0; f < fds_.size(); ++f) {
    if (!fds_[f].alive) continue;
    fd_index[f] = static_cast<std::int32_t>(out.fd.size());
    out.fd.push_back(fds_[f].spec.name);
    out.confidence.push_back(c_[f]);
  }
  for (CmId m = 0; m < cms_.size(); ++m) {
    if (!cms_[m].alive) continue;
    const auto ci = static_cast<std::int32_t>(out.cm.size());
    out.cm.push_back(cms_[m].spec.name);
    out.activation.push_back(a_[m]);
    out.ready.push_back(ready_[m]);
    std::array<double, 6> in{};
    for (int t = 0; t < kTermCount; ++t) in[static_cast<std::size_t>(t)] = terms_[static_cast<std::size_t>(t)][m];
    out.inputs.push_back(in);
    for (const auto& e : cms_[m].corr) {
      if (e.w != 0.0 && fd_index[e.fd] >= 0) out.corr.push_back({ci, fd_index[e.fd], e.w});
    }
  }
  for (const auto& g : goals_) {
    out.goals.push_back(literal_text(g.lit) + (g.kind == GoalKind::Permanent ? " (permanent)" : ""));
  }
}

void Network::add_observer(Observer* obs) { observers_.push_back(obs); }

void Network::remove_observer(Observer* obs) { std::erase(observers_, obs); }

}  // namespace abba
