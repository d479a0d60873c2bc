#include "pal/lcm/node.hpp"

#include <poll.h>

#include <cerrno>

#include <spdlog/spdlog.h>

namespace pal {

struct LcmNode::RawSub : LcmNode::Sub {
  LcmNode* node;
  RawHandler fn;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    ++node->stats_[channel].received;
    try {
      fn(rbuf->data, static_cast<int>(rbuf->data_size), channel, rbuf->recv_utime);
    } catch (const std::exception& e) {
      node->report_handler_error(channel, e.what());
    }
  }
};

LcmNode::LcmNode(const std::string& url) : url_(url), lcm_(url) {
  if (!lcm_.good())
    throw Error("LCM: cannot open '{}' (in a fresh network namespace: ip link set lo up; "
                "ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo)", url);
}

LcmNode::~LcmNode() = default;

void LcmNode::subscribe_raw(const std::string& channel, RawHandler handler, int queue_capacity) {
  auto sub = std::make_unique<RawSub>();
  sub->node = this;
  sub->fn = std::move(handler);
  lcm::Subscription* s = lcm_.subscribe(channel, &RawSub::on, sub.get());
  if (!s) throw Error("LCM: cannot subscribe to '{}'", channel);
  s->setQueueCapacity(queue_capacity);
  subs_.push_back(std::move(sub));
}

bool LcmNode::handle(int timeout_ms) {
  errno = 0;
  const int r = lcm_.handleTimeout(timeout_ms);
  if (r < 0 && errno == EINTR) return false;   // a signal (a stop request) woke the wait
  if (r < 0) throw Error("LCM: handle failed on '{}'", url_);
  return r > 0;
}

int LcmNode::drain() {
  int n = 0;
  while (handle(0)) ++n;
  return n;
}

int64_t LcmNode::decode_errors() const {
  int64_t n = 0;
  for (const auto& [c, s] : stats_) n += s.decode_errors;
  return n;
}

int64_t LcmNode::handler_errors() const {
  int64_t n = 0;
  for (const auto& [c, s] : stats_) n += s.handler_errors;
  return n;
}

void LcmNode::report_decode_error(const std::string& channel, int size, const std::string& type) {
  auto& st = stats_[channel];
  if (st.decode_errors++ == 0)
    spdlog::warn("LCM channel '{}': a message of {} bytes does not decode as {}; dropped (further "
                 "errors on this channel are counted, not logged)", channel, size, type);
}

void LcmNode::report_handler_error(const std::string& channel, const std::string& what) {
  auto& st = stats_[channel];
  if (st.handler_errors++ == 0)
    spdlog::error("LCM channel '{}': handler failed: {} (further errors counted, not logged)", channel, what);
}

}  // namespace pal
