#pragma once
// Hooks for tools around the core (trace writer, LCM state publisher, GUIs). Called from
// inside the network's operations, so they must not change the network.
#include "robots/abba/core/types.hpp"

namespace abba {

class Network;

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_activated(const Network& /*net*/, CmId /*cm*/) {}
  virtual void on_deactivated(const Network& /*net*/, CmId /*cm*/) {}
  // A once-only goal was achieved (and dropped), or a permanent goal came to hold.
  virtual void on_goal_achieved(const Network& /*net*/, const Goal& /*goal*/) {}
  virtual void on_step(const Network& /*net*/) {}
  virtual void on_selection(const Network& /*net*/) {}
};

}  // namespace abba
