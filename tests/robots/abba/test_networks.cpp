// The networks of the paper and of Maes: Figure 8's sweep-and-dump network, the
// two-handed robot, the one-handed deadlock, the Sussman anomaly, and contingency.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/robots/abba/helpers.hpp"

namespace abba {
namespace {

class Recorder final : public Observer {
 public:
  struct Event {
    std::uint64_t tick;
    std::string cm;
  };
  void on_activated(const Network& net, CmId cm) override { events.push_back({net.current_tick(), net.cm_name(cm)}); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : events) out.push_back(e.cm);
    return out;
  }
  std::vector<Event> events;
};

bool has_link(const std::vector<Link>& links, const Network& net, const std::string& from, const std::string& to,
              const std::string& fd, bool negated) {
  return std::any_of(links.begin(), links.end(), [&](const Link& l) {
    return net.cm_name(l.from) == from && net.cm_name(l.to) == to && net.fd_name(l.fd) == fd && l.negated == negated;
  });
}

TEST(Figure8, DerivedLinksAreThoseOfFigure9) {
  auto net = test::load_file("flo_sweep_dump.yaml");
  const auto succ = net->successor_links();
  // Follow is a successor of ReverseTurn (which brings ObstacleOnLeft back).
  EXPECT_TRUE(has_link(succ, *net, "ReverseTurn", "Follow", "ObstacleOnLeft", false));
  // Follow and DumpLitter feed each other forward: Follow makes Timer expire
  // (DumpLitter's precondition), DumpLitter restarts it (Follow's !Timer).
  EXPECT_TRUE(has_link(succ, *net, "Follow", "DumpLitter", "Timer", false));
  EXPECT_TRUE(has_link(succ, *net, "DumpLitter", "Follow", "Timer", true));
  // Follow needs ObstacleOnLeft, DumpLitter drives away from the wall: a conflictor link
  // DumpLitter -> Follow (Follow inhibits DumpLitter), weight -W = 0.8.
  const auto conf = net->conflictor_links();
  ASSERT_TRUE(has_link(conf, *net, "DumpLitter", "Follow", "ObstacleOnLeft", false));
  for (const Link& l : conf) {
    if (net->cm_name(l.from) == "DumpLitter" && net->cm_name(l.to) == "Follow") {
      EXPECT_EQ(l.weight, 0.8);
    }
  }
  // Predecessor links are the reverse of the successor links.
  EXPECT_TRUE(has_link(net->predecessor_links(), *net, "Follow", "ReverseTurn", "ObstacleOnLeft", false));
}

TEST(Figure8, TimerAlternatesFollowAndDumpLitter) {
  auto net = test::load_file("flo_sweep_dump.yaml");
  Recorder rec;
  net->add_observer(&rec);
  const FdId timer = net->fd_id("Timer");
  std::vector<bool> timer_at_activation;
  std::string last;
  for (int t = 0; t < 700; ++t) {
    net->tick();
    if (net->active() != kNone && net->cm_name(net->active()) != last) {
      last = net->cm_name(net->active());
      if (last == "Follow" || last == "DumpLitter") timer_at_activation.push_back(net->holds(timer));
    }
  }
  std::vector<std::string> fd_seq;
  for (const auto& n : rec.names()) {
    if (n == "Follow" || n == "DumpLitter") fd_seq.push_back(n);
  }
  ASSERT_GE(fd_seq.size(), 10u);
  for (std::size_t i = 0; i < fd_seq.size(); ++i) {
    EXPECT_EQ(fd_seq[i], i % 2 == 0 ? "Follow" : "DumpLitter") << i;
    EXPECT_EQ(timer_at_activation[i], fd_seq[i] == "DumpLitter") << i;  // Timer decides which
  }
  // Every cycle is Follow, DumpLitter, ReverseTurn (back to the wall); no FrontHit, no Stop.
  for (const auto& n : rec.names()) EXPECT_NE(n, "Stop");
  // A Follow lasts until the 5 s timer (50 ticks of 0.1 s) expires.
  for (std::size_t i = 1; i + 1 < rec.events.size(); ++i) {
    if (rec.events[i].cm == "Follow") {
      const auto len = rec.events[i + 1].tick - rec.events[i].tick;
      EXPECT_GE(len, 40u);
      EXPECT_LE(len, 55u);
    }
  }
}

TEST(Figure8, FrontHitTriggersTheStopReflexThenFollowResumes) {
  auto net = test::load_file("flo_sweep_dump.yaml");
  Recorder rec;
  net->add_observer(&rec);
  for (int t = 0; t < 20; ++t) net->tick();
  ASSERT_EQ(net->cm_name(net->active()), "Follow");
  net->tick([](Network& n) { n.set_fd_value(n.fd_id("FrontHit"), 1.0); });
  const std::uint64_t hit = net->current_tick();
  for (int t = 0; t < 30; ++t) net->tick();
  auto it = std::find_if(rec.events.begin(), rec.events.end(), [](const auto& e) { return e.cm == "Stop"; });
  ASSERT_NE(it, rec.events.end());
  EXPECT_LE(it->tick - hit, 5u);  // within half a second
  ASSERT_NE(it + 1, rec.events.end());
  EXPECT_EQ((it + 1)->cm, "Follow");
}

struct RunResult {
  std::vector<std::string> sequence;
  long long reached = -1;  // tick at which all of the named conditions first hold
};

RunResult run_until(Network& net, const std::vector<std::string>& conds, int ticks) {
  Recorder rec;
  net.add_observer(&rec);
  RunResult r;
  for (int t = 0; t < ticks; ++t) {
    net.tick();
    bool all = true;
    for (const auto& c : conds) all = all && net.holds(net.parse_literal(c));
    if (all) {
      r.reached = static_cast<long long>(net.current_tick());
      break;
    }
  }
  net.remove_observer(&rec);
  r.sequence = rec.names();
  return r;
}

TEST(Maes, TwoHandedRobotSandsThenPaints) {
  auto net = test::load_file("maes/two_handed_robot.yaml");
  const RunResult r = run_until(*net, {"BoardSanded", "SelfPainted"}, 200);
  ASSERT_GE(r.reached, 0);
  EXPECT_TRUE(net->goals().empty());  // both once-only goals achieved and dropped
  const auto sand = std::find_if(r.sequence.begin(), r.sequence.end(),
                                 [](const std::string& s) { return s.rfind("SandBoard", 0) == 0; });
  const auto paint = std::find(r.sequence.begin(), r.sequence.end(), "SprayPaintSelf");
  ASSERT_NE(sand, r.sequence.end());
  ASSERT_NE(paint, r.sequence.end());
  EXPECT_LT(sand, paint);  // painting makes the robot non-operational: sanding first
  EXPECT_EQ(r.sequence, (std::vector<std::string>{"PickUpSanderRight", "PickUpBoardLeft", "SandBoardInHand",
                                                  "PlaceBoardInVise", "PickUpSprayerLeft", "SprayPaintSelf"}));
}

TEST(Maes, OneHandedRobotDeadlocksUnderConflictorInhibition) {
  auto net = test::load_file("maes/one_handed_robot.yaml");
  const RunResult r = run_until(*net, {"BoardSanded"}, 500);
  EXPECT_EQ(r.reached, -1);
  EXPECT_EQ(r.sequence, (std::vector<std::string>{"PickUpSander"}));
  // The one thing it could do, put the sander down, is the only ready CM, and the two
  // sanding modules (which need the sander in hand) inhibit it to zero.
  const CmId put = net->cm_id("PutDownSander");
  for (CmId m = 0; m < net->cm_slots(); ++m) EXPECT_EQ(net->ready(m), m == put) << net->cm_name(m);
  EXPECT_EQ(net->activation(put), 0.0);
  const double positive = net->input(put, kSituation) + net->input(put, kPredecessor) + net->input(put, kSuccessor);
  EXPECT_LT(net->input(put, kConflictor), -positive);
  EXPECT_LT(net->theta(), 1e-10);  // the threshold decayed towards 0 in vain
  // Without conflictor inhibition (delta = 0) the same world gets going again.
  auto free_net = test::load_file("maes/one_handed_robot.yaml");
  Params p = free_net->params();
  p.delta = 0.0;
  free_net->set_params(p);
  const RunResult r0 = run_until(*free_net, {"BoardSanded"}, 500);
  EXPECT_GT(r0.sequence.size(), 1u);
}

TEST(Maes, SussmanAnomalyReachesBothGoals) {
  auto net = test::load_file("maes/sussman_anomaly.yaml");
  const RunResult r = run_until(*net, {"OnAB", "OnBC"}, 300);
  ASSERT_GE(r.reached, 0);
  EXPECT_EQ(r.sequence.front(), "MoveBFromTableToC");  // the greedy step of the anomaly
  EXPECT_EQ(r.sequence.back(), "MoveAFromTableToB");
}

TEST(Maes, SussmanOrderDependsOnDelta) {
  auto run = [](const std::string& file, double delta) {
    auto net = test::load_file(file);
    Params p = net->params();
    p.delta = delta;
    net->set_params(p);
    return run_until(*net, {"OnAB", "OnBC"}, 300);
  };
  // Stack-or-unstack moves: protection of the achieved goal B-on-C (delta) delays undoing
  // it; from delta 40 on it is never undone and A cannot be freed: the anomaly's trap.
  long long prev = -1;
  for (double d : {0.0, 10.0, 20.0, 30.0}) {
    const RunResult r = run("maes/sussman_anomaly.yaml", d);
    ASSERT_GE(r.reached, 0) << "delta " << d;
    EXPECT_GE(r.reached, prev) << "delta " << d;
    prev = r.reached;
  }
  for (double d : {40.0, 50.0}) {
    const RunResult r = run("maes/sussman_anomaly.yaml", d);
    EXPECT_EQ(r.reached, -1) << "delta " << d;
    EXPECT_EQ(r.sequence, (std::vector<std::string>{"MoveBFromTableToC"}));
  }
  // Moves between any two places: without protection the network wanders (it undoes each
  // goal it achieves); with a little protection it takes a six-move plan.
  const RunResult r0 = run("maes/sussman_anomaly_any_moves.yaml", 0.0);
  const RunResult r10 = run("maes/sussman_anomaly_any_moves.yaml", 10.0);
  ASSERT_GE(r0.reached, 0);
  ASSERT_GE(r10.reached, 0);
  EXPECT_GT(r0.sequence.size(), 2 * r10.sequence.size());
  EXPECT_EQ(r10.sequence, (std::vector<std::string>{"MoveBFromTableToC", "MoveBFromCToTable", "MoveCFromAToTable",
                                                    "MoveBFromTableToA", "MoveBFromAToC", "MoveAFromTableToB"}));
  EXPECT_NE(std::vector<std::string>(r0.sequence.begin(), r0.sequence.begin() + 6), r10.sequence);
}

// Records W[cm][fd] each time cm is deactivated (after its learning sample).
class CorrAtDeactivation final : public Observer {
 public:
  CorrAtDeactivation(CmId cm, FdId fd) : cm_(cm), fd_(fd) {}
  void on_deactivated(const Network& net, CmId cm) override {
    if (cm == cm_) values.push_back(net.correlation(cm_, fd_));
  }
  std::vector<double> values;

 private:
  CmId cm_;
  FdId fd_;
};

const char* kPaths = R"(
fds:
  - {name: AtA, init: 1}
  - {name: AtB}
  - {name: AtD}
cms:
  - {name: ForwardAD, pre: [AtA], corr: {AtD: 0.9, AtA: -0.9}, effects: {AtD: 1, AtA: 0}, duration: 3}
  - {name: ForwardAB, pre: [AtA], corr: {AtB: 0.9, AtA: -0.9}, effects: {AtB: 1, AtA: 0}, duration: 3}
  - {name: ForwardBD, pre: [AtB], corr: {AtD: 0.9, AtB: -0.9}, effects: {AtD: 1, AtB: 0}, duration: 3}
goals:
  - {cond: AtD, kind: permanent}
)";

TEST(Contingency, FailingCmLosesItsCorrelationUntilTheNextBestPathIsTaken) {
  auto net = test::load(kPaths);
  const CmId ad = net->cm_id("ForwardAD"), ab = net->cm_id("ForwardAB"), bd = net->cm_id("ForwardBD");
  const FdId at_a = net->fd_id("AtA"), at_b = net->fd_id("AtB"), at_d = net->fd_id("AtD");
  Recorder rec;
  net->add_observer(&rec);
  // Whenever the robot is at D, put it back at A for the next trial.
  auto reset = [&](Network& n) {
    if (n.confidence(at_d) > 0.5) {
      n.set_fd_value(at_d, 0.0);
      n.set_fd_value(at_b, 0.0);
      n.set_fd_value(at_a, 1.0);
    }
  };
  for (int t = 0; t < 200; ++t) net->tick(reset);
  // The direct path works: only ForwardAD is used.
  ASSERT_GE(rec.events.size(), 5u);
  for (const auto& e : rec.events) EXPECT_EQ(e.cm, "ForwardAD");
  const double w_before = net->correlation(ad, at_d);
  EXPECT_GT(w_before, 0.9);  // reinforced by success
  // An obstacle: ForwardAD's effect stops happening (the robot stays at A). Switched on
  // just after an activation of ForwardAD, so that no success is pending.
  for (int t = 0; t < 50; ++t) {
    const CmId was = net->active();
    net->tick(reset);
    if (net->active() == ad && was != ad) break;
  }
  ASSERT_EQ(net->active(), ad);
  const double w_before_failures = net->correlation(ad, at_d);
  static_cast<ScriptedCm*>(net->cm_impl(ad))->set_effects({});
  rec.events.clear();
  CorrAtDeactivation watch(ad, at_d);
  net->add_observer(&watch);
  std::size_t first_other = 0;
  for (int t = 0; t < 2000 && first_other == 0; ++t) {
    net->tick(reset);
    for (std::size_t i = 0; i < rec.events.size(); ++i) {
      if (rec.events[i].cm != "ForwardAD") {
        first_other = i;
        break;
      }
    }
  }
  net->remove_observer(&watch);
  const std::vector<double>& w_after_failures = watch.values;
  ASSERT_GT(first_other, 0u) << "the next-best path was never selected";
  EXPECT_EQ(rec.events[first_other].cm, "ForwardAB");
  // Each failure lowered the correlation of ForwardAD with AtD.
  ASSERT_GE(w_after_failures.size(), 1u);
  double prev = w_before_failures;
  for (double w : w_after_failures) {
    EXPECT_LT(w, prev);
    prev = w;
  }
  // The detour is completed: ForwardAB then ForwardBD reaches D.
  bool reached = false;
  for (int t = 0; t < 200 && !reached; ++t) {
    net->tick();
    reached = net->holds(at_d);
  }
  EXPECT_TRUE(reached);
  EXPECT_TRUE(std::any_of(rec.events.begin(), rec.events.end(), [](const auto& e) { return e.cm == "ForwardBD"; }));
  EXPECT_LT(net->correlation(ad, at_d), w_before);
  EXPECT_GT(net->correlation(bd, at_d), 0.5);
  (void)ab;
}

}  // namespace
}  // namespace abba
