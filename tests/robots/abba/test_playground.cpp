// Runs the `abba` executable on the classic networks: goals reached, traces complete and
// repeatable, DOT rendered.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

const std::string kBin = std::string(CLEANING_BINARY_DIR) + "/bin/abba";
const std::string kNets = std::string(CLEANING_SOURCE_DIR) + "/config/networks/";
const std::string kTmp = std::string(CLEANING_BINARY_DIR) + "/abba_playground_test";

struct CmdResult {
  int status;
  std::string out;
};

// ctest runs each test of this file as its own process, in parallel: every call captures
// into a file of its own (pid and call count) so one test never reads another's output.
CmdResult run(const std::string& args) {
  static int calls = 0;
  std::system(("mkdir -p " + kTmp).c_str());
  const std::string out = kTmp + "/stdout." + std::to_string(::getpid()) + "." + std::to_string(++calls) + ".txt";
  const int rc = std::system((kBin + " " + args + " > " + out + " 2>&1").c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WEXITSTATUS(rc), ss.str()};
}

std::vector<YAML::Node> read_trace(const std::string& path) {
  std::vector<YAML::Node> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) out.push_back(YAML::Load(line));
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_fields(const YAML::Node& r, long tick) {
  EXPECT_EQ(r["tick"].as<long>(), tick);
  EXPECT_TRUE(r["theta"].IsScalar());
  EXPECT_TRUE(r["active"].IsDefined());
  EXPECT_TRUE(r["A"].IsMap());
  EXPECT_TRUE(r["C"].IsMap());
  EXPECT_TRUE(r["W"].IsMap());
  ASSERT_TRUE(r["in"].IsMap());
  EXPECT_EQ(r["in"].size(), r["A"].size());
  for (auto it = r["in"].begin(); it != r["in"].end(); ++it) EXPECT_EQ(it->second.size(), 6u);
}

TEST(Playground, TwoHandedRobotReachesItsGoals) {
  const std::string trace = kTmp + "/two.jsonl";
  const CmdResult r = run("run " + kNets + "maes/two_handed_robot.yaml --ticks 60 --trace " + trace);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("goals achieved: BoardSanded SelfPainted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("all goals hold at the end: yes"), std::string::npos) << r.out;
  const auto recs = read_trace(trace);
  ASSERT_EQ(recs.size(), 60u);
  for (std::size_t i = 0; i < recs.size(); ++i) expect_fields(recs[i], static_cast<long>(i));
  EXPECT_EQ(recs.back()["C"]["BoardSanded"].as<double>(), 1.0);
  EXPECT_EQ(recs.back()["C"]["SelfPainted"].as<double>(), 1.0);
  EXPECT_EQ(recs.back()["goals"].size(), 0u);
}

TEST(Playground, SussmanAnomalyReachesBothGoalsAndRepeatsToTheBit) {
  const std::string t1 = kTmp + "/sussman1.jsonl", t2 = kTmp + "/sussman2.jsonl";
  ASSERT_EQ(run("run " + kNets + "maes/sussman_anomaly.yaml --ticks 60 --trace " + t1).status, 0);
  ASSERT_EQ(run("run " + kNets + "maes/sussman_anomaly.yaml --ticks 60 --trace " + t2).status, 0);
  EXPECT_EQ(slurp(t1), slurp(t2));
  bool both = false;
  for (const auto& r : read_trace(t1)) {
    both = both || (r["C"]["OnAB"].as<double>() > 0.5 && r["C"]["OnBC"].as<double>() > 0.5);
  }
  EXPECT_TRUE(both);
}

TEST(Playground, UntilGoalsStopsWhereEveryGoalFirstHolds) {
  // Run on, the network keeps moving A on and off B (the only ready CMs once both hold);
  // the first tick at which both hold is reported either way, and --until-goals stops there.
  const CmdResult on = run("run " + kNets + "maes/sussman_anomaly.yaml --ticks 200");
  ASSERT_EQ(on.status, 0) << on.out;
  const auto at = on.out.find("all goals first held together at tick: ");
  ASSERT_NE(at, std::string::npos) << on.out;
  const long tick = std::stol(on.out.substr(at + 39));
  EXPECT_GT(tick, 0);
  const CmdResult stop = run("run " + kNets + "maes/sussman_anomaly.yaml --ticks 200 --until-goals");
  ASSERT_EQ(stop.status, 0) << stop.out;
  EXPECT_NE(stop.out.find("all goals hold at the end: yes"), std::string::npos) << stop.out;
  EXPECT_NE(stop.out.find("all goals first held together at tick: " + std::to_string(tick)), std::string::npos)
      << stop.out;
  EXPECT_EQ(stop.out.find("goals achieved: OnBC OnAB OnBC OnAB OnAB"), std::string::npos) << stop.out;
}

TEST(Playground, Figure8WithScriptAndSteps) {
  const std::string script = kTmp + "/cond.yaml";
  std::system(("mkdir -p " + kTmp).c_str());
  std::ofstream(script) << "{20: {FrontHit: 1.0}}\n";
  const std::string trace = kTmp + "/flo.jsonl";
  const CmdResult r = run("run " + kNets + "flo_sweep_dump.yaml --ticks 120 --steps-per-tick 2 --script " + script +
                    " --trace " + trace);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("activate Stop"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("activate DumpLitter"), std::string::npos) << r.out;
  const auto recs = read_trace(trace);
  ASSERT_EQ(recs.size(), 120u);
  EXPECT_EQ(recs[20]["C"]["FrontHit"].as<double>(), 1.0);
  EXPECT_EQ(recs[19]["C"]["FrontHit"].as<double>(), 0.0);
  EXPECT_EQ(recs[9]["step"].as<int>(), 20);  // two spreading steps per tick
}

TEST(Playground, NoiseDependsOnTheSeedOnly) {
  const std::string a = kTmp + "/n1.jsonl", b = kTmp + "/n2.jsonl", c = kTmp + "/n3.jsonl";
  const std::string net = kNets + "maes/two_handed_robot.yaml --ticks 30 --noise 0.2 ";
  ASSERT_EQ(run("run " + net + "--seed 7 --trace " + a).status, 0);
  ASSERT_EQ(run("run " + net + "--seed 7 --trace " + b).status, 0);
  ASSERT_EQ(run("run " + net + "--seed 8 --trace " + c).status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_NE(slurp(a), slurp(c));
}

TEST(Playground, ErrorsNameTheFileLineAndKey) {
  std::system(("mkdir -p " + kTmp).c_str());
  const std::string bad = kTmp + "/bad.yaml";
  std::ofstream(bad) << "fds:\n  - {name: A}\ncms:\n  - {name: M, pre: [B]}\n";
  const CmdResult r = run("run " + bad + " --ticks 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find(bad + ":4:21: key 'cms[0].pre[0]': undefined FD or marker 'B'"), std::string::npos) << r.out;
}

TEST(Playground, DotWritesDotSvgAndPng) {
  const std::string out = kTmp + "/flo_derived.dot";
  const CmdResult r = run("dot " + kNets + "flo_sweep_dump.yaml --links derived -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(slurp(out).find("succ"), std::string::npos);
  if (std::system("command -v dot >/dev/null 2>&1") == 0) {
    EXPECT_NE(slurp(kTmp + "/flo_derived.svg").find("<svg"), std::string::npos);
    EXPECT_EQ(slurp(kTmp + "/flo_derived.png").substr(1, 3), "PNG");
  }
}

}  // namespace
