// `abba_netnode` end to end: a separate process publishing the state, obeying a command,
// and saving its learnt state when stopped by SIGINT; a corrupt file stops it with exit 2.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include "harness.hpp"
#include "robots/abba/io/learnt_yaml.hpp"

namespace abba::lcm::test {
namespace {

const std::string kBin = std::string(CLEANING_BINARY_DIR) + "/bin/abba_netnode";

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(AbbaNetnode, PublishesObeysAndSavesOnSigint) {
  const std::string file = scratch("joh.learnt.yaml");
  pal::LcmNode lcm;
  std::vector<cleaning::abba_state_t> states;
  lcm.subscribe<cleaning::abba_state_t>("ABBA_STATE_JOH", [&](const cleaning::abba_state_t& m, const std::string&, int64_t) {
    states.push_back(m);
  });
  const pid_t pid = spawn({kBin, network_path("flo_sweep_dump.yaml"), "--robot", "joh", "--log-level", "warn", "--set",
                           "abba.learnt_file=" + file});
  ASSERT_GT(pid, 0);
  auto wait_for = [&](const std::function<bool()>& done) {
    for (int i = 0; i < 500 && !done(); ++i) lcm.handle(10);
    return done();
  };
  EXPECT_TRUE(wait_for([&] { return states.size() >= 5; }));
  cleaning::abba_command_t c{};
  c.robot = "joh";
  c.op = cleaning::abba_command_t::OP_ACTIVATE;
  c.target = "Stop";
  c.duration_s = 60.0;
  lcm.publish("ABBA_COMMAND_JOH", c);
  EXPECT_TRUE(wait_for([&] { return !states.empty() && states.back().active == "Stop"; }));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 0);
  ASSERT_TRUE(std::filesystem::exists(file));
  // The file saved on stop loads onto the declared network.
  auto net = load("flo_sweep_dump.yaml");
  EXPECT_NO_THROW(io::load_learnt_file(*net, file, registry()));
  // Follow's deactivation by the command was a learning sample: its counts moved.
  const auto fresh = load("flo_sweep_dump.yaml");
  const CmId f = net->cm_id("Follow");
  const FdId t = net->fd_id("Timer");
  EXPECT_NE(net->correlation_entry(f, t)->counts.total(), fresh->correlation_entry(f, t)->counts.total());
  for (const auto& m : states) EXPECT_EQ(m.robot, "joh");
}

TEST(AbbaNetnode, CorruptLearntFileIsExitTwo) {
  const std::string file = scratch("joh.learnt.yaml");
  {
    std::ofstream out(file);
    out << "abba_learnt_state: 1\ncorrelations:\n  - {cm: Follow, fd: Timer, bt: -1, bf: 0, rt: 0, rf: 0, w: 0.5}\n";
  }
  const pid_t pid = spawn({kBin, network_path("flo_sweep_dump.yaml"), "--robot", "joh", "--log-level", "off", "--set",
                           "abba.learnt_file=" + file});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(wait_exit(pid), 2);
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_TRUE(std::filesystem::exists(file + ".corrupt"));
}

}  // namespace
}  // namespace abba::lcm::test
