#pragma once
// Where Flo is when Joh cannot see it: the marker finder holds Flo to ~2.4 m in a lab of
// 10 m by 8 m, so at most of Flo's dumps Joh is too far off to watch (report.json
// robots.joh.flo_distance_at_dumps_m: median 5.2 m). Flo sends its odometry pose each second
// (best effort, "flo_odo"); the sightings of Flo's last visible spell, each in Joh's
// odometry frame, tie Flo's odometry frame to Joh's (the link), and from then on Flo's pose
// in Joh's frame is the link composed with Flo's latest odometry, until Flo's drift since
// the spell makes it useless (max_age_s). The link is the least-squares rigid fit of Flo's
// positions during the spell onto the sightings (the same displacements in both frames),
// sightings farther than max_residual_m from it dropped one by one (the finder's mistakes).
// The rotation is from the positions, not from the marker's heading against Flo's odometry
// heading: the marker is nearly square, and the heading the vision server
// gives was 90 to 180 degrees off in each of three spells of a team run (seed 3, measured
// offline over its run.lcmlog), while the travel gave the rotation within a degree and Flo's
// position 0.04, 0.2-0.3 and 0.8 m off 10, 30 and 60 s after the spell (3.9-6 m after
// 120 s: Flo's odometry turns). Both clocks are the sim's (radio_t.utime from Flo, frame
// times from the vision server).
// Pure logic.
#include <deque>
#include <optional>

#include "robots/joh/geometry.hpp"

namespace joh {

struct FloReckoningConfig {
  bool on = true;
  double spell_s = 15.0;        // the sightings this long before the last one tie the frames
  double min_baseline_m = 0.4;  // Flo's travel in the spell (the rotation is from it)
  double max_age_s = 60.0;      // the link is used this long after the last sighting
  double max_gap_s = 2.5;       // Flo's odometry samples farther apart than this are not interpolated
  double max_residual_m = 0.25; // a sighting farther than this from the spell's fit is not Flo
  bool piles = true;            // place a pile Joh did not see made from the reckoned pose
  bool rejoin = true;           // FloReckoned true while reckoned (RejoinFlo; Wander without it)
  bool look = true;             // LookForFlo drives to the reckoned pose during a dump
};

struct FloLink {
  Pose flo_to_joh;              // Flo's odometry frame in Joh's odometry frame
  double last_sighting_t = 0;   // the spell's last sighting that agreed with the fit
  std::size_t sightings = 0;    // that agreed with it
  std::size_t rejected = 0;     // that did not (the finder's mistakes)
};

class FloReckoning {
 public:
  explicit FloReckoning(const FloReckoningConfig& cfg) : cfg_(cfg) {}

  // Flo's odometry report (its send time, s); older than the last one: ignored.
  void add_odometry(double t, const Pose& flo_odometry);
  // A sighting of Flo at frame time t, in Joh's odometry frame, heading resolved.
  void add_sighting(double t, const Pose& in_joh);

  // The link from the last spell in which Flo travelled min_baseline_m, nullopt without one.
  std::optional<FloLink> link() const;
  // Flo in Joh's odometry frame at t (Flo's odometry then, or its latest sample when t is
  // later, up to max_gap_s); nullopt without a link, or when its spell ended more than
  // max_age_s before t.
  std::optional<Pose> flo_at(double t) const;
  std::size_t odometry_samples() const { return odo_.size(); }

 private:
  struct Sample {
    double t;
    Pose p;
  };
  std::optional<Pose> odometry_at(double t, bool extrapolate) const;
  void relink();

  FloReckoningConfig cfg_;
  std::deque<Sample> odo_;       // Flo's reports, its odometry frame
  std::deque<Sample> sightings_; // Joh's odometry frame
  std::optional<FloLink> link_;
};

}  // namespace joh
