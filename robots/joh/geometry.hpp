#pragma once
// Joh's planar geometry without I/O: poses, the odometry history that places a vision
// result (which arrives a second or so after its frame, over the 9600 bit/s radio) at the
// pose Joh had when the frame was taken, and the section 2 computation that puts Flo's
// pile into Joh's odometry frame.
#include <cstdint>
#include <deque>
#include <optional>

namespace joh {

struct Pose {
  double x = 0, y = 0, theta = 0;
};
struct Point {
  double x = 0, y = 0;
};

// a (+) b: b given in a's frame, into a's parent frame.
Pose compose(const Pose& a, const Pose& b);
Point compose(const Pose& a, const Point& p);
// p from the parent frame into a's frame.
Point to_local(const Pose& a, const Point& p);
double wrap(double angle);
double distance(const Point& a, const Point& b);

// The odometry poses of the last few seconds, for looking up the pose at a past instant.
class OdometryHistory {
 public:
  explicit OdometryHistory(double keep_s = 8.0) : keep_us_(static_cast<int64_t>(keep_s * 1e6)) {}
  void add(int64_t utime, const Pose& p);
  // Interpolated pose at utime; the nearest end when utime lies outside by at most
  // `slack_s`; nullopt further out or when empty.
  std::optional<Pose> at(int64_t utime, double slack_s = 0.2) const;
  bool empty() const { return h_.empty(); }

 private:
  int64_t keep_us_;
  std::deque<std::pair<int64_t, Pose>> h_;
};

// Section 2: Flo's pose in Joh's odometry frame (from the vision server's pose of Flo
// relative to Joh and Joh's odometry at that frame) and the pile relative to Flo give the
// pile in Joh's odometry frame.
Point place_pile(const Pose& flo_in_odom, const Point& pile_in_flo);

}  // namespace joh
