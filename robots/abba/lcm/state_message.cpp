#include "robots/abba/lcm/state_message.hpp"

#include <cctype>

namespace abba::lcm {
namespace {
std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::string state_channel(const std::string& robot) { return "ABBA_STATE_" + upper(robot); }
std::string command_channel(const std::string& robot) { return "ABBA_COMMAND_" + upper(robot); }

cleaning::abba_state_t to_state_message(const Snapshot& s, const std::string& robot, int64_t utime) {
  cleaning::abba_state_t m{};
  m.utime = utime;
  m.robot = robot;
  m.step = static_cast<int64_t>(s.step);
  m.theta = s.theta;
  m.active = s.active;
  m.n_cm = static_cast<int32_t>(s.cm.size());
  m.cm = s.cm;
  m.activation = s.activation;
  m.ready.assign(s.ready.begin(), s.ready.end());
  m.n_fd = static_cast<int32_t>(s.fd.size());
  m.fd = s.fd;
  m.confidence = s.confidence;
  m.n_corr = static_cast<int32_t>(s.corr.size());
  m.corr_cm.reserve(s.corr.size());
  m.corr_fd.reserve(s.corr.size());
  m.corr.reserve(s.corr.size());
  for (const auto& c : s.corr) {
    m.corr_cm.push_back(c.cm);
    m.corr_fd.push_back(c.fd);
    m.corr.push_back(c.w);
  }
  m.n_goals = static_cast<int16_t>(s.goals.size());
  m.goals = s.goals;
  return m;
}

}  // namespace abba::lcm
