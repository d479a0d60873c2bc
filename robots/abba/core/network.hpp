#pragma once
// An ABBA network: FDs, CMs, correlations, goals and markers, the derived links, the six
// spreading rules, selection and learning, exactly as ABBA-SPEC.md states. No I/O, no
// threads (see RealtimeRunner), no allocation in a spreading step once the links are
// derived. Not thread-safe by itself.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "robots/abba/core/correlation.hpp"
#include "robots/abba/core/nodes.hpp"
#include "robots/abba/core/observer.hpp"
#include "robots/abba/core/registry.hpp"
#include "robots/abba/core/snapshot.hpp"
#include "robots/abba/core/spec.hpp"
#include "robots/abba/core/types.hpp"

namespace abba {

// A derived link, for tests, DOT and GUIs. successor: from p to s; predecessor: from s to
// p; conflictor: from n (the undoer) to x (whose precondition it undoes; x inhibits n).
struct Link {
  CmId from = kNone;
  CmId to = kNone;
  FdId fd = kNone;  // the defining literal, resolved
  bool negated = false;
  double weight = 0.0;
};

struct Divisors {
  int dp = 0, ds = 0, dc = 0;
};

// The correlation entry of one (CM, FD) pair.
struct CorrEntry {
  FdId fd = kNone;
  CorrCounts counts;
  double w = 0.0;
  bool fixed = false;
};

class Network : private BuildContext {
 public:
  explicit Network(Params params = {});
  ~Network() override;
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  const Params& params() const { return params_; }
  void set_params(const Params& p);  // theta keeps its value; links are re-derived

  // ---- structure (all may be called between ticks while the network runs) ----
  FdId add_fd(const FdSpec& spec, const Registry& registry);
  FdId add_fd(const FdSpec& spec, std::unique_ptr<FeatureDetector> impl);
  // The spec's pre/corr/fixed name FDs or markers that must exist; errors are ConfigError
  // naming the key ("pre[1]", "corr.X", ...).
  CmId add_cm(const CmSpec& spec, const Registry& registry);
  CmId add_cm(const CmSpec& spec, std::unique_ptr<CompetenceModule> impl);
  // Removing the active CM deactivates it first (with its learning sample). Removing an FD
  // removes the preconditions, goals and correlations that name it and unbinds markers.
  void remove_cm(CmId cm);
  void remove_fd(FdId fd);
  MarkerId add_marker(const std::string& name, FdId bound = kNone);
  void bind_marker(MarkerId marker, FdId fd);  // kNone unbinds
  void add_precondition(CmId cm, const Literal& lit);
  bool remove_precondition(CmId cm, const Literal& lit);
  void set_goal(const Literal& lit, GoalKind kind);  // replaces the kind of an equal goal
  bool drop_goal(const Literal& lit);
  // Marks the current structure as the declared one: what is added or removed later is
  // what a learnt state records.
  void mark_declared();

  // ---- names ----
  CmId cm_id(const std::string& name) const;  // kNone when absent
  FdId fd_id(const std::string& name) const override;
  MarkerId marker_id(const std::string& name) const;
  const std::string& cm_name(CmId cm) const { return cms_.at(cm).spec.name; }
  const std::string& fd_name(FdId fd) const { return fds_.at(fd).spec.name; }
  const std::string& marker_name(MarkerId m) const { return markers_.at(m).name; }
  // "X" or "!X" with X an FD or a marker; throws ConfigError otherwise.
  Literal parse_literal(const std::string& text) const;
  std::string literal_text(const Literal& lit) const;

  // ---- introspection ----
  std::size_t cm_slots() const { return cms_.size(); }
  std::size_t fd_slots() const { return fds_.size(); }
  std::size_t marker_count() const { return markers_.size(); }
  bool cm_alive(CmId cm) const { return cm < cms_.size() && cms_[cm].alive; }
  bool fd_alive(FdId fd) const { return fd < fds_.size() && fds_[fd].alive; }
  std::size_t cm_count() const { return alive_cms_; }
  std::size_t fd_count() const { return alive_fds_; }
  const CmSpec& cm_spec(CmId cm) const { return cms_.at(cm).spec; }
  const FdSpec& fd_spec(FdId fd) const { return fds_.at(fd).spec; }
  bool cm_declared(CmId cm) const { return cms_.at(cm).declared; }
  bool fd_declared(FdId fd) const { return fds_.at(fd).declared; }
  const std::vector<std::string>& removed_declared_cms() const { return removed_cms_; }
  const std::vector<std::string>& removed_declared_fds() const { return removed_fds_; }
  CompetenceModule* cm_impl(CmId cm) { return cms_.at(cm).impl.get(); }
  FeatureDetector* fd_impl(FdId fd) { return fds_.at(fd).impl.get(); }
  const std::vector<Literal>& preconditions(CmId cm) const { return cms_.at(cm).pre; }
  FdId marker_binding(MarkerId m) const { return markers_.at(m).fd; }
  const std::vector<Goal>& goals() const { return goals_; }

  double activation(CmId cm) const { return a_.at(cm); }
  // Sets an activation directly (tools and tests that work rules out by hand).
  void set_activation(CmId cm, double a);
  double confidence(FdId fd) const { return c_.at(fd); }
  bool holds(FdId fd) const { return holds_fd_.at(fd) != 0; }
  bool holds(const Literal& lit) const;
  bool ready(CmId cm);  // derives links first if needed
  CmId active() const { return active_; }
  // The active CM's name, "" when none is active.
  std::string active_name() const { return active_ == kNone ? std::string() : cm_name(active_); }
  double theta() const { return theta_; }
  std::uint64_t ticks() const { return ticks_; }  // ticks started (step 1 reached)
  // Index of the tick in progress (0 for the first), or of the last one between ticks.
  std::uint64_t current_tick() const { return ticks_ == 0 ? 0 : ticks_ - 1; }
  std::uint64_t steps() const { return steps_; }
  double now_s() const { return now_s_; }
  // The six input terms of the last step; protection and conflictor are <= 0.
  double input(CmId cm, Term term) const { return terms_[term].at(cm); }

  double correlation(CmId cm, FdId fd) const;
  const CorrEntry* correlation_entry(CmId cm, FdId fd) const;
  const std::vector<CorrEntry>& correlations(CmId cm) const { return cms_.at(cm).corr; }
  // A designer's prior w (counts of prior_strength) or, when fixed, a hard-wired value.
  void set_correlation(CmId cm, FdId fd, double w, bool fixed = false);
  // Restores learnt counts (load); w is recomputed from them unless fixed.
  void set_correlation_counts(CmId cm, FdId fd, const CorrCounts& counts, bool fixed, double fixed_w);

  std::vector<Link> successor_links();
  std::vector<Link> predecessor_links();
  std::vector<Link> conflictor_links();
  Divisors divisors(CmId cm);

  void snapshot(Snapshot& out);

  // ---- running ----
  // One deterministic tick (spec "One tick"): the clock becomes ticks()*tick_s, the
  // optional hook runs (a script setting FDs), FDs update and achieved once-only goals are
  // dropped, steps_per_tick spreading steps, selection, one iteration of the active CM.
  void tick(const std::function<void(Network&)>& before_update = {});
  // The phases, for RealtimeRunner (and tests).
  void update_conditions(double now_s);
  void spread_step();
  void select();
  void iterate_active();
  // Sets an FD's condition from outside (script, effects, GUI); false if it cannot be set.
  bool set_fd_value(FdId fd, double confidence);

  // ---- commands (the paper's GUI) ----
  // Makes cm the active CM for duration_s of network time, whatever its readiness or
  // activation; selection resumes afterwards. Learning samples are taken as usual.
  void manual_activate(CmId cm, double duration_s);
  bool manual_active() const { return manual_cm_ != kNone; }

  void add_observer(Observer* obs);
  void remove_observer(Observer* obs);

 private:
  struct FdSlot {
    FdSpec spec;
    std::unique_ptr<FeatureDetector> impl;
    bool alive = false;
    bool declared = false;
  };
  struct CmSlot {
    CmSpec spec;
    std::unique_ptr<CompetenceModule> impl;
    std::vector<Literal> pre;
    std::vector<CorrEntry> corr;  // sorted by fd
    bool alive = false;
    bool declared = false;
    bool finished = false;
  };
  struct MarkerSlot {
    std::string name;
    FdId fd = kNone;
  };
  // Hot, derived arrays (rebuilt by derive()).
  struct PreEntry {
    std::uint32_t lit;  // 2*fd + negated
    double coef;        // phi / n_l / |P[m]|
  };
  struct SuccEntry {  // rule 4, grouped by p
    CmId s;
    std::uint32_t lit;
    double coef;  // e(p,l) / k / Ds[s]
  };
  struct PredEntry {  // rule 5, grouped by s
    CmId p;
    std::uint32_t lit;
    double coef;  // e(p,l) / k / Dp[p]
  };
  struct ConfEntry {  // rule 6, grouped by x, then n
    CmId n;
    std::uint32_t lit;
    double coef;            // w / k / Dc[n]
    std::uint32_t group;    // index of the (x, n) group
    std::uint32_t reverse;  // index of the (n, x) group, kNone if none
  };
  struct GoalEntry {
    CmId m;
    double coef;  // e / n_g / Dp[m] (activation) or -e / n'_g / Dc[m] (inhibition)
  };
  struct GoalRuntime {
    std::uint32_t lit;  // kNone when its marker is unbound
    bool permanent;
    std::uint32_t act_begin, act_end, inh_begin, inh_end;
  };

  CmId add_cm_impl(const CmSpec& spec, std::unique_ptr<CompetenceModule> impl);
  Literal resolve_name(const std::string& text, const std::string& key) const;
  std::uint32_t resolve(const Literal& lit) const;  // 2*fd+neg or kNone
  void ensure_derived();
  void derive();
  void compute_ready();
  bool ready_now(CmId m) const;  // from the current conditions
  void activate(CmId cm);
  void deactivate(CmId cm);
  void learn(CmId cm);
  CorrEntry& corr_entry(CmSlot& slot, FdId fd);
  CmContext make_cm_context();
  FdContext fd_context() const { return FdContext{now_s_, current_tick()}; }
  bool lit_holds(std::uint32_t lit) const { return (holds_fd_[lit >> 1] != 0) != ((lit & 1u) != 0); }
  double lit_conf(std::uint32_t lit) const { return (lit & 1u) ? 1.0 - c_[lit >> 1] : c_[lit >> 1]; }
  void grow_cm_arrays();
  void grow_fd_arrays();

  Params params_;
  std::vector<FdSlot> fds_;
  std::vector<CmSlot> cms_;
  std::vector<MarkerSlot> markers_;
  std::vector<Goal> goals_;
  std::unordered_map<std::string, FdId> fd_names_;
  std::unordered_map<std::string, CmId> cm_names_;
  std::unordered_map<std::string, MarkerId> marker_names_;
  std::vector<std::string> removed_cms_, removed_fds_;
  std::size_t alive_cms_ = 0, alive_fds_ = 0;

  // State.
  std::vector<double> a_;               // activation per CM slot
  std::array<std::vector<double>, kTermCount> terms_;
  std::vector<double> c_;               // confidence per FD slot
  std::vector<std::uint8_t> holds_fd_;  // C > T per FD slot
  std::vector<std::uint8_t> ready_;
  // cms_[m].alive as bytes (rebuilt by derive(), which every add and remove triggers): the
  // step reads it for every CM, and a CmSlot is hundreds of bytes, a cache line apiece.
  std::vector<std::uint8_t> live_;
  std::vector<std::uint8_t> blocked_;   // a precondition names an unbound marker
  double theta_;
  CmId active_ = kNone;
  std::uint64_t active_ticks_ = 0;
  std::vector<std::uint8_t> act_holds_;  // holds(f) at the activation of active_
  std::size_t act_fd_slots_ = 0;
  CmId manual_cm_ = kNone;
  double manual_until_s_ = 0.0;
  std::vector<std::uint8_t> goal_held_;  // per goal: held at the last update (events)
  std::uint64_t ticks_ = 0, steps_ = 0;
  double now_s_ = 0.0;
  std::vector<Observer*> observers_;

  // Derived.
  bool dirty_ = true;
  std::vector<std::uint32_t> pre_begin_;  // per CM slot, into pre_
  std::vector<PreEntry> pre_;
  std::vector<std::uint32_t> succ_begin_;
  std::vector<SuccEntry> succ_;
  std::vector<std::uint32_t> pred_begin_;
  std::vector<PredEntry> pred_;
  std::vector<std::uint32_t> conf_begin_;
  std::vector<ConfEntry> conf_;
  std::vector<double> lit_true_conf_;   // per literal, per step: conf(l) if holds(l) else 0
  std::vector<double> lit_true_;        // per literal, per step: 1 if holds(l) else 0
  std::vector<double> lit_false_;       // per literal, per step: 1 if !holds(l) else 0
  std::vector<double> conf_amount_;     // scratch per conflictor link
  std::vector<double> conf_group_max_;  // scratch per (x, n) group, plus one that stays 0
  std::vector<GoalRuntime> goal_rt_;
  std::vector<GoalEntry> goal_act_, goal_inh_;
  std::vector<Link> succ_links_, conf_links_;  // for introspection
  std::vector<Divisors> divisors_;
};

}  // namespace abba
