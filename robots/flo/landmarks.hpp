#pragma once
// Flo's landmark feature detectors (paper 2.1: "the whiskers are also used to detect
// landmarks, such as doors, corners, walls, poles"), from the left whiskers, the wall
// filter and odometry. Each wall Flo follows is a line in the odometry frame, held while
// the filter holds it; how one followed wall ends and the next begins names what lies
// between them:
//   wall          a straight surface followed for wall_length (once per wall),
//   inner_corner  a front contact ends the wall and the next one is turned right by
//                 about 90 deg: the corner is where the two lines meet,
//   outer_corner  the wall is lost without a front contact and the next is turned left by
//                 about 90 deg (the lines' meeting point), or by about 180 deg round a thin
//                 end (the wall's last contact), or right by about 90 deg (a wall across a
//                 gap beyond its end: the wall's last contact, and no inner corner),
//   door          the wall is lost and found again on the same line after a gap of a
//                 door's width (the gap's middle),
//   pole          a left whisker feels something much nearer than the wall (or with no
//                 wall) over a span no wider than a leg, then lets go: its nearest contact.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "robots/flo/wall_filter.hpp"

namespace flo {

struct Landmark {
  std::string kind;
  double confidence = 0;
  double x = 0, y = 0;   // odometry frame (m)
  double heading = 0;    // wall direction (rad, odometry) for wall and corners
};

struct LandmarkConfig {
  double front_x = 0.12, rear_x = -0.12, mount_y = 0.18;  // left whisker mounts
  double fwd_x = 0.20, fwd_y = 0.10;  // front whisker mounts (x, +-y), pointing forward
  double wall_length = 1.0;       // m followed along one line before it is a "wall"
  double corner_window = 1.5;     // m travelled from the old wall to the new for a corner
  double min_line = 0.15;         // m followed along a line before it counts as a wall
  double pole_nearer = 0.03;      // m nearer than the wall's expected reading
  double pole_span = 0.12;        // m: the widest cluster of contacts that is a pole
  double door_gap_min = 0.6, door_gap_max = 1.2;
  double angle_tol = 0.45;        // rad around 90 / 180 / 0 deg
};

// A landmark's position relative to Flo at pose (x, y, theta): x forward, y left.
inline void to_body(const Landmark& l, double x, double y, double theta, double& fwd, double& left) {
  const double dx = l.x - x, dy = l.y - y, c = std::cos(theta), s = std::sin(theta);
  fwd = c * dx + s * dy;
  left = -s * dx + c * dy;
}

class LandmarkDetector {
 public:
  explicit LandmarkDetector(LandmarkConfig c = {}) : cfg_(c) {}

  struct Input {
    double x = 0, y = 0, theta = 0;   // odometry pose
    bool filter_valid = false;
    double d = 0, psi = 0;            // the wall estimate when valid
    bool front_touch = false, rear_touch = false;  // left whiskers (healthy and touching)
    double front_m = 0, rear_m = 0;   // their distances along the whisker
    bool front_contact = false;       // a front whisker touches
    bool fl_touch = false, fr_touch = false;  // the front whiskers, each
    double fl_m = 0, fr_m = 0;        // their distances along the whisker (m, forward)
    // The wheels slip (StuckMonitor): odometry moves while Flo does not, so each touch of
    // the same thing would look like a new landmark elsewhere; nothing is recognised.
    bool slipping = false;
  };
  // One control tick; returns what was recognised in it.
  std::vector<Landmark> update(const Input& in);

 private:
  struct Line {
    double fx = 0, fy = 0, alpha = 0;  // foot point and direction of the wall (odometry)
    double start_s = 0, end_s = 0;     // odometer at the first and last sample
    double lx = 0, ly = 0;             // last contact point on it
    bool front_ended = false;          // a front contact came while following it
    bool reported = false;             // "wall" already reported
    double x0 = 0, y0 = 0, lo = 0, hi = 0;  // first foot point; the span followed along the line
    bool contact = false;              // (cx0, cy0): its first contact point
    double cx0 = 0, cy0 = 0;
    bool lost = false;                 // it ended with the whiskers sliding off, no front contact
  };
  void pole_update(const Input& in, bool wall, std::vector<Landmark>& out);
  bool beyond_its_end(const Line& l, const std::pair<double, double>& m) const;
  void wall_update(const Input& in, std::vector<Landmark>& out);

  LandmarkConfig cfg_;
  double s_ = 0, last_x_ = 0, last_y_ = 0;  // odometer
  bool first_ = true;
  std::optional<Line> cur_, prev_;
  bool front_seen_ = false;  // a front contact since the current line ended
  // The last inner corner: an open door's leaf is an inner corner at its hinge, then a
  // thin end (a 180 deg outer corner) a leaf's width away.
  struct Corner {
    double x, y, alpha, s;
  };
  std::optional<Corner> inner_;
  // Pole clusters, one per left whisker (front, rear): its contact points nearer than the
  // wall. Each whisker's own: the whiskers are 0.24 m apart, so with two legs closer than
  // that (two desks side by side) the front one feels the second while the rear one still
  // feels the first, and one cluster of both was too wide for a pole.
  struct Cluster {
    std::vector<std::pair<double, double>> pts;
    double nearest = 1e9, nx = 0, ny = 0;
    bool too_wide = false;
  };
  std::optional<Cluster> pole_[2];
  // Without a wall: where the front whisker alone touched (x, y, odometer); a pole is a
  // point the rear whisker then touches too, Flo having driven past it.
  struct Touch {
    double x, y, s, theta = 0;
  };
  std::vector<Touch> front_hist_;
  std::vector<Touch> poles_;  // reported recently (not again within 0.2 m)
  // Inner corners seen ahead (both front whiskers on a wall across the followed one), so
  // that the turn that follows does not report the same corner again.
  std::vector<Touch> inner_ahead_;
  // Within 0.4 m of one of `recent` noted in the last 3 m: the same corner again.
  bool seen_near(const std::vector<Touch>& recent, double x, double y) const;
  // A surface lost without a front contact (its end: lx, ly), with Flo's heading then. If
  // the left front whisker next touches after a left turn of about 90 deg, the end was an
  // outer corner, however short the surface or the next one (a cabinet's 0.45 m side is
  // less than the filter needs to hold a line): the new side then runs from the corner at
  // right angles to the old, the reference for the inner corner at its far end.
  struct Arc {
    double x, y, dir, theta, s;  // the end, the surface's direction (from its contacts), heading, odometer
  };
  std::optional<Arc> arc_;
  std::optional<Line> side_;      // the side after an arc corner, while it is near
  std::vector<Touch> outer_recent_;  // outer corners reported (not again within 0.4 m)
  bool new_outer(double x, double y);  // not seen_near: noted, to be reported
  void arc_update(const Input& in, std::vector<Landmark>& out);
  bool off_walls(double x, double y) const;
  void report_pole(double x, double y, double confidence, std::vector<Landmark>& out);
};

}  // namespace flo
