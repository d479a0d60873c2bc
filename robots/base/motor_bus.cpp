#include "robots/base/motor_bus.hpp"

#include <spdlog/spdlog.h>

namespace robots {

namespace {
constexpr double kSilentSettleTimeoutS = 0.05;
canopen::Time as_time(int64_t us) { return canopen::Time{us}; }
}  // namespace

MotorBus::MotorBus(pal::Unit& unit, const std::string& robot, const std::string& url) : unit_(unit), robot_(robot) {
  auto& p = unit.params();
  motor::master::MasterConfig cfg = motor::master::default_master_config(robot);
  if (const YAML::Node n = p.node("motor_bus")) {
    try {
      cfg = motor::master::parse_master_config(n, p.source(), cfg);
    } catch (const std::invalid_argument& e) {
      throw pal::Error("{}", e.what());
    }
  }
  settle_timeout_s_ = p.get<double>("lockstep_settle_timeout_s", 2.0);
  bus_ = pal::can::open(url);
  master_ = std::make_unique<motor::master::MotorMaster>(cfg, [this](const pal::can::Frame& f) {
    spdlog::trace("send {:03X} [{}]", f.id, f.dlc);
    if (!bus_->send(f)) ++send_errors_;
  });
  unit.watch_fd(bus_->fd(), [this] { on_frames(); });
  unit.on_poll([this] {
    // A drive that does not answer must not stall the run; the master's own timeouts (in
    // sim time) deal with it. The wait is long, as a busy machine can delay an answer by
    // a lot and a cycle cut short does not repeat; after one timeout it is short until the
    // drives answer again, so a dead drive costs one long wait, not one per tick.
    const double timeout_s = drives_silent_ ? kSilentSettleTimeoutS : settle_timeout_s_;
    if (holding_ && pal::monotonic_us() - hold_start_us_ > static_cast<int64_t>(timeout_s * 1e6)) {
      holding_ = false;
      drives_silent_ = true;
      ++settle_timeouts_;
      spdlog::debug("lockstep: cycle at {} not settled after {} s: waiting for {}", unit_.clock().now_us(),
                    settle_timeout_s_, master_->unsettled_reason());
      unit_.release_tick();
    }
  });
  auto& h = unit.health();
  h.add_counter("motors_ready", [this] { return master_->ready() ? 1.0 : 0.0; });
  h.add_counter("can_send_errors", [this] { return static_cast<double>(send_errors_); });
  h.add_counter("lockstep_settle_timeouts", [this] { return static_cast<double>(settle_timeouts_); });
  h.add_counter("can_malformed", [this] { return static_cast<double>(master_->health().malformed); });
  h.add_counter("sdo_timeouts", [this] { return static_cast<double>(master_->health().sdo_timeouts); });
  h.add_counter("emcys", [this] { return static_cast<double>(master_->health().emcys); });
  spdlog::info("{}'s motor bus on {}", robot, bus_->url());
}

void MotorBus::process(const pal::can::Frame& f) {
  spdlog::trace("recv {:03X} [{}]", f.id, f.dlc);
  master_->on_frame(f, as_time(unit_.clock().now_us()));
}

void MotorBus::on_frames() {
  // In lockstep, frames are handled inside a tick only, while its cycle settles, each
  // stamped with that tick's time. The frame that settles the cycle is the tick's last:
  // whatever comes after it (read in the same batch or not) waits for the next tick, so
  // the split does not depend on how the frames happened to be read.
  while (auto f = bus_->receive(std::chrono::nanoseconds(0))) {
    if (!unit_.lockstep()) {
      process(*f);
    } else if (holding_) {
      process(*f);
      if (master_->cycle_settled()) settle();
    } else {
      pending_.push_back(*f);
    }
  }
  if (holding_ && master_->cycle_settled()) settle();
}

void MotorBus::settle() {
  holding_ = false;
  drives_silent_ = false;
  spdlog::trace("cycle settled");
  unit_.release_tick();
}

void MotorBus::command_body(double v, double w) {
  const auto& c = master_->config();
  last_v_ = v;
  last_w_ = w;
  master_->command_wheels((v - w * c.wheel_base / 2) / c.wheel_radius, (v + w * c.wheel_base / 2) / c.wheel_radius);
}

void MotorBus::cycle(int64_t now_us) {
  if (!started_) {
    master_->start(as_time(now_us));
    started_ = true;
  }
  if (unit_.lockstep()) {
    // Everything the drives sent in the last tick was sent before they acknowledged it, so
    // it is in the socket now, read or not: take all of it into this tick, in bus order,
    // before this tick's frames go out (the same frames in the same tick, every run).
    while (auto f = bus_->receive(std::chrono::nanoseconds(0))) pending_.push_back(*f);
  }
  while (!pending_.empty()) {
    process(pending_.front());
    pending_.pop_front();
  }
  if (!unit_.lockstep()) on_frames();
  spdlog::trace("cycle at {}", now_us);
  master_->update(as_time(now_us));
  if (unit_.lockstep() && !master_->cycle_settled()) {
    holding_ = true;
    hold_start_us_ = pal::monotonic_us();
    unit_.hold_tick();
  }
  const auto& h = master_->health();
  if (!h.ready) unit_.health().set_state("degraded", "motors: " + h.reason);
  else if (unit_.health().state() == "degraded") unit_.health().set_state("running");
}

cleaning::odometry_t MotorBus::odometry_msg(int64_t utime) const {
  const auto o = master_->odometry();
  cleaning::odometry_t m{};
  m.utime = utime;
  m.robot = robot_;
  m.pose = {o.pose.x, o.pose.y, o.pose.theta};
  for (int i = 0; i < 9; ++i) m.cov[i] = o.covariance(i / 3, i % 3);
  m.v = last_v_;
  m.w = last_w_;
  m.distance_m = o.distance;
  return m;
}

}  // namespace robots
