// Odometry from known wheel motions, and the master's configuration parser.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>

#include "robots/motor/master/master_config.hpp"
#include "robots/motor/master/odometry.hpp"

using namespace motor::master;

TEST(Odometry, StraightLineNumbers) {
  const double k = 1e-4, b = 0.3;
  DiffDriveOdometry o(b, k);
  for (int i = 0; i < 100; ++i) o.update(0.01, 0.01);
  EXPECT_NEAR(o.pose().x, 1.0, 1e-12);
  EXPECT_NEAR(o.pose().y, 0.0, 1e-15);
  EXPECT_NEAR(o.pose().theta, 0.0, 1e-15);
  EXPECT_NEAR(o.distance(), 1.0, 1e-12);
  EXPECT_NEAR(o.covariance()(0, 0), k * 1.0 / 2, 1e-15);      // (1/4)(k d + k d)
  EXPECT_NEAR(o.covariance()(2, 2), 2 * k * 1.0 / (b * b), 1e-15);
  // y grows with the heading error carried along: sum over steps of (i ds)^2 var(dtheta) + ...
  const double y1 = o.covariance()(1, 1);
  for (int i = 0; i < 100; ++i) o.update(0.01, 0.01);
  EXPECT_NEAR(o.covariance()(0, 0), k * 2.0 / 2, 1e-15);
  EXPECT_GT(o.covariance()(1, 1), 7 * y1);  // roughly cubic in distance
}

TEST(Odometry, TurnInPlaceAndQuarterCircle) {
  const double b = 0.3;
  DiffDriveOdometry o(b, 1e-4);
  const double arc = std::numbers::pi / 2 * b / 2;  // each wheel for a quarter turn
  // In place the pose does not move, but each wheel's error still moves x and y:
  // var(x) gains (cos(mid)/2)^2 k (|l| + |r|) per step.
  double var_x = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = (i + 0.5) * (std::numbers::pi / 2) / 50;
    var_x += 0.25 * std::cos(mid) * std::cos(mid) * 1e-4 * 2 * arc / 50;
    o.update(-arc / 50, arc / 50);
  }
  EXPECT_NEAR(o.pose().theta, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(o.pose().x, 0.0, 1e-15);
  EXPECT_NEAR(o.pose().y, 0.0, 1e-15);
  EXPECT_NEAR(o.distance(), 0.0, 1e-15);
  EXPECT_GT(o.covariance()(2, 2), 0.0);
  EXPECT_NEAR(o.covariance()(0, 0), var_x, 1e-15);

  // A quarter circle of radius 1 m to the left, from the origin facing +x: ends at (1, 1).
  DiffDriveOdometry c(b, 0.0);
  const int n = 1000;
  const double R = 1.0, th = std::numbers::pi / 2;
  for (int i = 0; i < n; ++i) c.update((R - b / 2) * th / n, (R + b / 2) * th / n);
  EXPECT_NEAR(c.pose().x, 1.0, 1e-6);
  EXPECT_NEAR(c.pose().y, 1.0, 1e-6);
  EXPECT_NEAR(c.pose().theta, th, 1e-12);
  EXPECT_EQ(c.covariance(), Eigen::Matrix3d::Zero());
  EXPECT_THROW(DiffDriveOdometry(0.0, 1e-4), std::invalid_argument);
}

TEST(MasterConfig, ParsesAFullMap) {
  const auto y = YAML::Load(R"(
master_id: 100
sync_period_us: 5000
wheel_radius: 0.04
wheel_base: 0.25
rpdo_transmission_type: 1
nodes:
  - {id: 11, role: left_wheel, name: L}
  - {id: 12, role: right_wheel}
  - {id: 13, role: tool, name: vacuum, counts_per_rev: 1024, required: false}
)");
  const MasterConfig c = parse_master_config(y, "bus.yaml");
  EXPECT_EQ(c.master_id, 100);
  EXPECT_EQ(c.sync_period_us, 5000u);
  EXPECT_DOUBLE_EQ(c.wheel_radius, 0.04);
  EXPECT_EQ(c.rpdo_transmission_type, 1);
  ASSERT_EQ(c.nodes.size(), 3u);
  EXPECT_EQ(c.node(Role::RightWheel)->id, 12);
  EXPECT_EQ(c.node(Role::RightWheel)->name, "right_wheel");
  EXPECT_EQ(c.node(Role::Tool)->counts_per_rev, 1024);
  EXPECT_FALSE(c.node(Role::Tool)->required);
}

TEST(MasterConfig, BadInputNamesFileLineAndKey) {
  auto error = [](const std::string& text) {
    try {
      parse_master_config(YAML::Load(text), "bus.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("wheel_radius: -1\nnodes: [{id: 1, role: left_wheel}, {id: 2, role: right_wheel}]"),
            "bus.yaml:1: 'wheel_radius' = -1 is outside [0.001, 10]");
  EXPECT_EQ(error("wheel_base: 0.3\nwheel_radus: 0.05\n"), "bus.yaml:2: 'wheel_radus' is not a known key");
  EXPECT_EQ(error("sync_period_us: fast\n"), "bus.yaml:1: 'sync_period_us' has value 'fast' of the wrong type");
  EXPECT_EQ(error("nodes:\n  - {id: 1, role: left_wheel}\n  - {id: 2, role: wheel}\n"),
            "bus.yaml:3: 'role' = 'wheel' is not one of left_wheel, right_wheel, tool");
  EXPECT_EQ(error("nodes:\n  - {id: 1, role: left_wheel}\n  - {id: 1, role: right_wheel}\n"),
            "bus.yaml: node id 1 used twice");
  EXPECT_EQ(error("nodes:\n  - {id: 1, role: left_wheel}\n"),
            "bus.yaml: need exactly one left_wheel and one right_wheel node and at most one tool (have 1, 0, 0)");
  EXPECT_EQ(error("rpdo_transmission_type: 250\n"), "bus.yaml:1: 'rpdo_transmission_type' = 250 is not 0..240, 254 or 255");
  EXPECT_THROW(default_master_config("bob"), std::invalid_argument);
  EXPECT_THROW(load_master_config("/nonexistent/bus.yaml"), std::invalid_argument);
}
