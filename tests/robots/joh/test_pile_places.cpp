// Pile places (robots/joh/pile_places.hpp): where Joh found piles, looked at again when due,
// re-anchored on each find, forgotten after looks that found nothing; and how Perception
// turns a due place into a pending estimate behind Flo's own reports.
#include <gtest/gtest.h>

#include <cstring>

#include "robots/joh/perception.hpp"
#include "robots/joh/pile_places.hpp"
#include "tests/robots/joh/fixtures.hpp"

namespace {

using namespace joh;
using namespace joh::testing;

PilePlacesConfig places_config() {
  PilePlacesConfig c;
  c.merge_m = 1.0, c.revisit_s = 100.0, c.max_misses = 2;
  return c;
}

TEST(PilePlaces, AFindNearAKnownPlaceReanchorsItAndAFarOneIsANewPlace) {
  PilePlaces pp(places_config());
  pp.found({2.0, 1.0}, 10.0);
  ASSERT_EQ(pp.places().size(), 1u);
  pp.found({2.6, 1.5}, 20.0);  // 0.78 m off: the same place, where the pile is now
  ASSERT_EQ(pp.places().size(), 1u);
  EXPECT_DOUBLE_EQ(pp.places()[0].p.x, 2.6);
  EXPECT_DOUBLE_EQ(pp.places()[0].p.y, 1.5);
  EXPECT_EQ(pp.places()[0].finds, 2);
  EXPECT_EQ(pp.places()[0].checked_t, 20.0);
  pp.found({4.0, 1.5}, 30.0);  // 1.4 m from it: another place
  EXPECT_EQ(pp.places().size(), 2u);
  EXPECT_EQ(pp.learnt, 2);
}

TEST(PilePlaces, DueRevisitSecondsAfterTheLastCheckNearestFirstAndOnlyOnce) {
  PilePlaces pp(places_config());
  pp.found({5.0, 0.0}, 0.0);
  pp.found({1.0, 0.0}, 10.0);
  EXPECT_FALSE(pp.take_due({0, 0}, 99.0));  // neither is due
  auto d = pp.take_due({0, 0}, 105.0);      // only the first is
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->p.x, 5.0);
  EXPECT_FALSE(pp.take_due({0, 0}, 106.0));  // taken: checked now
  d = pp.take_due({6, 0}, 300.0);            // both due: the nearer to (6, 0)
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->p.x, 5.0);
  d = pp.take_due({6, 0}, 300.0);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->p.x, 1.0);
  EXPECT_EQ(pp.revisits, 3);
}

TEST(PilePlaces, ForgottenAfterMaxMissesInARowAFindBetweenResetsTheCount) {
  PilePlaces pp(places_config());
  pp.found({1.0, 1.0}, 0.0);
  const int id = pp.places()[0].id;
  pp.missed(id);
  pp.found({1.1, 1.0}, 50.0);  // found again: the misses start over
  pp.missed(id);
  ASSERT_EQ(pp.places().size(), 1u);
  pp.missed(id);
  EXPECT_TRUE(pp.places().empty());
  EXPECT_EQ(pp.forgotten, 1);
  pp.missed(id);  // no such place any more: nothing happens
  EXPECT_EQ(pp.forgotten, 1);
}

TEST(PilePlaces, OffLearnsNothing) {
  PilePlacesConfig c = places_config();
  c.on = false;
  PilePlaces pp(c);
  pp.found({1.0, 1.0}, 0.0);
  EXPECT_TRUE(pp.places().empty());
  EXPECT_FALSE(pp.take_due({0, 0}, 1e6));
}


// Joh's config with the pile places on (off in config/joh.yaml: measured, not kept on).
JohConfig places_on() {
  JohConfig c = config();
  c.places.on = true;
  return c;
}



TEST(Perception, APlaceWherePilesWereFoundBecomesAPendingLookWhenDue) {
  const JohConfig c = places_on();
  Perception per(c);
  per.on_odometry(1'000'000, {0, 0, 0});
  per.update(10.0);
  per.look_back_at({2.0, 1.0});  // a pile vacuumed there: a look back, and a place learnt
  per.pile_taken({2.0, 1.0});
  ASSERT_NE(per.pile(), nullptr);
  per.pile_finished(per.pile()->id, false);
  EXPECT_EQ(per.pile_places().places().size(), 1u);
  per.update(10.0 + c.places.revisit_s - 1);
  EXPECT_EQ(per.pile(), nullptr);  // not due yet
  per.update(10.0 + c.places.revisit_s + 1);
  const PileEstimate* p = per.pile();
  ASSERT_NE(p, nullptr);
  EXPECT_NE(p->place, 0);
  EXPECT_FALSE(p->look_back);
  EXPECT_DOUBLE_EQ(p->p.x, 2.0);
  EXPECT_DOUBLE_EQ(p->p.y, 1.0);
  EXPECT_TRUE(per.take_new_piles().empty());  // not Flo's pile: not published as one
  // Not done in places.expire_s: dropped, a miss of the place, not an abandoned pile of Flo's.
  per.update(10.0 + c.places.revisit_s + 2 + c.places.expire_s);
  EXPECT_EQ(per.pile(), nullptr);
  EXPECT_EQ(per.piles_abandoned, 0);
  EXPECT_EQ(per.pile_places().places()[0].misses, 1);
}

TEST(Perception, NoLookAtAPlaceWhileFloDumpsAndFlosReportedPileComesFirst) {
  const JohConfig c = places_on();
  Perception per(c);
  int64_t ut = 0;
  auto run_to = [&](double t) {  // odometry at rest at the origin up to t
    for (; ut <= static_cast<int64_t>(t * 1e6); ut += 10'000) per.on_odometry(ut, {0, 0, 0});
    per.update(t);
  };
  run_to(1.0);
  per.look_back_at({3.0, 0.0});
  per.pile_taken({3.0, 0.0});
  per.pile_finished(per.pile()->id, true);
  const double t0 = 1.0 + c.places.revisit_s + 1;
  // Flo starts dumping: no look at the place while Joh may watch it.
  per.on_radio("dump_start", {}, static_cast<int64_t>(t0 * 1e6), t0);
  run_to(t0);
  EXPECT_EQ(per.pile(), nullptr);
  // No report came: the dump is forgotten and the place is looked at.
  run_to(t0 + c.dump_timeout_s + 1);
  ASSERT_NE(per.pile(), nullptr);
  const int revisit = per.pile()->id;
  EXPECT_NE(per.pile()->place, 0);
  // Flo in view 2 m ahead reports a pile 0.3 m behind it: Flo's pile comes first.
  const double t1 = t0 + c.dump_timeout_s + 5;
  run_to(t1);
  for (int k = 0; k < 10; ++k)
    per.on_flo(flo_seen(static_cast<int64_t>((t1 - 1.0 + 0.1 * k) * 1e6), 2.0, 0.0, 0.0), t1);
  per.on_radio("pile", pile_bytes(-0.3f, 0.0f), static_cast<int64_t>(t1 * 1e6), t1);
  run_to(t1 + c.place_wait_s + 0.1);
  ASSERT_EQ(per.piles_placed, 1);
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_EQ(per.pile()->place, 0);
  EXPECT_NEAR(per.pile()->p.x, 1.7, 1e-6);
  // Flo's done: the look at the place is next.
  per.pile_finished(per.pile()->id, true);
  ASSERT_NE(per.pile(), nullptr);
  EXPECT_EQ(per.pile()->id, revisit);
}


TEST(Perception, ATargetRemembersTheMostFramesItWasSeenInOnceOutOfThem) {
  const JohConfig c = config();
  Perception per(c);
  per.on_odometry(1'000'000, {0, 0, 0});
  per.update(1.0);
  for (int k = 0; k < 4; ++k) per.on_litter(litter_at(c, 1'000'000, 2.0, 0.0), 1.0);
  ASSERT_NE(per.target(), nullptr);
  EXPECT_EQ(per.target()->hits, 4);
  // Frames that show it no more (well inside the view: it was taken, or Joh's view of it
  // is blocked): its hits fall, the most it had stays.
  cleaning::litter_seen_t none{};
  none.utime = 1'000'000;
  per.on_litter(none, 1.1);
  ASSERT_NE(per.target(), nullptr);
  EXPECT_EQ(per.target()->hits, 2);
  EXPECT_EQ(per.target()->max_hits, 4);
}

TEST(JohConfigPlaces, MaxMissesBelowOneIsNamed) {
  // Joh's own file with the one value changed.
  expect_named_error(joh_yaml_text(), "max_misses: 3", "max_misses: 0", "places.max_misses");
}

}  // namespace
