// One spreading step (spec "One spreading step"): the six rules from the state at the
// start of the step, applied at once, then normalisation to the mean pi. The loops are
// branch-free over literal truth (a multiplication by 1 or 0 instead of an if), since
// whether a condition holds is unpredictable; adding an exact 0 changes no sum.
#include <algorithm>

#include "robots/abba/core/network.hpp"

namespace abba {

void Network::spread_step() {
  ensure_derived();
  compute_ready();
  const std::size_t ncm = cms_.size();
  for (auto& t : terms_) std::fill(t.begin(), t.end(), 0.0);
  double* sit = terms_[kSituation].data();
  double* goal = terms_[kGoal].data();
  double* prot = terms_[kProtection].data();
  double* succ = terms_[kSuccessor].data();
  double* pred = terms_[kPredecessor].data();
  double* conf = terms_[kConflictor].data();
  const double* a = a_.data();
  const std::size_t nlit = lit_true_.size();
  for (std::uint32_t l = 0; l < nlit; ++l) {
    const bool h = lit_holds(l);
    lit_true_[l] = h ? 1.0 : 0.0;
    lit_false_[l] = h ? 0.0 : 1.0;
    lit_true_conf_[l] = h ? lit_conf(l) : 0.0;
  }
  const double* ltc = lit_true_conf_.data();
  const double* lt = lit_true_.data();
  const double* lf = lit_false_.data();

  // 1. Situation: conf(l) * phi / n_l / |P[m]| for every precondition that holds.
  for (CmId m = 0; m < ncm; ++m) {
    double acc = 0.0;
    for (std::uint32_t i = pre_begin_[m]; i < pre_begin_[m + 1]; ++i) acc += ltc[pre_[i].lit] * pre_[i].coef;
    sit[m] = acc;
  }
  // 2. Goals that do not hold; 3. permanent goals that hold.
  for (const GoalRuntime& g : goal_rt_) {
    if (g.lit == kNone) continue;
    if (!lit_holds(g.lit)) {
      for (std::uint32_t i = g.act_begin; i < g.act_end; ++i) goal[goal_act_[i].m] += params_.gamma * goal_act_[i].coef;
    } else if (g.permanent) {
      for (std::uint32_t i = g.inh_begin; i < g.inh_end; ++i) prot[goal_inh_[i].m] -= params_.delta * goal_inh_[i].coef;
    }
  }
  // 4. Successors: a ready or active p feeds forward for each false defining literal.
  const double phi_gamma = params_.phi / params_.gamma;
  for (CmId p = 0; p < ncm; ++p) {
    if (!(ready_[p] != 0 || p == active_)) continue;
    const double ap = a[p] * phi_gamma;
    for (std::uint32_t i = succ_begin_[p]; i < succ_begin_[p + 1]; ++i) {
      const SuccEntry& e = succ_[i];
      succ[e.s] += ap * e.coef * lf[e.lit];
    }
  }
  // 5. Predecessors: an inactive s feeds backward for each false defining literal.
  for (CmId s = 0; s < ncm; ++s) {
    if (s == active_) continue;
    const double as = a[s];
    for (std::uint32_t i = pred_begin_[s]; i < pred_begin_[s + 1]; ++i) {
      const PredEntry& e = pred_[i];
      pred[e.p] += as * e.coef * lf[e.lit];
    }
  }
  // 6. Conflictors: x inhibits n for each true defining literal, unless n would inhibit x
  // by a strictly larger amount (the largest over the reverse links' literals). Links
  // are grouped by (x, n), so a group's maximum is complete when the group ends.
  const double delta_gamma = params_.delta / params_.gamma;
  double* amount = conf_amount_.data();
  double* gmax = conf_group_max_.data();
  for (CmId x = 0; x < ncm; ++x) {
    const double ax = a[x] * delta_gamma;
    for (std::uint32_t i = conf_begin_[x]; i < conf_begin_[x + 1]; ++i) {
      const ConfEntry& e = conf_[i];
      const double v = ax * e.coef * lt[e.lit];
      amount[i] = v;
      gmax[e.group] = std::max(i > 0 && conf_[i - 1].group == e.group ? gmax[e.group] : 0.0, v);
    }
  }
  for (std::size_t i = 0; i < conf_.size(); ++i) {
    const double v = amount[i];
    conf[conf_[i].n] -= gmax[conf_[i].reverse] > v ? 0.0 : v;
  }

  // Apply, clamp at 0, normalise to the mean pi.
  double sum = 0.0;
  for (CmId m = 0; m < ncm; ++m) {
    if (live_[m] == 0) continue;
    const double in = sit[m] + goal[m] + prot[m] + succ[m] + pred[m] + conf[m];
    const double v = a_[m] + in;
    a_[m] = v > 0.0 ? v : 0.0;
    sum += a_[m];
  }
  if (sum > 0.0) {
    const double k = params_.pi * static_cast<double>(alive_cms_) / sum;
    for (CmId m = 0; m < ncm; ++m) a_[m] *= k;
  }
  ++steps_;
  for (Observer* o : observers_) o->on_step(*this);
}

}  // namespace abba
