#include "tests/robots/abba/dense_reference.hpp"

#include <algorithm>
#include <random>

#include "robots/abba/core/builtin_nodes.hpp"

namespace abba::dense {

bool DenseNetwork::ready(int m) const {
  const double T = params.T;
  for (int f = 0; f < nfd; ++f) {
    const std::int8_t s = p(m, f);
    if (s == 0) continue;
    const bool h = C[f] > T;
    if ((s > 0) != h) return false;
  }
  return true;
}

void DenseNetwork::step() {
  const double T = params.T, R = params.R;
  const std::size_t n = static_cast<std::size_t>(ncm);
  for (auto& t : terms) t.assign(n, 0.0);
  std::vector<std::uint8_t> holds(nfd), rdy(n);
  for (int f = 0; f < nfd; ++f) holds[f] = C[f] > T;
  for (int m = 0; m < ncm; ++m) rdy[m] = ready(m);
  auto lholds = [&](int f, bool neg) { return (holds[f] != 0) != neg; };
  auto conf = [&](int f, bool neg) { return neg ? 1.0 - C[f] : C[f]; };
  auto e = [&](int m, int f, bool neg) { return neg ? -w(m, f) : w(m, f); };
  auto li = [](int f, bool neg) { return 2 * f + (neg ? 1 : 0); };

  // Counts over literals.
  std::vector<int> n_l(2 * nfd, 0), npos(2 * nfd, 0), nneg(2 * nfd, 0), psize(n, 0);
  for (int m = 0; m < ncm; ++m) {
    for (int f = 0; f < nfd; ++f) {
      if (p(m, f) != 0) {
        ++n_l[li(f, p(m, f) < 0)];
        ++psize[m];
      }
      for (bool neg : {false, true}) {
        if (e(m, f, neg) > R) ++npos[li(f, neg)];
        if (e(m, f, neg) < -R) ++nneg[li(f, neg)];
      }
    }
  }
  auto has = [&](int m, int f, bool neg) { return p(m, f) == (neg ? -1 : 1); };
  // Divisors.
  std::vector<int> Dp(n, 0), Ds(n, 0), Dc(n, 0);
  for (int m = 0; m < ncm; ++m) {
    for (int f = 0; f < nfd; ++f) {
      for (bool neg : {false, true}) {
        const int l = li(f, neg);
        const int others = n_l[l] - (has(m, f, neg) ? 1 : 0);
        bool goal_act = false, goal_inh = false;
        for (const auto& g : goals) {
          if (g.fd == f && g.negated == neg) {
            goal_act = goal_act || e(m, f, neg) > R;
            goal_inh = goal_inh || (g.permanent && e(m, f, neg) < -R);
          }
        }
        if ((others > 0 && e(m, f, neg) > R) || goal_act) ++Dp[m];
        if ((others > 0 && e(m, f, neg) < -R) || goal_inh) ++Dc[m];
      }
      if (p(m, f) != 0) {
        const bool neg = p(m, f) < 0;
        const int succ_in = npos[li(f, neg)] - (e(m, f, neg) > R ? 1 : 0);
        if (succ_in > 0) ++Ds[m];
      }
    }
  }
  auto& sit = terms[kSituation];
  auto& gl = terms[kGoal];
  auto& prot = terms[kProtection];
  auto& succ = terms[kSuccessor];
  auto& pred = terms[kPredecessor];
  auto& cnf = terms[kConflictor];
  // 1.
  for (int m = 0; m < ncm; ++m) {
    for (int f = 0; f < nfd; ++f) {
      if (p(m, f) == 0) continue;
      const bool neg = p(m, f) < 0;
      if (lholds(f, neg)) sit[m] += conf(f, neg) * params.phi / n_l[li(f, neg)] / psize[m];
    }
  }
  // 2, 3.
  for (const auto& g : goals) {
    const bool h = lholds(g.fd, g.negated);
    int na = 0, ni = 0;
    for (int m = 0; m < ncm; ++m) {
      if (e(m, g.fd, g.negated) > R) ++na;
      if (e(m, g.fd, g.negated) < -R) ++ni;
    }
    for (int m = 0; m < ncm; ++m) {
      const double em = e(m, g.fd, g.negated);
      if (!h && em > R) gl[m] += em * params.gamma / na / Dp[m];
      if (h && g.permanent && em < -R) prot[m] -= (-em) * params.delta / ni / Dc[m];
    }
  }
  // 4, 5, 6: scan every owner's row, then every other CM.
  for (int s = 0; s < ncm; ++s) {
    for (int f = 0; f < nfd; ++f) {
      if (p(s, f) == 0) continue;
      const bool neg = p(s, f) < 0;
      const int l = li(f, neg);
      if (!lholds(f, neg)) {
        const int kpred = npos[l] - (e(s, f, neg) > R ? 1 : 0);
        for (int q = 0; q < ncm; ++q) {
          if (q == s) continue;
          const double eq = e(q, f, neg);
          if (eq <= R) continue;
          if (rdy[q] || q == active) succ[s] += A[q] * (params.phi / params.gamma) * eq / (n_l[l] - (has(q, f, neg) ? 1 : 0)) / Ds[s];
          if (s != active) pred[q] += A[s] * eq / kpred / Dp[q];
        }
      } else {
        const int kc = nneg[l] - (e(s, f, neg) < -R ? 1 : 0);
        for (int q = 0; q < ncm; ++q) {
          if (q == s) continue;
          const double eq = e(q, f, neg);
          if (eq >= -R) continue;
          const double amount = A[s] * (params.delta / params.gamma) * (-eq) / kc / Dc[q];
          // Would q inhibit s by more, for some literal of q's that holds and s undoes?
          double rev = 0.0;
          for (int f2 = 0; f2 < nfd; ++f2) {
            if (p(q, f2) == 0) continue;
            const bool neg2 = p(q, f2) < 0;
            if (!lholds(f2, neg2)) continue;
            const double es = e(s, f2, neg2);
            if (es >= -R) continue;
            const int kc2 = nneg[li(f2, neg2)] - (e(q, f2, neg2) < -R ? 1 : 0);
            rev = std::max(rev, A[q] * (params.delta / params.gamma) * (-es) / kc2 / Dc[s]);
          }
          if (amount > 0.0 && !(rev > amount)) cnf[q] -= amount;
        }
      }
    }
  }
  double sum = 0.0;
  for (int m = 0; m < ncm; ++m) {
    const double v = A[m] + sit[m] + gl[m] + prot[m] + succ[m] + pred[m] + cnf[m];
    A[m] = v > 0.0 ? v : 0.0;
    sum += A[m];
  }
  if (sum > 0.0) {
    for (int m = 0; m < ncm; ++m) A[m] *= params.pi * ncm / sum;
  }
}

int DenseNetwork::select() {
  int winner = -1;
  double best = theta;
  for (int m = 0; m < ncm; ++m) {
    if (A[m] > best && ready(m)) {
      winner = m;
      best = A[m];
    }
  }
  if (winner >= 0) {
    if (winner != active) {
      active = winner;
      theta = params.theta;
    }
  } else {
    theta *= 0.9;
    if (active >= 0 && !ready(active)) active = -1;
  }
  return active;
}

DenseNetwork from_network(Network& net) {
  DenseNetwork d;
  d.params = net.params();
  d.ncm = static_cast<int>(net.cm_slots());
  d.nfd = static_cast<int>(net.fd_slots());
  d.W.assign(static_cast<std::size_t>(d.ncm) * d.nfd, 0.0);
  d.P.assign(static_cast<std::size_t>(d.ncm) * d.nfd, 0);
  d.C.resize(d.nfd);
  for (int f = 0; f < d.nfd; ++f) d.C[f] = net.confidence(static_cast<FdId>(f));
  for (int m = 0; m < d.ncm; ++m) {
    for (const Literal& l : net.preconditions(static_cast<CmId>(m))) {
      d.P[static_cast<std::size_t>(m) * d.nfd + l.id] = l.negated ? -1 : 1;
    }
    for (const auto& e : net.correlations(static_cast<CmId>(m))) d.W[static_cast<std::size_t>(m) * d.nfd + e.fd] = e.w;
  }
  for (const auto& g : net.goals()) d.goals.push_back({static_cast<int>(g.lit.id), g.lit.negated, g.kind == GoalKind::Permanent});
  d.A.resize(d.ncm);
  for (int m = 0; m < d.ncm; ++m) d.A[m] = net.activation(static_cast<CmId>(m));
  d.active = net.active() == kNone ? -1 : static_cast<int>(net.active());
  d.theta = net.theta();
  return d;
}

std::unique_ptr<Network> random_network(int ncm, int nfd, unsigned seed, int n_goals) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), corr(-1.0, 1.0);
  std::uniform_int_distribution<int> count(1, 5), fd(0, nfd - 1);
  auto net = std::make_unique<Network>(Params{});
  for (int f = 0; f < nfd; ++f) {
    FdSpec s;
    s.name = "f" + std::to_string(f);
    s.init = unit(rng);
    net->add_fd(s, std::make_unique<ScriptedFd>(s.init));
  }
  for (int m = 0; m < ncm; ++m) {
    CmSpec s;
    s.name = "m" + std::to_string(m);
    std::vector<int> used;
    for (int i = 0, k = count(rng); i < k; ++i) {
      const int f = fd(rng);
      if (std::find(used.begin(), used.end(), f) != used.end()) continue;
      used.push_back(f);
      s.pre.push_back((unit(rng) < 0.5 ? "!" : "") + ("f" + std::to_string(f)));
    }
    used.clear();
    for (int i = 0, k = count(rng); i < k; ++i) {
      const int f = fd(rng);
      if (std::find(used.begin(), used.end(), f) != used.end()) continue;
      used.push_back(f);
      s.corr.emplace_back("f" + std::to_string(f), corr(rng));
    }
    net->add_cm(s, std::make_unique<ScriptedCm>(std::vector<std::pair<FdId, double>>{}, 1, false));
  }
  for (int g = 0; g < n_goals; ++g) {
    Literal lit;
    lit.id = static_cast<FdId>(fd(rng));
    lit.negated = unit(rng) < 0.5;
    net->set_goal(lit, g % 3 == 2 ? GoalKind::Permanent : GoalKind::Once);
  }
  net->update_conditions(0.0);  // confidences from the FDs, goals that hold dropped
  return net;
}

}  // namespace abba::dense
