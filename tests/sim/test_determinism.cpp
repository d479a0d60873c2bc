// Same scenario and seed: the same state to the bit; another seed: another state. Two
// worlds stepped alternately in one process do not disturb each other.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/world/world.hpp"
#include "tests/sim/room.hpp"

namespace cleaning::sim {
namespace {

// A scripted run of the standard lab: both robots driven through the drive interface,
// tools on, sensors read, camera rendered, for `seconds` of sim time.
struct ScriptedRun {
  World w;
  int flo, joh;
  explicit ScriptedRun(Scenario s) : w(std::move(s)), flo(w.robotIndex("flo")), joh(w.robotIndex("joh")) {
    w.setTool(flo, true);
    w.setTool(joh, true);
  }
  void tick() {  // 10 ms, as the robots' 100 Hz tasks
    const double t = w.time();
    w.setWheelCommand(flo, 5.0 + std::sin(t), 5.0 - std::sin(t));
    w.setWheelCommand(joh, 4.0 + 2.0 * std::cos(0.7 * t), 4.0);
    (void)w.whiskers(flo);
    (void)w.sonar(flo);
    (void)w.sonar(joh);
    for (int i = 0; i < 10; ++i) w.step();
  }
  uint64_t runFor(double seconds) {
    while (w.time() < seconds - 1e-9) tick();
    return w.stateHash();
  }
};

Scenario lab() { return loadScenario(test::scenarioPath("lab.yaml")); }

TEST(Determinism, SameSeedSameStateHash) {
  ScriptedRun a(lab()), b(lab());
  const uint64_t ha = a.runFor(4.0);
  const uint64_t hb = b.runFor(4.0);
  EXPECT_EQ(ha, hb);
  EXPECT_NE(ha, World(lab()).stateHash());  // the run changed the state
}

TEST(Determinism, DifferentSeedDiffers) {
  Scenario s = lab();
  s.seed += 1;
  s.litter.seed += 1;
  ScriptedRun a(lab()), b(s);
  EXPECT_NE(a.runFor(2.0), b.runFor(2.0));
}

TEST(Determinism, OdeRandomStateIsKeptPerWorld) {
  // QuickStep, and only the solver's random generator differs (litter the same).
  Scenario s = lab();
  s.physics.quick_step = true;
  const uint64_t litter_seed = s.litter.seed;
  s.seed += 7;
  s.litter.seed = litter_seed;
  Scenario base = lab();
  base.physics.quick_step = true;
  ScriptedRun a(base), b(s);
  EXPECT_NE(a.runFor(3.0), b.runFor(3.0));
  // Interleaving two worlds gives each the hash it has alone.
  ScriptedRun solo(base);
  const uint64_t alone = solo.runFor(3.0);
  ScriptedRun x(base), y(s);
  while (x.w.time() < 3.0 - 1e-9) {
    x.tick();
    y.tick();
  }
  EXPECT_EQ(x.w.stateHash(), alone);
}

TEST(Determinism, QuickStepSolverIsRepeatableToo) {
  Scenario s = lab();
  s.physics.quick_step = true;
  ScriptedRun a(s), b(s);
  EXPECT_EQ(a.runFor(1.0), b.runFor(1.0));
}

}  // namespace
}  // namespace cleaning::sim
