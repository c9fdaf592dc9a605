#include "robot/robot_model.hpp"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace crawler::robot {
namespace {

const std::string kCrawler = std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf";

// A tiny valid robot; `extra_link`, `joint_attrs` and `tail` vary it per test.
std::string tinyUrdf(const std::string& base_inertial = "<inertial><mass value=\"1\"/>"
                                                        "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
                     const std::string& limit = "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>",
                     const std::string& type = "revolute", const std::string& tail = "",
                     const std::string& arm_geometry = "<box size=\"0.1 0.02 0.02\"/>") {
  return "<robot name=\"tiny\">"
         "<link name=\"base\">" + base_inertial +
         "<collision><geometry><box size=\"0.2 0.1 0.05\"/></geometry></collision></link>"
         "<link name=\"arm\"><inertial><mass value=\"0.1\"/>"
         "<inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
         "<visual><geometry>" + arm_geometry + "</geometry></visual>"
         "<collision><geometry>" + arm_geometry + "</geometry></collision>"
         "<contact><lateral_friction value=\"1.2\"/></contact></link>"
         "<joint name=\"j\" type=\"" + type + "\"><parent link=\"base\"/><child link=\"arm\"/>"
         "<axis xyz=\"0 1 0\"/>" + limit + "</joint>" + tail + "</robot>";
}

std::string errorOf(const std::string& xml) {
  try {
    loadUrdfString(xml, "tiny.urdf");
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, LoadsTheDefaultCrawler) {
  const RobotModel m = loadUrdfFile(kCrawler);
  EXPECT_EQ(m.name(), "crawler");
  ASSERT_EQ(m.links().size(), 4u);
  EXPECT_EQ(m.links()[static_cast<std::size_t>(m.rootLink())].name, "body");
  ASSERT_EQ(m.actionSize(), 2);
  EXPECT_EQ(m.joints()[static_cast<std::size_t>(m.actuatedJoints()[0])].name, "shoulder");
  EXPECT_EQ(m.joints()[static_cast<std::size_t>(m.actuatedJoints()[1])].name, "elbow");
  ASSERT_EQ(m.touchSensors().size(), 1u);
  EXPECT_EQ(m.links()[static_cast<std::size_t>(m.touchSensors()[0].link)].name, "tip");
  EXPECT_EQ(m.observationSize(), 3);
  EXPECT_NEAR(m.totalMass(), 1.2, 1e-12);
  const auto& tip = m.links()[static_cast<std::size_t>(m.linkIndex("tip"))];
  ASSERT_TRUE(tip.lateral_friction.has_value());
  EXPECT_DOUBLE_EQ(*tip.lateral_friction, 1.5);
  EXPECT_DOUBLE_EQ(*m.links()[static_cast<std::size_t>(m.linkIndex("body"))].lateral_friction, 0.1);
  ASSERT_EQ(tip.visuals.size(), 1u);
  EXPECT_EQ(tip.visuals[0].geometry.kind, Geometry::Kind::Sphere);
  EXPECT_NEAR(tip.visuals[0].rgba[0], 0.85, 1e-6);  // material colour resolved by name
  // topological order: parents first
  const auto& topo = m.topologicalLinks();
  for (std::size_t k = 1; k < topo.size(); ++k) {
    const auto& j = m.joints()[static_cast<std::size_t>(m.links()[static_cast<std::size_t>(topo[k])].parent_joint)];
    const auto pos = std::find(topo.begin(), topo.end(), j.parent_link) - topo.begin();
    EXPECT_LT(pos, static_cast<long>(k));
  }
}

TEST(RobotModel, JointDetailsAndOrderComeFromTheFile) {
  const RobotModel m = loadUrdfString(tinyUrdf());
  ASSERT_EQ(m.actionSize(), 1);
  const Joint& j = m.joints()[0];
  EXPECT_EQ(j.type, JointType::Revolute);
  EXPECT_DOUBLE_EQ(j.lower, -1);
  EXPECT_DOUBLE_EQ(j.upper, 1);
  EXPECT_DOUBLE_EQ(j.effort, 2);
  EXPECT_DOUBLE_EQ(j.velocity, 3);
  EXPECT_TRUE(j.axis.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_EQ(m.touchSensors().size(), 0u);
  EXPECT_EQ(m.observationSize(), 1);
}

TEST(RobotModel, ContinuousAndPrismaticJoints) {
  const RobotModel c = loadUrdfString(tinyUrdf(
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
      "<limit effort=\"2\" velocity=\"3\"/>", "continuous"));
  EXPECT_EQ(c.joints()[0].type, JointType::Continuous);
  EXPECT_NEAR(c.joints()[0].upper - c.joints()[0].lower, 2 * M_PI, 1e-12);
  const RobotModel p = loadUrdfString(tinyUrdf(
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
      "<limit lower=\"0\" upper=\"0.1\" effort=\"20\" velocity=\"0.5\"/>", "prismatic"));
  EXPECT_EQ(p.joints()[0].type, JointType::Prismatic);
}

TEST(RobotModel, ReadsGazeboContactSensors) {
  const RobotModel m = loadUrdfString(tinyUrdf(
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
      "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>", "revolute",
      "<gazebo reference=\"arm\"><sensor name=\"touch\" type=\"contact\"/></gazebo>"
      "<gazebo reference=\"base\"><sensor name=\"cam\" type=\"camera\"/></gazebo>"));
  ASSERT_EQ(m.touchSensors().size(), 1u);
  EXPECT_EQ(m.touchSensors()[0].name, "touch");
  EXPECT_EQ(m.observationSize(), 2);
}

struct BadCase {
  const char* name;
  std::string xml;
  const char* expect;  // a fragment of the one-line message
};

class BadUrdf : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadUrdf, GivesOneLineErrorNamingSourceAndProblem) {
  const std::string msg = errorOf(GetParam().xml);
  ASSERT_FALSE(msg.empty()) << "no error for " << GetParam().name;
  EXPECT_EQ(msg.rfind("tiny.urdf: ", 0), 0u) << msg;
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

const std::string kInertial =
    "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadUrdf,
    ::testing::Values(
        BadCase{"malformed", "<robot name=\"x\"><link name=\"a\"></robot>", "malformed XML at line 1"},
        BadCase{"no robot", "<thing/>", "no <robot> element"},
        BadCase{"no inertial", tinyUrdf(""), "link 'base': no <inertial>"},
        BadCase{"zero mass",
                tinyUrdf("<inertial><mass value=\"0\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                "link 'base': mass must be positive"},
        BadCase{"negative mass",
                tinyUrdf("<inertial><mass value=\"-2\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                "mass must be positive"},
        BadCase{"bad inertia",
                tinyUrdf("<inertial><mass value=\"1\"/><inertia ixx=\"0\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                "positive definite"},
        BadCase{"lower > upper",
                tinyUrdf(kInertial, "<limit lower=\"1\" upper=\"-1\" effort=\"2\" velocity=\"3\"/>"),
                "joint 'j': lower limit"},
        BadCase{"no effort", tinyUrdf(kInertial, "<limit lower=\"-1\" upper=\"1\" velocity=\"3\"/>"),
                "joint 'j': <limit> has no effort"},
        BadCase{"unknown joint type", tinyUrdf(kInertial, kLimit, "ball"),
                "unsupported joint type 'ball'"},
        BadCase{"no actuated joint", tinyUrdf(kInertial, kLimit, "fixed"), "no actuated joint"},
        BadCase{"sensor on missing link",
                tinyUrdf(kInertial, kLimit, "revolute",
                         "<gazebo reference=\"hand\"><sensor name=\"t\" type=\"contact\"/></gazebo>"),
                "sensor 't': names link 'hand'"},
        BadCase{"mesh not yet", tinyUrdf(kInertial, kLimit, "revolute", "", "<mesh filename=\"arm.stl\"/>"),
                "mesh geometry"},
        BadCase{"negative box", tinyUrdf(kInertial, kLimit, "revolute", "", "<box size=\"0.1 -1 0.1\"/>"),
                "box size must be positive"},
        BadCase{"missing child link",
                "<robot name=\"x\"><link name=\"a\">" + kInertial + "</link><joint name=\"j\" type=\"revolute\">"
                "<parent link=\"a\"/><child link=\"zz\"/>" + kLimit + "</joint></robot>",
                "tiny.urdf: "},
        BadCase{"loop",
                "<robot name=\"x\"><link name=\"a\">" + kInertial + "</link><link name=\"b\">" + kInertial +
                "</link><joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>" + kLimit +
                "</joint><joint name=\"j2\" type=\"revolute\"><parent link=\"b\"/><child link=\"a\"/>" + kLimit +
                "</joint></robot>",
                "tiny.urdf: "}),
    [](const ::testing::TestParamInfo<BadCase>& p) {
      std::string n = p.param.name;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(RobotModel, MissingFileNamesThePath) {
  try {
    loadUrdfFile("/nonexistent/robot.urdf");
    FAIL();
  } catch (const UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: file: cannot open"), std::string::npos);
  }
}

TEST(RobotModel, HugeFileIsRefusedNotParsed) {
  const std::string path = std::string(CRAWLER_BINARY_DIR) + "/huge_test.urdf";
  {
    std::ofstream out(path);
    out << "<robot name=\"huge\">";
    const std::string pad(1 << 20, ' ');
    for (int i = 0; i < 17; ++i) out << pad;
    out << "</robot>";
  }
  try {
    loadUrdfFile(path);
    FAIL();
  } catch (const UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace crawler::robot
