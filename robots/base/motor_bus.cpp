#include "robots/base/motor_bus.hpp"

#include <spdlog/spdlog.h>

namespace robots {

namespace {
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
  settle_timeout_s_ = p.get<double>("lockstep_settle_timeout_s", 0.05);
  bus_ = pal::can::open(url);
  master_ = std::make_unique<motor::master::MotorMaster>(cfg, [this](const pal::can::Frame& f) {
    spdlog::trace("send {:03X} [{}]", f.id, f.dlc);
    if (!bus_->send(f)) ++send_errors_;
  });
  unit.watch_fd(bus_->fd(), [this] { on_frames(); });
  unit.on_poll([this] {
    if (holding_ && pal::monotonic_us() - hold_start_us_ > static_cast<int64_t>(settle_timeout_s_ * 1e6)) {
      // A drive that does not answer must not stall the run; the master's own timeouts
      // (in sim time) deal with it.
      holding_ = false;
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
  // In lockstep, frames are handled inside a tick only (while its cycle settles), each
  // stamped with that tick's time; what arrives between ticks waits for the next one.
  const bool now_ok = !unit_.lockstep() || holding_;
  while (auto f = bus_->receive(std::chrono::nanoseconds(0))) {
    if (now_ok) process(*f);
    else pending_.push_back(*f);
  }
  if (holding_ && master_->cycle_settled()) {
    holding_ = false;
    spdlog::trace("cycle settled");
    unit_.release_tick();
  }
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
