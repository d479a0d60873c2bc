// The YAML loader's errors (each names file, line, column and key), scripts, the learnt
// state round trip, the trace record and the DOT output.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>

#include "robots/abba/core/errors.hpp"
#include "robots/abba/io/dot_writer.hpp"
#include "robots/abba/io/learnt_yaml.hpp"
#include "robots/abba/io/script_yaml.hpp"
#include "robots/abba/io/trace_writer.hpp"
#include "tests/robots/abba/helpers.hpp"

namespace abba {
namespace {

struct Expected {
  int line, column;
  std::string key, message_part;
};

void expect_error(const std::string& yaml, const Expected& e, const Registry& reg = Registry::with_builtins()) {
  try {
    io::load_network_string(yaml, reg, "net.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const io::LoadError& err) {
    EXPECT_EQ(err.file(), "net.yaml");
    EXPECT_EQ(err.line(), e.line) << err.what();
    EXPECT_EQ(err.column(), e.column) << err.what();
    EXPECT_EQ(err.key(), e.key) << err.what();
    EXPECT_NE(std::string(err.what()).find(e.message_part), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("net.yaml:" + std::to_string(e.line) + ":" + std::to_string(e.column)),
              std::string::npos)
        << err.what();
  }
}

TEST(YamlErrors, SyntaxError) { expect_error("fds: [a, b\ncms: x\n", {2, 4, "", "YAML syntax error"}); }

TEST(YamlErrors, UnknownTopLevelKey) { expect_error("fds: []\nfeature_detectors: []\n", {2, 1, "feature_detectors", "unknown key"}); }

TEST(YamlErrors, UnknownParameter) { expect_error("params: {pi: 20, tehta: 4}\n", {1, 18, "params.tehta", "allowed: pi"}); }

TEST(YamlErrors, ParameterNotANumber) { expect_error("params:\n  gamma: lots\n", {2, 10, "params.gamma", "expected a number"}); }

TEST(YamlErrors, ParameterOutOfRange) { expect_error("params: {T: 1.5}\n", {1, 13, "params.T", "[0,1)"}); }

TEST(YamlErrors, FdWithoutName) { expect_error("fds:\n  - {init: 1}\n", {2, 5, "fds[0].name", "needs a name"}); }

TEST(YamlErrors, DuplicateFd) {
  expect_error("fds:\n  - {name: A}\n  - {name: A}\n", {3, 12, "fds[1].name", "duplicate"});
}

TEST(YamlErrors, UnknownFdTypeListsTheKnownOnes) {
  expect_error("fds:\n  - {name: A, type: sonar}\n", {2, 21, "fds[0].type", "known: scripted, timer"});
}

TEST(YamlErrors, TimerNeedsItsPeriod) {
  expect_error("fds:\n  - {name: T, type: timer}\n", {2, 5, "fds[0].period_s", "required parameter"});
  expect_error("fds:\n  - {name: T, type: timer, period_s: -1}\n", {2, 38, "fds[0].period_s", "> 0"});
}

TEST(YamlErrors, KeyTheTypeDoesNotAccept) {
  expect_error("fds:\n  - {name: A, period_s: 3}\n", {2, 15, "fds[0].period_s", "unknown key"});
}

TEST(YamlErrors, InitOutOfRange) { expect_error("fds:\n  - {name: A, init: 2}\n", {2, 21, "fds[0].init", "[0,1]"}); }

TEST(YamlErrors, UnknownCmTypeListsTheKnownOnes) {
  expect_error("cms:\n  - {name: M, type: vacuum}\n", {2, 21, "cms[0].type", "known: scripted"});
}

TEST(YamlErrors, PreconditionNamesAnUndefinedFd) {
  expect_error("fds:\n  - {name: A}\ncms:\n  - name: M\n    pre: [A, \"!Nowhere\"]\n",
               {5, 14, "cms[0].pre[1]", "undefined FD or marker 'Nowhere'"});
}

TEST(YamlErrors, CorrelationNamesAnUndefinedFd) {
  expect_error("fds:\n  - {name: A}\ncms:\n  - {name: M, corr: {A: 0.5, B: 1}}\n",
               {4, 30, "cms[0].corr.B", "undefined FD 'B'"});
}

TEST(YamlErrors, CorrelationOutOfRange) {
  expect_error("fds:\n  - {name: A}\ncms:\n  - {name: M, corr: {A: 1.5}}\n", {4, 22, "cms[0].corr.A", "[-1,1]"});
}

TEST(YamlErrors, FixedNamesAnUndefinedFd) {
  expect_error("fds:\n  - {name: A}\ncms:\n  - {name: M, fixed: [Q]}\n", {4, 23, "cms[0].fixed[0]", "undefined FD 'Q'"});
}

TEST(YamlErrors, EffectNamesAnUndefinedFd) {
  expect_error("fds:\n  - {name: A}\ncms:\n  - {name: M, effects: {Z: 1}}\n", {4, 25, "cms[0].effects.Z", "undefined FD 'Z'"});
}

TEST(YamlErrors, EffectsOnlyForScriptedCms) {
  Registry reg = Registry::with_builtins();
  reg.register_cm_functions("motor", {}, {}, {});
  expect_error("fds:\n  - {name: A}\ncms:\n  - {name: M, type: motor, effects: {A: 1}}\n",
               {4, 5, "cms[0].effects", "only scripted CMs"}, reg);
}

TEST(YamlErrors, DurationMustBePositive) {
  expect_error("cms:\n  - {name: M, duration: 0}\n", {2, 25, "cms[0].duration", ">= 1"});
}

TEST(YamlErrors, DuplicateCm) { expect_error("cms:\n  - {name: M}\n  - {name: M}\n", {3, 12, "cms[1].name", "duplicate CM"}); }

TEST(YamlErrors, GoalNamesAnUndefinedFd) {
  expect_error("goals:\n  - {cond: \"!Clean\"}\n", {2, 12, "goals[0].cond", "undefined FD or marker 'Clean'"});
}

TEST(YamlErrors, GoalKind) {
  expect_error("fds:\n  - {name: A}\ngoals:\n  - {cond: A, kind: forever}\n", {4, 21, "goals[0].kind", "'once' or 'permanent'"});
}

TEST(YamlErrors, MarkerBoundToAnUndefinedFd) {
  expect_error("markers:\n  - {name: M, fd: X}\n", {2, 19, "markers[0].fd", "undefined FD 'X'"});
}

TEST(YamlErrors, MissingFile) {
  try {
    io::load_network_file("/nonexistent/net.yaml", Registry::with_builtins());
    ADD_FAILURE();
  } catch (const io::LoadError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/net.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(Yaml, LoadsTheSchemaOfTheIssue) {
  auto net = test::load(R"(
params: {pi: 20, theta: 45, phi: 20, gamma: 70, delta: 50, T: 0.5, R: 0.1, prior_strength: 10}
fds:
  - {name: HandEmpty, init: 1.0}
  - {name: SprayerSomewhere, init: 1.0}
  - {name: SprayerInHand}
  - {name: Timer, type: timer, period_s: 5}
cms:
  - name: PickUpSprayer
    pre: [HandEmpty, SprayerSomewhere]
    corr: {SprayerInHand: 1.0, HandEmpty: -1.0}
    fixed: [SprayerInHand]
    effects: {SprayerInHand: 1.0, HandEmpty: 0.0}
    duration: 1
goals:
  - {cond: SprayerInHand, kind: once}
  - {cond: "!Timer", kind: permanent}
markers: []
)");
  EXPECT_EQ(net->fd_count(), 4u);
  EXPECT_EQ(net->cm_count(), 1u);
  const CmId m = net->cm_id("PickUpSprayer");
  EXPECT_EQ(net->correlation(m, net->fd_id("HandEmpty")), -1.0);
  EXPECT_TRUE(net->correlation_entry(m, net->fd_id("SprayerInHand"))->fixed);
  ASSERT_EQ(net->goals().size(), 2u);
  EXPECT_EQ(net->goals()[1].kind, GoalKind::Permanent);
  EXPECT_TRUE(net->goals()[1].lit.negated);
  EXPECT_EQ(net->preconditions(m).size(), 2u);
}

TEST(Script, AppliesAtTheNamedTickAndReportsErrors) {
  auto net = test::load("fds:\n  - {name: A}\n  - {name: B, init: 1}\n");
  const io::Script s = io::load_script_string("{0: {A: 1.0}, 3: {B: 0.0}}", *net, "cond.yaml");
  for (int t = 0; t < 5; ++t) {
    net->tick([&](Network& n) { s.apply(n); });
    EXPECT_EQ(net->confidence(net->fd_id("A")), 1.0);
    EXPECT_EQ(net->confidence(net->fd_id("B")), t < 3 ? 1.0 : 0.0) << t;
  }
  auto err = [&](const std::string& text, const std::string& key, const std::string& part) {
    try {
      io::load_script_string(text, *net, "cond.yaml");
      ADD_FAILURE() << text;
    } catch (const io::LoadError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.line(), 1);
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  err("{0: {Q: 1}}", "0.Q", "undefined FD 'Q'");
  err("{0: {A: 3}}", "0.A", "[0,1]");
  err("{soon: {A: 1}}", "soon", "expected an integer");
}

TEST(LearntState, SaveAndLoadRoundTripIsExact) {
  const std::string path = std::string(CLEANING_BINARY_DIR) + "/abba_learnt_roundtrip.yaml";
  const Registry reg = Registry::with_builtins();
  auto net = test::load_file("maes/two_handed_robot.yaml");
  for (int t = 0; t < 40; ++t) net->tick();  // learning happened on the way
  // Run-time changes: an FD, a CM using it, a marker, a removed CM, a new precondition.
  FdSpec fs;
  fs.name = "Wet";
  fs.init = 0.25;
  net->add_fd(fs, reg);
  CmSpec cs;
  cs.name = "Dry";
  cs.pre = {"Wet"};
  cs.effects = {{"Wet", 0.0}};
  cs.duration = 4;
  const CmId dry = net->add_cm(cs, reg);
  net->set_correlation(dry, net->fd_id("Wet"), -0.75);
  net->add_marker("Tool", net->fd_id("SanderInHand"));
  net->remove_cm(net->cm_id("PutDownBoardLeft"));
  net->add_precondition(net->cm_id("SprayPaintSelf"), net->parse_literal("!Wet"));
  io::save_learnt_file(*net, path);

  auto fresh = test::load_file("maes/two_handed_robot.yaml");
  io::load_learnt_file(*fresh, path, reg);
  EXPECT_EQ(fresh->cm_id("PutDownBoardLeft"), kNone);
  ASSERT_NE(fresh->cm_id("Dry"), kNone);
  ASSERT_NE(fresh->marker_id("Tool"), kNone);
  EXPECT_EQ(fresh->fd_name(fresh->marker_binding(fresh->marker_id("Tool"))), "SanderInHand");
  EXPECT_EQ(fresh->fd_spec(fresh->fd_id("Wet")).init, 0.25);
  EXPECT_EQ(fresh->cm_spec(fresh->cm_id("Dry")).duration, 4);
  std::size_t compared = 0;
  for (CmId m = 0; m < net->cm_slots(); ++m) {
    if (!net->cm_alive(m)) continue;
    const CmId fm = fresh->cm_id(net->cm_name(m));
    ASSERT_NE(fm, kNone) << net->cm_name(m);
    std::vector<std::string> a, b;
    for (const auto& l : net->preconditions(m)) a.push_back(net->literal_text(l));
    for (const auto& l : fresh->preconditions(fm)) b.push_back(fresh->literal_text(l));
    EXPECT_EQ(a, b) << net->cm_name(m);
    for (const auto& e : net->correlations(m)) {
      const CorrEntry* f = fresh->correlation_entry(fm, fresh->fd_id(net->fd_name(e.fd)));
      ASSERT_NE(f, nullptr);
      EXPECT_EQ(f->w, e.w);  // bit for bit
      EXPECT_EQ(f->counts.bt, e.counts.bt);
      EXPECT_EQ(f->counts.bf, e.counts.bf);
      EXPECT_EQ(f->counts.rt, e.counts.rt);
      EXPECT_EQ(f->counts.rf, e.counts.rf);
      EXPECT_EQ(f->fixed, e.fixed);
      ++compared;
    }
  }
  EXPECT_GT(compared, 50u);  // learning filled the rows of the CMs that ran
  // Saving the loaded network again gives the same file.
  const std::string again = path + ".again";
  io::save_learnt_file(*fresh, again);
  std::ifstream f1(path), f2(again);
  const std::string t1((std::istreambuf_iterator<char>(f1)), {}), t2((std::istreambuf_iterator<char>(f2)), {});
  EXPECT_EQ(t1, t2);
  std::remove(path.c_str());
  std::remove(again.c_str());
}

TEST(LearntState, BadFilesAreErrorsWithTheirPlace) {
  auto net = test::load_file("maes/two_handed_robot.yaml");
  try {
    io::learnt_state_from_yaml("abba_learnt_state: 1\ncorrelations:\n  - {cm: X, fd: Y, bt: 1}\n", "l.yaml");
    ADD_FAILURE();
  } catch (const io::LoadError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "correlations[0].bf");
  }
  const auto st = io::learnt_state_from_yaml(
      "abba_learnt_state: 1\ncorrelations:\n  - {cm: Nobody, fd: LeftEmpty, bt: 1, bf: 0, rt: 0, rf: 0, w: 1}\n");
  EXPECT_THROW(import_learnt(*net, st, Registry::with_builtins()), ConfigError);
}

TEST(Trace, RecordHasTheFieldsOfTheIssue) {
  auto net = test::load_file("flo_sweep_dump.yaml");
  net->tick();
  const YAML::Node r = YAML::Load(io::trace_record(*net));
  EXPECT_EQ(r["tick"].as<int>(), 0);
  EXPECT_EQ(r["theta"].as<double>(), 45.0);
  EXPECT_EQ(r["active"].as<std::string>(), "Follow");
  EXPECT_EQ(r["A"]["Follow"].as<double>(), net->activation(net->cm_id("Follow")));  // full precision
  EXPECT_EQ(r["C"]["Timer"].as<double>(), 0.0);
  ASSERT_EQ(r["in"]["Follow"].size(), 6u);
  EXPECT_EQ(r["in"]["Follow"][0].as<double>(), net->input(net->cm_id("Follow"), kSituation));
  EXPECT_EQ(r["W"]["DumpLitter"]["ObstacleOnLeft"].as<double>(), -0.8);
  EXPECT_FALSE(r["W"]["Stop"]["Timer"]);  // zero correlations are left out
  EXPECT_EQ(io::json_escape("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
}

TEST(Dot, DrawsThePaperNotation) {
  auto net = test::load_file("flo_sweep_dump.yaml");
  const std::string d = io::dot_string(*net);
  EXPECT_NE(d.find("\"cm:Follow\" [shape=box, label=\"Follow\"]"), std::string::npos);
  EXPECT_NE(d.find("\"fd:Timer\" [shape=box, style=rounded"), std::string::npos);
  EXPECT_NE(d.find("\"fd:ObstacleOnLeft\" -> \"cm:Follow\" [arrowhead=obox]"), std::string::npos);
  EXPECT_NE(d.find("\"fd:Timer\" -> \"cm:Follow\" [arrowhead=obox, style=dashed, label=\"not\"]"), std::string::npos);
  EXPECT_NE(d.find("\"cm:DumpLitter\" -> \"fd:ObstacleOnLeft\" [style=dashed, label=\"-0.80\"]"), std::string::npos);
  const std::string dd = io::dot_string(*net, io::DotOptions{true});
  EXPECT_NE(dd.find("\"cm:ReverseTurn\" -> \"cm:Follow\" [color=black, label=\"succ ObstacleOnLeft 0.90\"]"),
            std::string::npos);
  EXPECT_NE(dd.find("\"cm:Follow\" -> \"cm:DumpLitter\" [color=red, arrowhead=tee, label=\"confl ObstacleOnLeft 0.80\"]"),
            std::string::npos);
}

}  // namespace
}  // namespace abba
