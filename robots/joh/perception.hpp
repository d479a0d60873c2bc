#pragma once
// What Joh knows from vision and radio, kept in its odometry frame: obstacle points of the
// free-space grid, litter targets from the interest operator, Flo's poses, the dumps and
// piles Flo announced. Vision results arrive over the radio a second or more after their
// frame, so each is placed with the odometry pose Joh had at the frame's time. Pure logic:
// the Brain feeds it and its FDs and CMs read it.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "cleaning/flo_pose_t.hpp"
#include "cleaning/free_space_t.hpp"
#include "cleaning/litter_seen_t.hpp"
#include "robots/joh/config.hpp"
#include "robots/joh/flo_reckoning.hpp"
#include "robots/joh/geometry.hpp"
#include "robots/joh/look_map.hpp"
#include "robots/joh/pile_places.hpp"

namespace joh {

struct LitterTarget {
  int id = 0;
  Point p;                 // odometry frame
  double first_seen = 0, last_seen = 0;  // frame times, s
  double strength = 0;
  int hits = 0;
  int max_hits = 0;        // the most its hits ever were (hits fall by 2 for each miss: see litter_miss_every_s)
  double missed_s = 0;     // frame time missed since the last miss counted (litter_miss_every_s)
};

struct FloSighting {
  double t = 0;            // frame time, s
  Pose odom;               // Flo in Joh's odometry frame
  Pose rel;                // as the vision server gave it (Joh's frame at the frame time)
};

struct PileEstimate {
  int id = 0;
  Point p;                 // odometry frame
  double announced_t = 0;  // the report's time (Flo's clock = the sim's), s
  double placed_t = 0;     // when Joh placed it, s
  bool done = false;
  bool look_back = false;  // not Flo's report: where Joh has just vacuumed a pile, to look at again
  bool backing = false;    // a look back: GoToPile is backing off to look_back_view_m (not AtPile meanwhile)
  int place = 0;           // not Flo's report: a look at a place where Joh found a pile before (pile_places.hpp)
  bool reckoned = false;   // Flo's report placed with Flo's reckoned pose (Joh did not see Flo then)
  Point placed_p{};        // where it was first placed (p moves to the pile once the camera sees it)
  int sighted = 0;         // the frames of the target p was moved to (0: not seen yet)
};

struct PendingReport {
  double t = 0;            // Flo's send time, s
  double arrived = 0;      // Joh's time, s
  Point pile_in_flo;
};

class Perception {
 public:
  explicit Perception(const JohConfig& cfg);

  // Odometry each control tick (utime us, t s).
  void on_odometry(int64_t utime, const Pose& p);
  // Vision results (arrival at now_s).
  void on_free_space(const cleaning::free_space_t& m, double now_s);
  void on_litter(const cleaning::litter_seen_t& m, double now_s);
  void on_flo(const cleaning::flo_pose_t& m, double now_s);
  // Radio from Flo (fresh messages only). Returns a description for the log.
  std::string on_radio(const std::string& kind, const std::vector<unsigned char>& payload, int64_t utime, double now_s);
  // Once per control tick: placing reports, expiring what is old.
  void update(double now_s);

  const Pose& pose() const { return pose_; }
  double now() const { return now_; }
  const std::vector<LitterTarget>& targets() const { return targets_; }
  bool vision_ok() const { return now_ - last_vision_ < cfg_.vision_stale_s; }
  double last_vision() const { return last_vision_; }
  double last_flo_msg() const { return last_flo_msg_; }

  // Where the camera has seen free floor lately (Wander heads for floor not seen lately).
  const LookMap& look_map() const { return look_; }
  LookMap& look_map() { return look_; }  // Wander's patrol marks its goals tried
  // Obstacle points from free space, in the current body frame, fresh ones only.
  std::vector<Point> obstacles_body() const;
  // The litter target to servo on (near a pending pile if there is one), or nullopt.
  const LitterTarget* target() const;
  double litter_confidence() const;
  void target_done(int id);           // driven over it
  void blacklist_near(const Point& odom_p);   // a bump while servoing: not litter
  bool blacklisted(const Point& odom_p) const;
  bool in_blind_zone(const Point& odom_p) const;

  // Flo.
  double flo_confidence() const;       // FloInView
  std::optional<FloSighting> last_flo() const;
  // Flo now, carried on from its last visible spell by its odometry (flo_reckoning.hpp).
  std::optional<Pose> flo_reckoned() const { return reckon_.flo_at(now_); }
  const FloReckoning& reckoning() const { return reckon_; }
  bool dump_announced() const { return dump_active_; }
  bool flo_dumping() const;            // FloDumping: a dump Joh may watch
  void give_up_look() { look_given_up_ = true; }
  double dump_started() const { return dump_t_; }

  // Piles.
  PileEstimate* pile();                // the oldest pending estimate (Flo's and look backs before revisits)
  const std::vector<PileEstimate>& piles() const { return piles_; }
  void pile_finished(int id, bool vacuumed);
  // The pile is not done but to be looked at again from the view distance (as a look back).
  void pile_recheck(int id);
  // A pile just driven over (its target seen in `hits` frames): one pass of the nozzle
  // misses what lay beside its track, so look at the place again from where the camera
  // sees it (GoToPile, SearchPile), unless it was looked back at lately.
  void look_back_at(const Point& p);
  // A pile (a target once seen in places.min_hits frames) vacuumed at p: a pile place
  // (pile_places.hpp). Once no pile is pending and Flo is not dumping, a place not checked
  // for places.revisit_s becomes a pending estimate.
  void pile_taken(const Point& p);
  const PilePlaces& pile_places() const { return places_; }

  // Counters (health, report).
  int64_t dumps_announced = 0, piles_announced = 0, piles_placed = 0, piles_unplaced = 0, piles_claimed = 0,
          piles_abandoned = 0, litter_msgs = 0, free_space_msgs = 0, flo_msgs = 0, flo_visible_msgs = 0, flo_rejected_msgs = 0,
          stale_results = 0, look_backs = 0, piles_reckoned = 0, flo_odometry_msgs = 0, pile_rechecks = 0;
  // Pile estimates the camera has placed (pile.refine), and the last one: its id and how far
  // the camera's pile was from where the estimate had been placed.
  int64_t piles_sighted = 0;
  std::pair<int, double> last_sighting{0, 0.0};
  // New pile estimates since the last call (for publication).
  std::vector<PileEstimate> take_new_piles();

 private:
  void place(const PendingReport& r);
  void add_pile(PileEstimate e);   // placed_p from p
  void refine_piles();             // pending estimates to the targets seen near them
  const PileEstimate* pending() const;  // pile()'s choice

  JohConfig cfg_;
  OdometryHistory history_;
  Pose pose_;
  double now_ = 0;
  double last_vision_ = -1e9, last_flo_msg_ = -1e9;
  std::vector<std::pair<double, Point>> obstacles_;   // (frame time, odometry point)
  LookMap look_;
  std::vector<LitterTarget> targets_;
  std::vector<std::pair<Point, double>> blacklist_;   // point, until
  int next_target_ = 1, next_pile_ = 1;
  double last_litter_frame_ = -1e9;   // frame time of the last litter result, s
  std::deque<FloSighting> flo_;
  FloReckoning reckon_;
  bool dump_active_ = false, look_given_up_ = false;
  double dump_t_ = -1e9;
  std::vector<PendingReport> reports_;
  std::vector<PileEstimate> piles_, new_piles_;
  PilePlaces places_;
};

}  // namespace joh
