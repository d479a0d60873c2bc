// The derived links and divisors (spec "Derived links"), recomputed whenever a
// correlation, precondition, goal or marker changes, into flat arrays for the step.
#include <algorithm>
#include <unordered_map>

#include "robots/abba/core/network.hpp"

namespace abba {
namespace {

// Builds CSR offsets from per-key counts.
void offsets_from_counts(std::vector<std::uint32_t>& begin, const std::vector<std::uint32_t>& count) {
  begin.assign(count.size() + 1, 0);
  for (std::size_t i = 0; i < count.size(); ++i) begin[i + 1] = begin[i] + count[i];
}

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }

// Number of distinct literals per CM among (cm, lit) pairs.
std::vector<int> distinct_per_cm(std::vector<std::uint64_t>& pairs, std::size_t ncm) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<int> out(ncm, 0);
  for (std::uint64_t p : pairs) ++out[p >> 32];
  return out;
}

}  // namespace

void Network::ensure_derived() {
  if (dirty_) derive();
}

void Network::derive() {
  const std::size_t ncm = cms_.size();
  const std::size_t nfd = fds_.size();
  const std::size_t nlit = 2 * nfd;
  const double R = params_.R;

  // Resolved, distinct preconditions per CM (sorted literal ids) and n_l.
  std::vector<std::uint32_t> lits_begin(ncm + 1, 0);
  std::vector<std::uint32_t> lits;
  std::vector<std::uint32_t> psize(ncm, 0);
  std::vector<std::uint32_t> n_l(nlit, 0);
  blocked_.assign(ncm, 0);
  live_.assign(ncm, 0);
  for (CmId m = 0; m < ncm; ++m) live_[m] = cms_[m].alive ? 1 : 0;
  for (CmId m = 0; m < ncm; ++m) {
    lits_begin[m] = static_cast<std::uint32_t>(lits.size());
    const CmSlot& slot = cms_[m];
    if (!slot.alive) continue;
    const std::size_t first = lits.size();
    std::uint32_t unbound = 0;
    for (const Literal& l : slot.pre) {
      const std::uint32_t r = resolve(l);
      if (r == kNone) {
        ++unbound;
      } else {
        lits.push_back(r);
      }
    }
    std::sort(lits.begin() + static_cast<std::ptrdiff_t>(first), lits.end());
    lits.erase(std::unique(lits.begin() + static_cast<std::ptrdiff_t>(first), lits.end()), lits.end());
    blocked_[m] = unbound > 0 ? 1 : 0;
    psize[m] = static_cast<std::uint32_t>(lits.size() - first) + unbound;
    for (std::size_t i = first; i < lits.size(); ++i) ++n_l[lits[i]];
  }
  lits_begin[ncm] = static_cast<std::uint32_t>(lits.size());
  auto has_pre = [&](CmId m, std::uint32_t lit) {
    return std::binary_search(lits.begin() + lits_begin[m], lits.begin() + lits_begin[m + 1], lit);
  };

  // Correlations beyond the threshold, by FD: (cm, w).
  std::vector<std::uint32_t> cbf_count(nfd, 0);
  for (CmId m = 0; m < ncm; ++m) {
    if (!cms_[m].alive) continue;
    for (const auto& e : cms_[m].corr) {
      if (fds_[e.fd].alive && (e.w > R || e.w < -R)) ++cbf_count[e.fd];
    }
  }
  std::vector<std::uint32_t> cbf_begin;
  offsets_from_counts(cbf_begin, cbf_count);
  std::vector<std::pair<CmId, double>> cbf(cbf_begin[nfd]);
  {
    std::vector<std::uint32_t> fill(cbf_begin.begin(), cbf_begin.end() - 1);
    for (CmId m = 0; m < ncm; ++m) {
      if (!cms_[m].alive) continue;
      for (const auto& e : cms_[m].corr) {
        if (fds_[e.fd].alive && (e.w > R || e.w < -R)) cbf[fill[e.fd]++] = {m, e.w};
      }
    }
  }

  // Raw links, generated per owner s (or x) and literal.
  struct RawSucc {
    CmId p, s;
    std::uint32_t lit;
    double e;
    std::uint32_t kpred;  // predecessor links from s for lit
  };
  struct RawConf {
    CmId n, x;
    std::uint32_t lit;
    double w;
    std::uint32_t k;  // conflictor links into x for lit
  };
  std::vector<RawSucc> rsucc;
  std::vector<RawConf> rconf;
  std::vector<int> ds(ncm, 0);
  for (CmId s = 0; s < ncm; ++s) {
    if (!cms_[s].alive) continue;
    for (std::uint32_t i = lits_begin[s]; i < lits_begin[s + 1]; ++i) {
      const std::uint32_t lit = lits[i];
      const FdId f = lit >> 1;
      const bool neg = (lit & 1u) != 0;
      const std::size_t succ_first = rsucc.size(), conf_first = rconf.size();
      for (std::uint32_t j = cbf_begin[f]; j < cbf_begin[f + 1]; ++j) {
        const auto [p, w] = cbf[j];
        if (p == s) continue;
        const double e = neg ? -w : w;
        if (e > R) rsucc.push_back({p, s, lit, e, 0});
        if (e < -R) rconf.push_back({p, s, lit, -e, 0});
      }
      const auto kp = static_cast<std::uint32_t>(rsucc.size() - succ_first);
      for (std::size_t j = succ_first; j < rsucc.size(); ++j) rsucc[j].kpred = kp;
      const auto kc = static_cast<std::uint32_t>(rconf.size() - conf_first);
      for (std::size_t j = conf_first; j < rconf.size(); ++j) rconf[j].k = kc;
      if (kp > 0) ++ds[s];
    }
  }

  // Goals: the CMs each goal activates (e > R) and, if permanent, inhibits (e < -R).
  struct RawGoal {
    std::uint32_t goal;
    CmId m;
    double e;
  };
  std::vector<RawGoal> gact, ginh;
  std::vector<std::uint64_t> dp_pairs, dc_pairs;
  for (std::uint32_t g = 0; g < goals_.size(); ++g) {
    const std::uint32_t lit = resolve(goals_[g].lit);
    if (lit == kNone) continue;
    const FdId f = lit >> 1;
    const bool neg = (lit & 1u) != 0;
    for (std::uint32_t j = cbf_begin[f]; j < cbf_begin[f + 1]; ++j) {
      const auto [m, w] = cbf[j];
      const double e = neg ? -w : w;
      if (e > R) {
        gact.push_back({g, m, e});
        dp_pairs.push_back(pair_key(m, lit));
      }
      if (goals_[g].kind == GoalKind::Permanent && e < -R) {
        ginh.push_back({g, m, -e});
        dc_pairs.push_back(pair_key(m, lit));
      }
    }
  }
  for (const auto& l : rsucc) dp_pairs.push_back(pair_key(l.p, l.lit));
  for (const auto& l : rconf) dc_pairs.push_back(pair_key(l.n, l.lit));
  const std::vector<int> dp = distinct_per_cm(dp_pairs, ncm);
  const std::vector<int> dc = distinct_per_cm(dc_pairs, ncm);
  divisors_.assign(ncm, Divisors{});
  for (CmId m = 0; m < ncm; ++m) divisors_[m] = Divisors{dp[m], ds[m], dc[m]};

  // Rule 1.
  pre_begin_.assign(ncm + 1, 0);
  pre_.clear();
  for (CmId m = 0; m < ncm; ++m) {
    pre_begin_[m] = static_cast<std::uint32_t>(pre_.size());
    for (std::uint32_t i = lits_begin[m]; i < lits_begin[m + 1]; ++i) {
      const std::uint32_t lit = lits[i];
      pre_.push_back({lit, params_.phi / n_l[lit] / psize[m]});
    }
  }
  pre_begin_[ncm] = static_cast<std::uint32_t>(pre_.size());

  // Rule 4, grouped by p (stable within p: by s, then literal). k = successor links from
  // p for l = every other CM with l in its preconditions.
  {
    std::vector<std::uint32_t> count(ncm, 0);
    for (const auto& l : rsucc) ++count[l.p];
    offsets_from_counts(succ_begin_, count);
    succ_.assign(rsucc.size(), SuccEntry{});
    std::vector<std::uint32_t> fill(succ_begin_.begin(), succ_begin_.end() - 1);
    for (const auto& l : rsucc) {
      const std::uint32_t k = n_l[l.lit] - (has_pre(l.p, l.lit) ? 1u : 0u);
      succ_[fill[l.p]++] = {l.s, l.lit, l.e / k / ds[l.s]};
    }
  }
  // Rule 5, grouped by s (generation order).
  {
    std::vector<std::uint32_t> count(ncm, 0);
    for (const auto& l : rsucc) ++count[l.s];
    offsets_from_counts(pred_begin_, count);
    pred_.assign(rsucc.size(), PredEntry{});
    std::vector<std::uint32_t> fill(pred_begin_.begin(), pred_begin_.end() - 1);
    for (const auto& l : rsucc) pred_[fill[l.s]++] = {l.p, l.lit, l.e / l.kpred / dp[l.p]};
  }
  // Rule 6, grouped by x then n, with the (x, n) groups and their reverse groups.
  {
    std::stable_sort(rconf.begin(), rconf.end(), [](const RawConf& a, const RawConf& b) {
      return a.x != b.x ? a.x < b.x : a.n < b.n;
    });
    std::vector<std::uint32_t> count(ncm, 0);
    for (const auto& l : rconf) ++count[l.x];
    offsets_from_counts(conf_begin_, count);
    conf_.assign(rconf.size(), ConfEntry{});
    std::unordered_map<std::uint64_t, std::uint32_t> group_of;
    std::uint32_t groups = 0;
    for (std::size_t i = 0; i < rconf.size(); ++i) {
      const auto& l = rconf[i];
      if (i == 0 || rconf[i - 1].x != l.x || rconf[i - 1].n != l.n) group_of[pair_key(l.x, l.n)] = groups++;
      conf_[i] = {l.n, l.lit, l.w / l.k / dc[l.n], groups - 1, kNone};
    }
    for (std::size_t i = 0; i < rconf.size(); ++i) {
      auto it = group_of.find(pair_key(rconf[i].n, rconf[i].x));
      // No reverse link: the extra group, whose maximum is always 0.
      conf_[i].reverse = it != group_of.end() ? it->second : groups;
    }
    conf_amount_.assign(conf_.size(), 0.0);
    conf_group_max_.assign(groups + 1, 0.0);
  }
  // Rules 2 and 3.
  {
    goal_rt_.assign(goals_.size(), GoalRuntime{});
    goal_act_.clear();
    goal_inh_.clear();
    std::vector<std::uint32_t> nact(goals_.size(), 0), ninh(goals_.size(), 0);
    for (const auto& g : gact) ++nact[g.goal];
    for (const auto& g : ginh) ++ninh[g.goal];
    std::size_t ia = 0, ii = 0;
    for (std::uint32_t g = 0; g < goals_.size(); ++g) {
      GoalRuntime& rt = goal_rt_[g];
      rt.lit = resolve(goals_[g].lit);
      rt.permanent = goals_[g].kind == GoalKind::Permanent;
      rt.act_begin = static_cast<std::uint32_t>(goal_act_.size());
      for (; ia < gact.size() && gact[ia].goal == g; ++ia) {
        goal_act_.push_back({gact[ia].m, gact[ia].e / nact[g] / dp[gact[ia].m]});
      }
      rt.act_end = static_cast<std::uint32_t>(goal_act_.size());
      rt.inh_begin = static_cast<std::uint32_t>(goal_inh_.size());
      for (; ii < ginh.size() && ginh[ii].goal == g; ++ii) {
        goal_inh_.push_back({ginh[ii].m, ginh[ii].e / ninh[g] / dc[ginh[ii].m]});
      }
      rt.inh_end = static_cast<std::uint32_t>(goal_inh_.size());
    }
  }
  lit_true_conf_.assign(nlit, 0.0);
  lit_true_.assign(nlit, 0.0);
  lit_false_.assign(nlit, 0.0);
  // Introspection copies.
  succ_links_.clear();
  for (const auto& l : rsucc) succ_links_.push_back({l.p, l.s, l.lit >> 1, (l.lit & 1u) != 0, l.e});
  conf_links_.clear();
  for (const auto& l : rconf) conf_links_.push_back({l.n, l.x, l.lit >> 1, (l.lit & 1u) != 0, l.w});

  dirty_ = false;
}

void Network::compute_ready() {
  // Branch-free over the literals: their truth is random to the branch predictor.
  for (CmId m = 0; m < cms_.size(); ++m) {
    unsigned r = (live_[m] != 0 && blocked_[m] == 0) ? 1u : 0u;
    for (std::uint32_t i = pre_begin_[m]; i < pre_begin_[m + 1]; ++i) r &= lit_holds(pre_[i].lit) ? 1u : 0u;
    ready_[m] = static_cast<std::uint8_t>(r);
  }
}

}  // namespace abba
