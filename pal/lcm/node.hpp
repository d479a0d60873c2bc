#pragma once
// The LCM node: typed subscriptions with lambdas (lcm 1.3.1 has none), publishing, a
// handle loop with timeout. A message that fails to decode is counted and logged once
// per channel with its channel and size; it never reaches the handler or crashes.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "pal/core/error.hpp"

namespace pal {

// Loopback only (ttl=0): nothing leaves the host unless the user asks for it.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct ChannelStats {
  int64_t received = 0;
  int64_t decode_errors = 0;
  int64_t handler_errors = 0;
};

class LcmNode {
 public:
  explicit LcmNode(const std::string& url = kDefaultLcmUrl);
  ~LcmNode();
  LcmNode(const LcmNode&) = delete;
  LcmNode& operator=(const LcmNode&) = delete;

  const std::string& url() const { return url_; }
  int fileno() { return lcm_.getFileno(); }

  template <typename T>
  using Handler = std::function<void(const T& msg, const std::string& channel, int64_t recv_utime)>;

  // Subscribes to `channel` (an LCM regex) with a typed handler.
  template <typename T>
  void subscribe(const std::string& channel, Handler<T> handler, int queue_capacity = 30);

  // Raw bytes, for relays and loggers.
  using RawHandler = std::function<void(const void* data, int size, const std::string& channel, int64_t recv_utime)>;
  void subscribe_raw(const std::string& channel, RawHandler handler, int queue_capacity = 30);

  template <typename T>
  void publish(const std::string& channel, const T& msg) {
    if (lcm_.publish(channel, &msg) != 0) ++publish_errors_;
  }
  void publish_raw(const std::string& channel, const void* data, unsigned size) {
    if (lcm_.publish(channel, data, size) != 0) ++publish_errors_;
  }

  // Handles at most one message, waiting up to `timeout_ms` (0 = poll). Returns
  // true if a message was handled.
  bool handle(int timeout_ms);
  // Handles every message already waiting.
  int drain();

  int64_t decode_errors() const;
  int64_t handler_errors() const;
  int64_t publish_errors() const { return publish_errors_; }
  const std::map<std::string, ChannelStats>& channel_stats() const { return stats_; }

  // Called by a subscription when a message fails to decode (also for tests).
  void report_decode_error(const std::string& channel, int size, const std::string& type);
  void report_handler_error(const std::string& channel, const std::string& what);

 private:
  struct Sub {
    virtual ~Sub() = default;
  };
  template <typename T>
  struct TypedSub;
  struct RawSub;

  std::string url_;
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<Sub>> subs_;
  std::map<std::string, ChannelStats> stats_;
  int64_t publish_errors_ = 0;
};

template <typename T>
struct LcmNode::TypedSub : LcmNode::Sub {
  LcmNode* node;
  Handler<T> fn;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    auto& st = node->stats_[channel];
    ++st.received;
    T msg;
    if (msg.decode(rbuf->data, 0, rbuf->data_size) < 0) {
      node->report_decode_error(channel, static_cast<int>(rbuf->data_size), T::getTypeName());
      return;
    }
    try {
      fn(msg, channel, rbuf->recv_utime);
    } catch (const std::exception& e) {
      node->report_handler_error(channel, e.what());
    }
  }
};

template <typename T>
void LcmNode::subscribe(const std::string& channel, Handler<T> handler, int queue_capacity) {
  auto sub = std::make_unique<TypedSub<T>>();
  sub->node = this;
  sub->fn = std::move(handler);
  lcm::Subscription* s = lcm_.subscribe(channel, &TypedSub<T>::on, sub.get());
  if (!s) throw Error("LCM: cannot subscribe to '{}'", channel);
  s->setQueueCapacity(queue_capacity);
  subs_.push_back(std::move(sub));
}

}  // namespace pal
