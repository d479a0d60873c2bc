// The live view draws what the messages say, where they say it.
#include <gtest/gtest.h>

#include "sim/world/scenario.hpp"
#include "unix_host/gui/view.hpp"

namespace {
cleaning::sim::Scenario room() {
  return cleaning::sim::parseScenario(R"(
name: box
floor: [0, 0, 4, 3]
walls:
  - {from: [0, 0], to: [4, 0]}
  - {from: [4, 0], to: [4, 3]}
  - {from: [4, 3], to: [0, 3]}
  - {from: [0, 3], to: [0, 0]}
litter: {wall_zone: 0, open_floor: 0}
robots:
  - {name: flo, kind: flo, pose: [2.0, 1.5, 0]}
)", "box");
}
}  // namespace

TEST(LiveView, DrawsRobotsLitterAndTheActiveBehaviour) {
  unix_host::LiveView v(room(), 50.0);
  const cv::Mat empty = v.render();
  cleaning::sim_truth_t t{};
  t.robots.push_back({"flo", {1.0, 1.0, 0.0}});
  t.n_robots = 1;
  v.on_truth(t);
  cleaning::sim_litter_t l{};
  l.n = 1;
  l.x = {3.0f};
  l.y = {2.0f};
  l.state = {cleaning::sim_litter_t::IN_PILE};
  l.wall_zone = {false};
  v.on_litter(l);
  cleaning::abba_state_t a{};
  a.robot = "flo";
  a.active = "Follow";
  a.n_cm = 1;
  a.cm = {"Follow"};
  a.activation = {42.0};
  a.ready = {true};
  v.on_abba(a);
  const cv::Mat img = v.render();
  ASSERT_EQ(img.size(), empty.size());
  // Margin 10 px, 50 px/m, y up: (3, 2) m is at column 160, row 10 + (3-2)*50 = 60.
  const cv::Vec3b pile = img.at<cv::Vec3b>(60, 160);
  EXPECT_GT(pile[2], 150);   // red: a pile
  EXPECT_LT(pile[1], 80);
  // Flo's heading line runs east from (1, 1) m = column 60, row 110.
  const cv::Vec3b heading = img.at<cv::Vec3b>(110, 70);
  EXPECT_GT(heading[0], 150);   // Flo's blue
  EXPECT_NE(heading, empty.at<cv::Vec3b>(110, 70));
  // The panel changed: the active behaviour is written there.
  cv::Mat diff;
  cv::absdiff(img(cv::Rect(img.cols - 330, 0, 330, 200)), empty(cv::Rect(empty.cols - 330, 0, 330, 200)), diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 100);
}
