// Correlation learning: the four cases, the N/(N+1) decay, designer priors (corr == w
// exactly), fixed correlations, and learning through selection.
#include <gtest/gtest.h>

#include "robots/abba/core/correlation.hpp"
#include "tests/robots/abba/helpers.hpp"

namespace abba {
namespace {

using test::cm;
using test::fd;

TEST(Learning, PriorCountsGiveExactlyW) {
  for (double w : {0.8, -1.0, 1.0, 0.0, 0.3, -0.6, 1.0 / 3.0, 0.123456789, -0.987654321}) {
    Network net;
    fd(net, "f", 0.0);
    const CmId m = cm(net, "M", {}, {{"f", w}});
    const CorrEntry* e = net.correlation_entry(m, 0);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->w, w);  // exactly
    EXPECT_EQ(net.correlation(m, 0), w);
    const double a = w < 0 ? -w : w;
    EXPECT_EQ(e->counts.bt, 10.0 * (w > 0 ? w : 0.0));
    EXPECT_EQ(e->counts.bf, 10.0 * (w < 0 ? -w : 0.0));
    EXPECT_EQ(e->counts.rt, 10.0 * (1.0 - a) / 2.0);
    EXPECT_EQ(e->counts.rf, e->counts.rt);
    // The counts stand for w: the formula gives it up to rounding.
    EXPECT_NEAR(correlation_of(e->counts), w, 1e-15);
  }
}

TEST(Learning, FormulaAndDecayByHand) {
  CorrCounts c;  // no prior
  EXPECT_EQ(correlation_of(c), 0.0);
  add_sample(c, Sample::RemainedTrue);  // N = 0: decay factor 0, then Rt = 1
  EXPECT_EQ(c.rt, 1.0);
  EXPECT_EQ(correlation_of(c), 0.5);  // (0 + 1)/2
  add_sample(c, Sample::BecameFalse);  // decay 1/2: Rt = 0.5; Bf = 1; N = 1.5
  EXPECT_EQ(c.rt, 0.5);
  EXPECT_EQ(c.bf, 1.0);
  EXPECT_DOUBLE_EQ(correlation_of(c), (0.5 - 2.0) / 3.0);  // -0.5
  add_sample(c, Sample::BecameTrue);  // decay 1.5/2.5 = 0.6: Rt 0.3, Bf 0.6; Bt 1; N 1.9
  EXPECT_DOUBLE_EQ(c.rt, 0.3);
  EXPECT_DOUBLE_EQ(c.bf, 0.6);
  EXPECT_EQ(c.bt, 1.0);
  EXPECT_DOUBLE_EQ(correlation_of(c), ((2.0 + 0.3) - 1.2) / 3.8);

  CorrCounts r;
  add_sample(r, Sample::RemainedFalse);
  EXPECT_EQ(correlation_of(r), -0.5);
  CorrCounts b;
  add_sample(b, Sample::BecameTrue);
  EXPECT_EQ(correlation_of(b), 1.0);
}

TEST(Learning, ClassifiesTheFourCases) {
  EXPECT_EQ(classify(false, true), Sample::BecameTrue);
  EXPECT_EQ(classify(true, false), Sample::BecameFalse);
  EXPECT_EQ(classify(true, true), Sample::RemainedTrue);
  EXPECT_EQ(classify(false, false), Sample::RemainedFalse);
}

// Activates M by hand, changes the world, and lets selection deactivate it (M is no
// longer ready), which takes one sample per FD.
struct LearnRig {
  Network net;
  CmId m;
  LearnRig() {
    fd(net, "go", 1.0);
    fd(net, "f1", 1.0);  // prior 0.8; will become false
    fd(net, "f2", 1.0);  // no prior; remains true
    fd(net, "f3", 0.0);  // no prior; remains false
    fd(net, "f4", 0.0);  // no prior; becomes true
    fd(net, "f5", 0.0);  // fixed at -0.7
    CmSpec s;
    s.name = "M";
    s.pre = {"go"};
    s.corr = {{"f1", 0.8}, {"f5", -0.7}};
    s.fixed = {"f5"};
    m = net.add_cm(s, std::make_unique<ScriptedCm>(std::vector<std::pair<FdId, double>>{}, 1, false));
    net.update_conditions(0.0);
  }
  void run_once(double f1_after) {
    net.manual_activate(m, 0.0);  // activation records the conditions
    net.set_fd_value(net.fd_id("go"), 0.0);
    net.set_fd_value(net.fd_id("f1"), f1_after);
    net.set_fd_value(net.fd_id("f4"), 1.0);
    net.update_conditions(net.now_s() + 0.01);
    net.select();  // the manual time is over and M is not ready: deactivated
    // Put the world back for the next run.
    net.set_fd_value(net.fd_id("go"), 1.0);
    net.set_fd_value(net.fd_id("f1"), 1.0);
    net.set_fd_value(net.fd_id("f4"), 0.0);
    net.update_conditions(net.now_s() + 0.01);
  }
};

TEST(Learning, DeactivationTakesOneSamplePerFd) {
  LearnRig rig;
  rig.run_once(0.0);
  ASSERT_EQ(rig.net.active(), kNone);
  Network& net = rig.net;
  // f1: prior (8, 0, 1, 1), decayed by 10/11 to (80/11, 0, 10/11, 10/11), then Became
  // False: N = 100/11 + 1 = 111/11 and corr = ((160/11 + 10/11) - (2 + 10/11)) / (222/11)
  // = 138/222.
  const CorrEntry* e1 = net.correlation_entry(rig.m, net.fd_id("f1"));
  EXPECT_DOUBLE_EQ(e1->counts.bt, 80.0 / 11.0);
  EXPECT_DOUBLE_EQ(e1->counts.bf, 1.0);
  EXPECT_DOUBLE_EQ(e1->counts.rt, 10.0 / 11.0);
  EXPECT_DOUBLE_EQ(e1->counts.total(), 111.0 / 11.0);
  EXPECT_DOUBLE_EQ(e1->w, 138.0 / 222.0);
  EXPECT_EQ(net.correlation(rig.m, net.fd_id("f2")), 0.5);   // Remained True
  EXPECT_EQ(net.correlation(rig.m, net.fd_id("f3")), -0.5);  // Remained False
  EXPECT_EQ(net.correlation(rig.m, net.fd_id("f4")), 1.0);   // Became True
  EXPECT_EQ(net.correlation(rig.m, net.fd_id("f5")), -0.7);  // fixed
  EXPECT_EQ(net.correlation(rig.m, net.fd_id("go")), -1.0);  // Became False
}

TEST(Learning, RepeatedSamplesDecayOldEvidence) {
  LearnRig rig;
  Network& net = rig.net;
  const FdId f1 = net.fd_id("f1");
  // Five runs in which f1 stays true: the prior Became-True evidence fades.
  CorrCounts c = prior_counts(0.8, 10.0);
  double prev = 0.8;
  for (int i = 0; i < 5; ++i) {
    rig.run_once(1.0);
    add_sample(c, Sample::RemainedTrue);
    EXPECT_DOUBLE_EQ(net.correlation(rig.m, f1), correlation_of(c));
    EXPECT_LT(net.correlation(rig.m, f1), prev);  // towards 0.5, Remained True's value
    EXPECT_GT(net.correlation(rig.m, f1), 0.5);
    prev = net.correlation(rig.m, f1);
  }
  // N grows by 1/(N+1) per sample: N' = N*N/(N+1) + 1.
  double n = 10.0;
  for (int i = 0; i < 5; ++i) n = n * n / (n + 1.0) + 1.0;
  EXPECT_NEAR(net.correlation_entry(rig.m, f1)->counts.total(), n, 1e-12);
  EXPECT_GT(n, 10.4);
  EXPECT_EQ(net.correlation(rig.m, net.fd_id("f5")), -0.7);
}

TEST(Learning, LearntCorrelationsRederiveTheLinks) {
  LearnRig rig;
  Network& net = rig.net;
  cm(net, "UsesF4", {"f4"});
  net.update_conditions(net.now_s());
  EXPECT_TRUE(net.successor_links().empty());  // M is not yet correlated with f4
  rig.run_once(0.0);
  const auto links = net.successor_links();
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0].from, rig.m);
  EXPECT_EQ(net.cm_name(links[0].to), "UsesF4");
  EXPECT_EQ(links[0].weight, 1.0);
}

}  // namespace
}  // namespace abba
