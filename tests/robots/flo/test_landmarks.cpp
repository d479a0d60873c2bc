// The landmark detectors on scripted runs past known geometry (metres, odometry frame).
#include <gtest/gtest.h>

#include <cmath>

#include "robots/flo/landmarks.hpp"

namespace {

using flo::Landmark;
using flo::LandmarkDetector;

struct Track {
  LandmarkDetector det;
  std::vector<Landmark> seen;
  void step(const LandmarkDetector::Input& in) {
    for (auto& l : det.update(in)) seen.push_back(l);
  }
  // Following a wall on the left at distance d, heading theta, from (x, y) for `len`
  // metres in 2 mm steps; `leg(x, y)` may shorten the front whisker's reading.
  void follow(double& x, double& y, double theta, double len, double d = 0.29, double front_m = 0.11,
              double rear_m = 0.11) {
    for (double s = 0; s < len; s += 0.002) {
      LandmarkDetector::Input in;
      in.x = x, in.y = y, in.theta = theta;
      in.filter_valid = true, in.d = d, in.psi = 0;
      in.front_touch = in.rear_touch = true;
      in.front_m = front_m, in.rear_m = rear_m;
      step(in);
      x += 0.002 * std::cos(theta), y += 0.002 * std::sin(theta);
    }
  }
  void lost(double x, double y, double theta, bool front_contact, int ticks = 20) {
    for (int i = 0; i < ticks; ++i) {
      LandmarkDetector::Input in;
      in.x = x, in.y = y, in.theta = theta;
      in.front_contact = front_contact;
      step(in);
    }
  }
  int count(const std::string& kind) const {
    int n = 0;
    for (const auto& l : seen) n += l.kind == kind;
    return n;
  }
  const Landmark* first(const std::string& kind) const {
    for (const auto& l : seen)
      if (l.kind == kind) return &l;
    return nullptr;
  }
};

TEST(Landmarks, AWallFollowedForAMetreIsReportedOnce) {
  Track r;
  double x = 0, y = 0.71;
  r.follow(x, y, 0.0, 2.5);  // the wall is y = 1.0
  ASSERT_EQ(r.count("wall"), 1);
  const auto* w = r.first("wall");
  EXPECT_NEAR(w->y, 1.0, 1e-9);
  EXPECT_NEAR(w->x, 1.0, 0.01);  // reported when 1 m had been followed
  EXPECT_NEAR(w->heading, 0.0, 1e-9);
  EXPECT_EQ(r.seen.size(), 1u);
}

TEST(Landmarks, AFrontContactAndARightTurnOntoANewWallIsAnInnerCorner) {
  // Wall y = 1 up to the corner (2, 1), then wall x = 2 going down (-y).
  Track r;
  double x = 0.5, y = 0.71;
  r.follow(x, y, 0.0, 1.2);
  r.lost(x, y, -0.8, true);  // a front whisker touches; Flo turns right on the spot
  double x2 = 1.71, y2 = 0.71;
  r.follow(x2, y2, -M_PI / 2, 0.3);
  ASSERT_EQ(r.count("inner_corner"), 1);
  const auto* c = r.first("inner_corner");
  EXPECT_NEAR(c->x, 2.0, 1e-6);
  EXPECT_NEAR(c->y, 1.0, 1e-6);
  EXPECT_GE(c->confidence, 0.9);
  EXPECT_EQ(r.count("outer_corner"), 0);
}

TEST(Landmarks, AWallAcrossTheGapBeyondAnEndIsAnOuterCornerThereAndNoInnerCorner) {
  // A cabinet's face y = 1 ends at x = 1.92; the room's wall x = 2.6 stands across the gap
  // beyond it. Flo drives on without contact, meets the wall ahead and turns right onto it.
  Track r;
  double x = 0.5, y = 0.71;
  r.follow(x, y, 0.0, 1.3);  // the last contacts at about x = 1.92
  for (int i = 0; i < 100; ++i, x += 0.002) r.lost(x, y, 0.0, false, 1);
  for (int i = 0; i < 40; ++i) {  // both front whiskers on the wall ahead, turning right
    LandmarkDetector::Input in;
    in.x = x, in.y = y, in.theta = -0.02 * i;
    in.front_contact = in.fl_touch = in.fr_touch = true;
    in.fl_m = in.fr_m = 0.1;
    r.step(in);
  }
  double x2 = 2.31, y2 = 0.71;
  r.follow(x2, y2, -M_PI / 2, 0.3);
  EXPECT_EQ(r.count("inner_corner"), 0);
  ASSERT_EQ(r.count("outer_corner"), 1);
  const auto* c = r.first("outer_corner");
  EXPECT_NEAR(c->x, 1.92, 0.02);
  EXPECT_NEAR(c->y, 1.0, 0.01);
}

TEST(Landmarks, LosingTheWallAndALeftTurnOntoTheNextIsAnOuterCorner) {
  // Wall y = 1 ends at (2, 1) (its far side goes up, x = 2, towards +y).
  Track r;
  double x = 0.5, y = 0.71;
  r.follow(x, y, 0.0, 1.3);
  r.lost(x + 0.1, y + 0.1, 0.8, false);  // arcing left round the end
  double x2 = 2.29, y2 = 1.2;            // now heading +y with the wall x = 2 on the left
  r.follow(x2, y2, M_PI / 2, 0.3);
  ASSERT_EQ(r.count("outer_corner"), 1);
  const auto* c = r.first("outer_corner");
  EXPECT_NEAR(c->x, 2.0, 1e-6);
  EXPECT_NEAR(c->y, 1.0, 1e-6);
}

// A cabinet's side of 0.45 m: Flo arcs left round the end of the wall y = 1 at (2, 1) and
// its left front whisker touches the side x = 2 again before the filter holds a line there.
void arc_round_the_end(Track& r, double x, double y, double turn_first) {
  r.lost(x + 0.1, y + 0.05, turn_first, false, 5);  // the wall lost, no front contact
  for (int i = 1; i <= 40; ++i) {                 // arcing left to about +80 deg
    LandmarkDetector::Input in;
    const double th = 1.4 * i / 40;
    in.x = x + 0.1 + 0.2 * std::sin(th), in.y = y + 0.05 + 0.2 * (1 - std::cos(th)), in.theta = th;
    in.front_touch = i == 40;
    in.front_m = 0.1;
    r.step(in);
  }
}

TEST(Landmarks, AWallLostAndTouchedAgainAfterALeftTurnOfNinetyDegreesIsAnOuterCornerAtItsEnd) {
  Track r;
  double x = 0.5, y = 0.71;
  r.follow(x, y, 0.0, 1.3);  // ends at x = 1.8: the last contacts at about x = 1.92
  arc_round_the_end(r, x, y, 0.1);
  ASSERT_EQ(r.count("outer_corner"), 1);
  const auto* c = r.first("outer_corner");
  EXPECT_NEAR(c->y, 1.0, 0.01);
  EXPECT_NEAR(c->x, 1.8 + 0.12, 0.02);  // the left front whisker's last contact
  EXPECT_NEAR(c->heading, M_PI / 2, 0.05);
}

TEST(Landmarks, ATurnRightAfterTheWallIsLostIsNoCorner) {
  // A dump turns away (right) from the wall, then back: the touch that ends it is no corner.
  Track r;
  double x = 0.5, y = 0.71;
  r.follow(x, y, 0.0, 1.3);
  r.lost(x, y - 0.02, 0.0, false, 1);  // the wall lost heading along it
  arc_round_the_end(r, x, y, -1.2);    // turned right, then left to +80 deg
  EXPECT_EQ(r.count("outer_corner"), 0);
}

TEST(Landmarks, APoleLostAndTouchedAgainIsNoOuterCorner) {
  // Contacts spread over less than a leg's width: a pole's, not a surface's end.
  Track r;
  double x = 0.5, y = 0.71;
  r.follow(x, y, 0.0, 0.06);
  arc_round_the_end(r, x, y, 0.1);
  EXPECT_EQ(r.count("outer_corner"), 0);
}

TEST(Landmarks, ALegBetweenTheWhiskerAndTheWallIsAPole) {
  // A desk leg 5 cm in front of the wall y = 1 (its surface at y = 0.95) at x = 1.0:
  // the front whisker (at x + 0.12) reads 0.06 m instead of 0.11 over 4 cm.
  Track r;
  double x = 0, y = 0.71;
  r.follow(x, y, 0.0, 0.86);
  r.follow(x, y, 0.0, 0.04, 0.29, 0.06, 0.11);
  r.follow(x, y, 0.0, 0.3);
  ASSERT_EQ(r.count("pole"), 1);
  const auto* p = r.first("pole");
  EXPECT_NEAR(p->y, 0.95, 1e-6);
  EXPECT_NEAR(p->x, 0.86 + 0.12, 0.01);
}

TEST(Landmarks, TwoLegsNearerThanTheWhiskersSpacingAreTwoPoles) {
  // Two desks side by side: their back legs 0.2 m apart, 5 cm in front of the wall y = 1.
  // The whiskers are 0.24 m apart, so the front one feels the second leg while the rear one
  // still feels the first; each whisker's contacts are its own cluster.
  Track r;
  const double legs[] = {1.0, 1.2};
  auto reading = [&](double wx) {
    for (const double l : legs)
      if (std::abs(wx - l) < 0.02) return 0.06;
    return 0.11;
  };
  double y = 0.71;
  for (double x = 0; x < 1.6; x += 0.002) {
    LandmarkDetector::Input in;
    in.x = x, in.y = y, in.filter_valid = true, in.d = 0.29;
    in.front_touch = in.rear_touch = true;
    in.front_m = reading(x + 0.12), in.rear_m = reading(x - 0.12);
    r.step(in);
  }
  std::vector<double> xs;
  for (const auto& l : r.seen)
    if (l.kind == "pole") {
      xs.push_back(l.x);
      EXPECT_NEAR(l.y, 0.95, 1e-6);
    }
  ASSERT_EQ(xs.size(), 2u);
  EXPECT_NEAR(xs[0], 1.0, 0.025);
  EXPECT_NEAR(xs[1], 1.2, 0.025);
}

TEST(Landmarks, NothingIsRecognisedWhileTheWheelsSlip) {
  // The leg of the test above, felt while the stuck monitor says the wheels slip: odometry
  // runs on, Flo stands; then driving on normally, the wall is still reported.
  Track r;
  double x = 0, y = 0.71;
  r.follow(x, y, 0.0, 0.86);
  for (double s = 0; s < 0.04; s += 0.002, x += 0.002) {
    LandmarkDetector::Input in;
    in.x = x, in.y = y, in.filter_valid = true, in.d = 0.29;
    in.front_touch = in.rear_touch = true;
    in.front_m = 0.06, in.rear_m = 0.11;
    in.slipping = true;
    r.step(in);
  }
  r.follow(x, y, 0.0, 0.3);
  EXPECT_EQ(r.count("pole"), 0);
  EXPECT_EQ(r.count("wall"), 1);
}

TEST(Landmarks, AReadingNearerOverMoreThanALegIsNotAPole) {
  // A box 40 cm wide in front of the wall: too wide for a leg.
  Track r;
  double x = 0, y = 0.71;
  r.follow(x, y, 0.0, 0.5);
  r.follow(x, y, 0.0, 0.4, 0.29, 0.06, 0.11);
  r.follow(x, y, 0.0, 0.3);
  EXPECT_EQ(r.count("pole"), 0);
}

}  // namespace
