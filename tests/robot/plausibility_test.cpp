// robot/plausibility: what loads but cannot behave (issue 23 finding 11), on small URDFs whose
// right answers are computed by hand, and on every shipped robot (none may warn).
#include "crawler/robot/plausibility.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace crawler::robot {
namespace {

// A fixed base and one arm along +x: a revolute joint about y at the base, the arm's mass `mass`
// at x = 0.5 m (a 1 x 0.1 x 0.1 m box from x = 0 to 1), inertia `i` on each axis.
std::string pendulum(double mass, double effort, double inertia) {
  const std::string m = std::to_string(mass), e = std::to_string(effort), i = std::to_string(inertia);
  return R"(<robot name="pendulum">
  <link name="base"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="arm">
    <inertial><origin xyz="0.5 0 0"/><mass value=")" + m + R"("/>
      <inertia ixx=")" + i + R"(" ixy="0" ixz="0" iyy=")" + i + R"(" iyz="0" izz=")" + i + R"("/></inertial>
    <collision><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort=")" + e + R"(" velocity="1"/></joint>
</robot>)";
}

// trace of a solid 1 x 0.1 x 0.1 m box of mass m: m/6 (1 + 0.01 + 0.01)
double solidTrace(double m) { return m / 6.0 * 1.02; }

std::vector<std::string> warnings(const std::string& xml) {
  return plausibilityWarnings(loadUrdfString(xml, "p.urdf"));
}

bool anyStartsWith(const std::vector<std::string>& w, const std::string& prefix) {
  for (const std::string& s : w)
    if (s.rfind(prefix, 0) == 0) return true;
  return false;
}

TEST(Plausibility, AJointTooWeakToHoldWhatItCarriesIsNamedWithTheTorqueItNeeds) {
  // 1 kg at 0.5 m from a horizontal axis: 1 x 9.81 x 0.5 = 4.905 N m
  const double i = solidTrace(1.0) / 3;
  EXPECT_TRUE(warnings(pendulum(1.0, 4.91, i)).empty());
  const std::vector<std::string> w = warnings(pendulum(1.0, 4.90, i));
  ASSERT_EQ(w.size(), 1u) << ::testing::PrintToString(w);
  EXPECT_EQ(w[0], "joint 'hinge': its effort 4.9 N m cannot hold the 1 kg it carries against "
                  "gravity (up to 4.91 N m): check its <limit effort>");
}

TEST(Plausibility, AnInertiaNoMassInItsShapeCanHaveIsNamedAndSoIsAPointMassOnALargeShape) {
  const double solid = solidTrace(1.0);
  EXPECT_TRUE(warnings(pendulum(1.0, 100, solid / 3)).empty());        // the solid box
  EXPECT_TRUE(warnings(pendulum(1.0, 100, 9.9 * solid / 3)).empty());  // within the bound
  EXPECT_TRUE(anyStartsWith(warnings(pendulum(1.0, 100, 10.1 * solid / 3)),
                            "link 'arm': its inertia (trace "));
  EXPECT_TRUE(warnings(pendulum(1.0, 100, 1.01e-3 * solid / 3)).empty());
  EXPECT_TRUE(anyStartsWith(warnings(pendulum(1.0, 100, 0.99e-3 * solid / 3)),
                            "link 'arm': its inertia (trace "));
}

TEST(Plausibility, ALinkFarHeavierThanTheRestOfTheMovingRobotIsNamed) {
  // robots/crawler.urdf with a 1e9 kg tip (the trial's case): mass, inertia and both joints
  {
    const RobotModel m = loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf");
    ASSERT_TRUE(plausibilityWarnings(m).empty());
  }
  const RobotModel heavy = [] {
    std::string text;
    {
      std::FILE* f = std::fopen((std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf").c_str(), "rb");
      char buf[4096];
      for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
      std::fclose(f);
    }
    const std::string tip = "<mass value=\"0.02\"/>";
    text.replace(text.find(tip), tip.size(), "<mass value=\"1e9\"/>");
    LoadOptions o;
    o.base_dir = std::string(CRAWLER_SOURCE_DIR) + "/robots";
    return loadUrdfString(text, "heavy.urdf", o);
  }();
  const std::vector<std::string> w = plausibilityWarnings(heavy);
  EXPECT_TRUE(anyStartsWith(w, "link 'tip': weighs 1e+09 kg, ")) << ::testing::PrintToString(w);
  EXPECT_TRUE(anyStartsWith(w, "joint 'shoulder': its effort 3 N m cannot hold the 1e+09 kg"));
  EXPECT_TRUE(anyStartsWith(w, "joint 'elbow': its effort 2 N m cannot hold the 1e+09 kg"));
  // a fixed base is not moving robot: a heavy pedestal under a light arm is fine
  EXPECT_TRUE(warnings(pendulum(1.0, 100, solidTrace(1.0) / 3)).empty());
}

TEST(Plausibility, NoShippedRobotWarns) {
  for (const auto& e : std::filesystem::directory_iterator(std::string(CRAWLER_SOURCE_DIR) + "/robots")) {
    if (e.path().extension() != ".urdf") continue;
    const RobotModel m = loadUrdfFile(e.path().string());
    EXPECT_TRUE(plausibilityWarnings(m).empty())
        << e.path() << ": " << ::testing::PrintToString(plausibilityWarnings(m));
  }
}

}  // namespace
}  // namespace crawler::robot
