// Each spreading rule alone, normalisation, the threshold and ties, with the numbers
// worked by hand from ABBA-SPEC.md (defaults pi 20, theta 45, phi 20, gamma 70, delta 50,
// T 0.5, R 0.1).
#include <gtest/gtest.h>

#include "tests/robots/abba/helpers.hpp"

namespace abba {
namespace {

using test::cm;
using test::fd;
constexpr double kEps = 1e-12;

TEST(Rules, SituationDividesByUsersAndPreconditionCount) {
  Network net;
  fd(net, "a", 0.8);
  fd(net, "b", 0.9);
  fd(net, "c", 0.3);  // false
  const CmId m1 = cm(net, "M1", {"a", "b"});
  const CmId m2 = cm(net, "M2", {"a", "!c"});
  const CmId m3 = cm(net, "M3", {"c"});
  net.spread_step();
  // M1: a: 0.8*20/2(M1,M2 use a)/2 = 4; b: 0.9*20/1/2 = 9.
  EXPECT_NEAR(net.input(m1, kSituation), 13.0, kEps);
  // M2: a: 4; !c holds with confidence 1-0.3: 0.7*20/1/2 = 7.
  EXPECT_NEAR(net.input(m2, kSituation), 11.0, kEps);
  EXPECT_EQ(net.input(m3, kSituation), 0.0);  // c is false
  for (CmId m : {m1, m2, m3}) {
    for (int t = kGoal; t < kTermCount; ++t) EXPECT_EQ(net.input(m, static_cast<Term>(t)), 0.0);
  }
  // Normalisation: A = (13, 11, 0) scaled to sum 3*20 = 60.
  EXPECT_NEAR(net.activation(m1), 13.0 * 60.0 / 24.0, kEps);
  EXPECT_NEAR(net.activation(m2), 11.0 * 60.0 / 24.0, kEps);
  EXPECT_EQ(net.activation(m3), 0.0);
}

TEST(Rules, GoalDividesByActivatedCountAndDistinctPredecessorLiterals) {
  Network net;
  fd(net, "g", 0.0);
  fd(net, "h", 0.0);
  const CmId m1 = cm(net, "M1", {}, {{"g", 0.6}});
  const CmId m2 = cm(net, "M2", {}, {{"g", 0.9}, {"h", 0.5}});
  const CmId m3 = cm(net, "M3", {}, {{"g", 0.05}});  // below R: not activated
  cm(net, "M4", {"h"});
  cm(net, "M5", {"h"});
  net.set_goal(net.parse_literal("g"), GoalKind::Once);
  EXPECT_EQ(net.divisors(m1).dp, 1);
  // M2 precedes M4 and M5, both for h: h counts once, plus the goal g.
  EXPECT_EQ(net.divisors(m2).dp, 2);
  net.spread_step();
  EXPECT_NEAR(net.input(m1, kGoal), 0.6 * 70 / 2 / 1, kEps);  // 21
  EXPECT_NEAR(net.input(m2, kGoal), 0.9 * 70 / 2 / 2, kEps);  // 15.75
  EXPECT_EQ(net.input(m3, kGoal), 0.0);
  // All activations started at 0, so rules 4-6 add nothing in this first step.
  EXPECT_EQ(net.input(m2, kPredecessor), 0.0);
}

TEST(Rules, GoalThatHoldsInjectsNothing) {
  Network net;
  fd(net, "g", 1.0);
  const CmId m1 = cm(net, "M1", {}, {{"g", 0.6}});
  net.set_goal(net.parse_literal("g"), GoalKind::Permanent);
  net.spread_step();
  EXPECT_EQ(net.input(m1, kGoal), 0.0);
  EXPECT_EQ(net.input(m1, kProtection), 0.0);  // positively correlated: not inhibited
}

TEST(Rules, NegativeGoalUsesTheNegatedEffect) {
  Network net;
  fd(net, "x", 1.0);  // the goal "!x" does not hold
  const CmId m1 = cm(net, "M1", {}, {{"x", -0.4}});
  net.set_goal(net.parse_literal("!x"), GoalKind::Once);
  net.spread_step();
  EXPECT_NEAR(net.input(m1, kGoal), 0.4 * 70 / 1 / 1, kEps);
}

TEST(Rules, PermanentGoalInhibitsItsUndoers) {
  Network net;
  fd(net, "p", 1.0);
  fd(net, "q", 1.0);
  const CmId n1 = cm(net, "N1", {}, {{"p", -0.8}});
  const CmId n2 = cm(net, "N2", {}, {{"p", -0.4}, {"q", -0.5}});
  const CmId n3 = cm(net, "N3", {}, {{"p", 0.7}});
  cm(net, "X", {"q"});
  net.set_goal(net.parse_literal("p"), GoalKind::Permanent);
  EXPECT_EQ(net.divisors(n1).dc, 1);
  EXPECT_EQ(net.divisors(n2).dc, 2);  // the goal p and X's precondition q
  net.spread_step();
  EXPECT_NEAR(net.input(n1, kProtection), -(0.8 * 50 / 2 / 1), kEps);  // -20
  EXPECT_NEAR(net.input(n2, kProtection), -(0.4 * 50 / 2 / 2), kEps);  // -5
  EXPECT_EQ(net.input(n3, kProtection), 0.0);
  EXPECT_EQ(net.input(n3, kGoal), 0.0);  // the goal holds
  EXPECT_EQ(net.activation(n1), 0.0);   // clamped at 0
}

TEST(Rules, SuccessorFeedsForwardWhileTheLiteralIsFalse) {
  Network net;
  fd(net, "l", 0.0);
  fd(net, "m", 0.0);
  fd(net, "z", 0.0);
  const CmId p = cm(net, "P", {}, {{"l", 0.6}});
  const CmId s1 = cm(net, "S1", {"l", "m"});
  const CmId s2 = cm(net, "S2", {"l"});
  const CmId q = cm(net, "Q", {"z"}, {{"m", 0.5}});  // not ready: feeds nothing forward
  EXPECT_EQ(net.divisors(s1).ds, 2);  // l (from P) and m (from Q)
  EXPECT_EQ(net.divisors(s2).ds, 1);
  net.set_activation(p, 30.0);
  net.spread_step();
  // k = 2 successor links from P for l.
  EXPECT_NEAR(net.input(s1, kSuccessor), 30.0 * (20.0 / 70.0) * 0.6 / 2 / 2, kEps);
  EXPECT_NEAR(net.input(s2, kSuccessor), 30.0 * (20.0 / 70.0) * 0.6 / 2 / 1, kEps);
  EXPECT_EQ(net.input(q, kSuccessor), 0.0);
  EXPECT_EQ(net.input(p, kPredecessor), 0.0);  // S1, S2 have activation 0
}

TEST(Rules, SuccessorStopsWhenTheLiteralHolds) {
  Network net;
  fd(net, "l", 1.0);
  const CmId p = cm(net, "P", {}, {{"l", 0.6}});
  const CmId s = cm(net, "S", {"l"});
  net.set_activation(p, 30.0);
  net.spread_step();
  EXPECT_EQ(net.input(s, kSuccessor), 0.0);
}

TEST(Rules, PredecessorFeedsBackwardWhileInactive) {
  Network net;
  fd(net, "l1", 0.0);
  fd(net, "l2", 0.0);
  fd(net, "G", 0.0);
  const CmId s = cm(net, "S", {"l1", "l2"});
  const CmId p1 = cm(net, "P1", {}, {{"l1", 0.5}, {"G", 0.5}});
  const CmId p2 = cm(net, "P2", {}, {{"l1", 0.8}});
  const CmId p3 = cm(net, "P3", {}, {{"l2", 0.4}});
  net.set_goal(net.parse_literal("G"), GoalKind::Once);
  EXPECT_EQ(net.divisors(p1).dp, 2);  // l1 and the goal G
  net.set_activation(s, 40.0);
  net.spread_step();
  // k = 2 predecessor links from S for l1, 1 for l2.
  EXPECT_NEAR(net.input(p1, kPredecessor), 40.0 * 0.5 / 2 / 2, kEps);  // 5
  EXPECT_NEAR(net.input(p2, kPredecessor), 40.0 * 0.8 / 2 / 1, kEps);  // 16
  EXPECT_NEAR(net.input(p3, kPredecessor), 40.0 * 0.4 / 1 / 1, kEps);  // 16
  EXPECT_NEAR(net.input(p1, kGoal), 0.5 * 70 / 1 / 2, kEps);            // 17.5
}

TEST(Rules, ActiveCmSendsNoPredecessorActivation) {
  Network net;
  fd(net, "l", 0.0);
  const CmId s = cm(net, "S", {"l"});
  const CmId p = cm(net, "P", {}, {{"l", 0.5}});
  net.manual_activate(s, 10.0);
  net.set_activation(s, 40.0);
  net.spread_step();
  EXPECT_EQ(net.input(p, kPredecessor), 0.0);
}

TEST(Rules, ConflictorInhibitsWhileTheLiteralHolds) {
  Network net;
  fd(net, "l", 1.0);
  const CmId x = cm(net, "X", {"l"});
  const CmId n1 = cm(net, "N1", {}, {{"l", -0.6}});
  const CmId n2 = cm(net, "N2", {}, {{"l", -0.3}});
  net.set_activation(x, 35.0);
  net.spread_step();
  // k = 2 conflictor links into X for l; Dc = 1 each.
  EXPECT_NEAR(net.input(n1, kConflictor), -(35.0 * (50.0 / 70.0) * 0.6 / 2 / 1), kEps);  // -7.5
  EXPECT_NEAR(net.input(n2, kConflictor), -(35.0 * (50.0 / 70.0) * 0.3 / 2 / 1), kEps);  // -3.75
  net.set_fd_value(net.fd_id("l"), 0.0);
  net.update_conditions(0.0);
  net.set_activation(x, 35.0);
  net.spread_step();
  EXPECT_EQ(net.input(n1, kConflictor), 0.0);
}

TEST(Rules, OfTwoMutualConflictorsOnlyTheStrongerInhibits) {
  Network net;
  fd(net, "l", 1.0);
  fd(net, "m", 1.0);
  const CmId x = cm(net, "X", {"l"}, {{"m", -0.9}});
  const CmId y = cm(net, "Y", {"m"}, {{"l", -0.5}});
  net.set_activation(x, 35.0);
  net.set_activation(y, 10.0);
  net.spread_step();
  // X would inhibit Y by 35*(5/7)*0.5 = 12.5; Y would inhibit X by 10*(5/7)*0.9 = 6.43.
  EXPECT_NEAR(net.input(y, kConflictor), -12.5, kEps);
  EXPECT_EQ(net.input(x, kConflictor), 0.0);
}

TEST(Rules, EqualMutualConflictorsBothInhibit) {
  Network net;
  fd(net, "l", 1.0);
  fd(net, "m", 1.0);
  const CmId x = cm(net, "X", {"l"}, {{"m", -0.5}});
  const CmId y = cm(net, "Y", {"m"}, {{"l", -0.5}});
  net.set_activation(x, 20.0);
  net.set_activation(y, 20.0);
  net.spread_step();
  EXPECT_NEAR(net.input(x, kConflictor), -(20.0 * (50.0 / 70.0) * 0.5), kEps);
  EXPECT_NEAR(net.input(y, kConflictor), -(20.0 * (50.0 / 70.0) * 0.5), kEps);
}

TEST(Rules, NetworkWithoutInputStaysAtZero) {
  Network net;
  fd(net, "a", 0.0);
  const CmId m = cm(net, "M", {"a"});
  for (int i = 0; i < 5; ++i) net.spread_step();
  EXPECT_EQ(net.activation(m), 0.0);
}

TEST(Rules, NormalisationKeepsTheMeanAtPi) {
  Network net;
  fd(net, "a", 1.0);
  fd(net, "b", 0.7);
  std::vector<CmId> ms = {cm(net, "M1", {"a"}), cm(net, "M2", {"b"}), cm(net, "M3", {"a", "b"}), cm(net, "M4", {"!a"})};
  for (int i = 0; i < 7; ++i) {
    net.spread_step();
    double sum = 0.0;
    for (CmId m : ms) sum += net.activation(m);
    EXPECT_NEAR(sum / 4.0, 20.0, 1e-9);
  }
}

TEST(Selection, ThresholdDecaysTenPercentUntilACandidateThenResets) {
  Network net;  // one CM: its activation is always the mean, 20
  fd(net, "a", 1.0);
  const CmId m = cm(net, "M", {"a"});
  const double expected[] = {40.5, 36.45, 32.805, 29.5245, 26.57205, 23.914845, 21.5233605, 19.37102445};
  for (double theta : expected) {
    net.tick();
    EXPECT_NEAR(net.theta(), theta, 1e-9);
    EXPECT_EQ(net.active(), kNone);
  }
  net.tick();  // 20 > 19.371...: selected, theta back to theta0
  EXPECT_EQ(net.active(), m);
  EXPECT_EQ(net.theta(), 45.0);
  net.tick();  // no candidate above 45: theta decays, but M stays active while ready
  EXPECT_EQ(net.active(), m);
  EXPECT_NEAR(net.theta(), 40.5, 1e-12);
  net.set_fd_value(net.fd_id("a"), 0.0);
  net.tick();  // M is no longer ready: deactivated
  EXPECT_EQ(net.active(), kNone);
}

TEST(Selection, TiesGoToTheCmDefinedFirst) {
  for (bool swap : {false, true}) {
    Network net;
    fd(net, "a", 1.0);
    const CmId first = cm(net, swap ? "B" : "A", {"a"});
    cm(net, swap ? "A" : "B", {"a"});
    net.set_activation(0, 50.0);
    net.set_activation(1, 50.0);
    net.select();
    EXPECT_EQ(net.active(), first);
    EXPECT_EQ(net.cm_name(net.active()), swap ? "B" : "A");
  }
}

TEST(Selection, HighestReadyCandidateAboveThetaWins) {
  Network net;
  fd(net, "a", 1.0);
  fd(net, "b", 0.0);
  cm(net, "NotReady", {"b"});
  const CmId low = cm(net, "Low", {"a"});
  const CmId high = cm(net, "High", {"a"});
  net.set_activation(0, 90.0);  // highest, but not ready
  net.set_activation(low, 46.0);
  net.set_activation(high, 60.0);
  net.select();
  EXPECT_EQ(net.active(), high);
  EXPECT_EQ(net.theta(), 45.0);
}

}  // namespace
}  // namespace abba
