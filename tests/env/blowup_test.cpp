// Physics blow-up: odd URDFs (tiny masses and inertias, huge efforts and speeds, extreme mass
// ratios) and extreme commands must end the episode with StepEnd::Fault and finite values —
// never a NaN reward or observation, never a crash.
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "crawler/env/crawler_env.hpp"

namespace crawler::env {
namespace {

std::string inertial(double mass, double inertia, const std::string& com = "0 0 0") {
  std::ostringstream o;
  o << "<inertial><origin xyz=\"" << com << "\"/><mass value=\"" << mass << "\"/><inertia ixx=\""
    << inertia << "\" iyy=\"" << inertia << "\" izz=\"" << inertia
    << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  return o.str();
}

// A body and a two-link arm with a touch tip, every number a parameter.
struct Odd {
  double body_mass = 1.0, body_inertia = 0.005;
  double arm_mass = 0.1, arm_inertia = 1e-4;
  double effort = 3.0, velocity = 4.0;
  std::string joint = "revolute";
};

std::string oddUrdf(const Odd& o) {
  std::ostringstream u;
  const std::string limit = "<limit lower=\"-1.5\" upper=\"1.5\" effort=\"" +
                            std::to_string(o.effort) + "\" velocity=\"" +
                            std::to_string(o.velocity) + "\"/>";
  u << "<robot name=\"odd\">"
    << "<link name=\"body\">" << inertial(o.body_mass, o.body_inertia)
    << "<collision><geometry><box size=\"0.3 0.2 0.06\"/></geometry></collision></link>"
    << "<link name=\"upper\">" << inertial(o.arm_mass, o.arm_inertia, "0.07 0 0")
    << "<collision><origin xyz=\"0.07 0 0\"/><geometry><box size=\"0.14 0.03 0.03\"/></geometry>"
       "</collision></link>"
    << "<link name=\"lower\">" << inertial(o.arm_mass, o.arm_inertia, "0.06 0 0")
    << "<collision><origin xyz=\"0.06 0 0\"/><geometry><box size=\"0.12 0.03 0.03\"/></geometry>"
       "</collision></link>"
    << "<link name=\"tip\">" << inertial(o.arm_mass / 5, o.arm_inertia / 10)
    << "<collision><geometry><sphere radius=\"0.015\"/></geometry></collision>"
       "<contact><lateral_friction value=\"1.5\"/></contact></link>"
    << "<joint name=\"a\" type=\"" << o.joint << "\"><parent link=\"body\"/><child link=\"upper\"/>"
    << "<origin xyz=\"0.15 0 0.03\"/><axis xyz=\"0 1 0\"/>" << limit << "</joint>"
    << "<joint name=\"b\" type=\"revolute\"><parent link=\"upper\"/><child link=\"lower\"/>"
    << "<origin xyz=\"0.14 0 0\"/><axis xyz=\"0 1 0\"/>" << limit << "</joint>"
    << "<joint name=\"t\" type=\"fixed\"><parent link=\"lower\"/><child link=\"tip\"/>"
    << "<origin xyz=\"0.12 0 0\"/></joint>"
    << "<gazebo reference=\"tip\"><sensor name=\"touch\" type=\"contact\"/></gazebo></robot>";
  return u.str();
}

struct Outcome {
  bool constructed = false;  // false: the constructor refused the robot with a clean error
  int faults = 0;            // steps that ended with Fault
  int steps = 0;
};

// Bang-bang commands (the extremes of the action box, switched every step) for a few episodes;
// every step's reward and observation must be finite, the observation inside its box, and a
// Fault must stay a Fault until reset.
Outcome hammer(const std::string& urdf, CrawlerEnvConfig config = {}, int episodes = 3,
               int steps = 30) {
  Outcome out;
  std::shared_ptr<const robot::RobotModel> model;
  std::unique_ptr<CrawlerEnv> env;
  model = std::make_shared<const robot::RobotModel>(robot::loadUrdfString(urdf, "odd.urdf"));
  try {
    env = std::make_unique<CrawlerEnv>(model, config);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odd.urdf"), std::string::npos) << e.what();
    std::printf("  refused: %s\n", e.what());
    return out;
  }
  out.constructed = true;
  std::mt19937_64 rng(3);
  for (int e = 0; e < episodes; ++e) {
    const Eigen::VectorXd obs0 = env->reset(static_cast<std::uint64_t>(e));
    EXPECT_TRUE(obs0.allFinite());
    EXPECT_TRUE(env->spaces().observation.contains(obs0));
    bool faulted = false;
    for (int k = 0; k < steps; ++k) {
      Eigen::VectorXd a(model->actionSize());
      for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = (rng() & 1) ? 1.0 : 0.0;
      const StepResult r = env->step(a);
      ++out.steps;
      EXPECT_TRUE(std::isfinite(r.reward)) << "episode " << e << " step " << k;
      EXPECT_TRUE(r.observation.allFinite()) << "episode " << e << " step " << k;
      EXPECT_TRUE(env->spaces().observation.contains(r.observation));
      EXPECT_TRUE(std::isfinite(r.sim_seconds));
      if (faulted) {
        EXPECT_EQ(r.end, StepEnd::Fault) << "a faulted episode stays faulted";
      }
      if (r.end == StepEnd::Fault) {
        faulted = true;
        ++out.faults;
        EXPECT_EQ(r.reward, 0.0) << "a faulted step earns nothing";
      }
    }
  }
  std::printf("  %d steps, %d faulted\n", out.steps, out.faults);
  return out;
}

// Before issue 21 this was a fault (the old rule: base + spin + fastest joint over 50). Faults
// are now judged against the robot: the servo honours the URDF's 1e4 rad/s, the state stays
// finite, so this is fast motion the URDF allows, not a blow-up.
TEST(Blowup, FeatherweightArmWithAHugeServoIsJudgedByItsOwnLimits) {
  Odd o;
  o.arm_mass = 1e-5;
  o.arm_inertia = 1e-11;
  o.effort = 1e4;
  o.velocity = 1e4;
  const Outcome r = hammer(oddUrdf(o));
  if (r.constructed) {
    EXPECT_EQ(r.faults, 0) << "motion within the URDF's own velocity limit is no blow-up";
  }
}

TEST(Blowup, HeavyArmOnAFeatherBody) {
  Odd o;
  o.body_mass = 1e-4;
  o.body_inertia = 1e-9;
  o.arm_mass = 50.0;
  o.arm_inertia = 0.5;
  o.effort = 1e5;
  o.velocity = 1e3;
  hammer(oddUrdf(o));
}

TEST(Blowup, TinyInertiaWithAnOffsetCentreOfMass) {
  Odd o;
  o.arm_mass = 1.0;
  o.arm_inertia = 1e-14;
  o.effort = 500.0;
  o.velocity = 200.0;
  hammer(oddUrdf(o));
}

TEST(Blowup, HugePrismaticForce) {
  Odd o;
  o.joint = "prismatic";
  o.arm_mass = 1e-3;
  o.arm_inertia = 1e-9;
  o.effort = 1e6;
  o.velocity = 1e4;
  hammer(oddUrdf(o));
}

TEST(Blowup, ExtremeServoGainAndCoarseTimeStep) {
  Odd o;
  o.effort = 1e3;
  o.velocity = 1e3;
  CrawlerEnvConfig c;
  c.physics_hz = 30.0;
  c.servo_gain = 1e6;
  c.solver_iterations = 1;
  hammer(oddUrdf(o), c);
}

TEST(Blowup, AnOrdinaryRobotNeverFaults) {
  const Outcome r = hammer(oddUrdf(Odd{}));
  ASSERT_TRUE(r.constructed);
  EXPECT_EQ(r.faults, 0);
}

TEST(Blowup, AFaultIsFlaggedBelowTheSpeedBoundAndResetRecovers) {
  // a fault bound below what an ordinary bang-bang arm reaches: every episode faults, cleanly,
  // and reset() starts a healthy one
  CrawlerEnvConfig c;
  c.fault_speed = 0.5;
  const auto model =
      std::make_shared<const robot::RobotModel>(robot::loadUrdfString(oddUrdf(Odd{}), "odd.urdf"));
  CrawlerEnv env(model, c);
  for (int e = 0; e < 2; ++e) {
    env.reset(0);
    StepResult r;
    int k = 0;
    for (; k < 20 && r.end != StepEnd::Fault; ++k)
      r = env.step(Eigen::VectorXd::Constant(2, k % 2 ? 1.0 : 0.0));
    ASSERT_EQ(r.end, StepEnd::Fault) << "episode " << e;
    EXPECT_EQ(r.reward, 0.0);
    EXPECT_TRUE(r.observation.allFinite());
    const StepResult after = env.step(Eigen::VectorXd::Constant(2, 0.5));
    EXPECT_EQ(after.end, StepEnd::Fault);
    EXPECT_EQ(after.substeps, 0) << "a faulted episode runs no more physics";
  }
}

}  // namespace
}  // namespace crawler::env
