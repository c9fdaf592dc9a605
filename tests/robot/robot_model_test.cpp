#include "crawler/robot/robot_model.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace crawler::robot {
namespace {

const std::string kCrawler = std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf";

// A tiny valid robot; `extra_link`, `joint_attrs` and `tail` vary it per test.
std::string tinyUrdf(
    const std::string& base_inertial =
        "<inertial><mass value=\"1\"/>"
        "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" "
        "iyz=\"0\"/></inertial>",
    const std::string& limit = "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>",
    const std::string& type = "revolute", const std::string& tail = "",
    const std::string& arm_geometry = "<box size=\"0.1 0.02 0.02\"/>") {
  return "<robot name=\"tiny\">"
         "<link name=\"base\">" +
         base_inertial +
         "<collision><geometry><box size=\"0.2 0.1 0.05\"/></geometry></collision></link>"
         "<link name=\"arm\"><inertial><mass value=\"0.1\"/>"
         "<inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" "
         "iyz=\"0\"/></inertial>"
         "<visual><geometry>" +
         arm_geometry +
         "</geometry></visual>"
         "<collision><geometry>" +
         arm_geometry +
         "</geometry></collision>"
         "<contact><lateral_friction value=\"1.2\"/></contact></link>"
         "<joint name=\"j\" type=\"" +
         type +
         "\"><parent link=\"base\"/><child link=\"arm\"/>"
         "<axis xyz=\"0 1 0\"/>" +
         limit + "</joint>" + tail + "</robot>";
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
    const auto& j = m.joints()[static_cast<std::size_t>(
        m.links()[static_cast<std::size_t>(topo[k])].parent_joint)];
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
  const RobotModel c =
      loadUrdfString(tinyUrdf("<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" "
                              "izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
                              "<limit effort=\"2\" velocity=\"3\"/>", "continuous"));
  EXPECT_EQ(c.joints()[0].type, JointType::Continuous);
  EXPECT_NEAR(c.joints()[0].upper - c.joints()[0].lower, 2 * M_PI, 1e-12);
  const RobotModel p = loadUrdfString(
      tinyUrdf("<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" "
               "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
               "<limit lower=\"0\" upper=\"0.1\" effort=\"20\" velocity=\"0.5\"/>", "prismatic"));
  EXPECT_EQ(p.joints()[0].type, JointType::Prismatic);
}

TEST(RobotModel, ReadsGazeboContactSensors) {
  const RobotModel m = loadUrdfString(
      tinyUrdf("<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" "
               "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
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

TEST_P(BadUrdf, GivesOneLinePerProblemNamingSourceAndProblem) {
  const std::string msg = errorOf(GetParam().xml);
  ASSERT_FALSE(msg.empty()) << "no error for " << GetParam().name;
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << msg;
  std::istringstream lines(msg);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("tiny.urdf: ", 0), 0u) << msg;
}

const std::string kInertial =
    "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" "
    "ixz=\"0\" iyz=\"0\"/></inertial>";
const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>";

INSTANTIATE_TEST_SUITE_P(
    Cases, BadUrdf,
    ::testing::Values(
        BadCase{"malformed", "<robot name=\"x\"><link name=\"a\"></robot>",
                "malformed XML at line 1"},
        BadCase{"no robot", "<thing/>", "no <robot> element"},
        BadCase{"negative mass",
                tinyUrdf("<inertial><mass value=\"-2\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" "
                         "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                "mass must be positive"},
        BadCase{"bad inertia",
                tinyUrdf("<inertial><mass value=\"1\"/><inertia ixx=\"0\" iyy=\"1\" izz=\"1\" "
                         "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                "positive definite"},
        BadCase{
            "lower > upper",
            tinyUrdf(kInertial, "<limit lower=\"1\" upper=\"-1\" effort=\"2\" velocity=\"3\"/>"),
            "joint 'j', line 1: lower limit"},
        BadCase{"zero effort",
                tinyUrdf(kInertial, "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"3\"/>"),
                "joint 'j', line 1: effort must be positive"},
        BadCase{"unknown joint type", tinyUrdf(kInertial, kLimit, "ball"),
                "unsupported joint type 'ball'"},
        BadCase{"no actuated joint", tinyUrdf(kInertial, kLimit, "fixed"), "no actuated joint"},
        BadCase{
            "sensor on missing link",
            tinyUrdf(kInertial, kLimit, "revolute",
                     "<gazebo reference=\"hand\"><sensor name=\"t\" type=\"contact\"/></gazebo>"),
            "sensor 't': names link 'hand'"},
        BadCase{"missing mesh",
                tinyUrdf(kInertial, kLimit, "revolute", "", "<mesh filename=\"arm.stl\"/>"),
                "link 'arm' <visual>, line 1: mesh 'arm.stl' not found; looked in: ./arm.stl"},
        BadCase{
            "mesh uri scheme",
            tinyUrdf(kInertial, kLimit, "revolute", "", "<mesh filename=\"http://x/arm.stl\"/>"),
            "unsupported URI scheme"},
        BadCase{"package uri without path",
                tinyUrdf(kInertial, kLimit, "revolute", "", "<mesh filename=\"package://pkg\"/>"),
                "expected package://NAME/PATH"},
        BadCase{"negative box",
                tinyUrdf(kInertial, kLimit, "revolute", "", "<box size=\"0.1 -1 0.1\"/>"),
                "box size must be positive"},
        BadCase{"missing child link",
                "<robot name=\"x\"><link name=\"a\">" + kInertial +
                    "</link><joint name=\"j\" type=\"revolute\">"
                    "<parent link=\"a\"/><child link=\"zz\"/>" +
                    kLimit + "</joint></robot>",
                "tiny.urdf: "},
        BadCase{"loop",
                "<robot name=\"x\"><link name=\"a\">" + kInertial + "</link><link name=\"b\">" +
                    kInertial +
                    "</link><joint name=\"j1\" type=\"revolute\"><parent link=\"a\"/><child "
                    "link=\"b\"/>" +
                    kLimit +
                    "</joint><joint name=\"j2\" type=\"revolute\"><parent link=\"b\"/><child "
                    "link=\"a\"/>" +
                    kLimit + "</joint></robot>",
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
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: file: cannot open"),
              std::string::npos);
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

// --- the folder of broken files: tests/robot/bad/expected.txt lists each with its fragment ---

struct BadFile {
  std::string file, fragment;
};

std::vector<BadFile> badFiles() {
  std::vector<BadFile> out;
  std::ifstream in(std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/bad/expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    out.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return out;
}

class BadFolder : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadFolder, GivesItsOneLineError) {
  const std::string path = std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/bad/" + GetParam().file;
  LoadOptions no_env;
  no_env.use_environment = false;
  try {
    loadUrdfFile(path, no_env);
    FAIL() << path << " loaded";
  } catch (const UrdfError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(GetParam().fragment), std::string::npos) << msg;
    EXPECT_EQ(e.problems().size(), 1u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadFolder, ::testing::ValuesIn(badFiles()),
                         [](const ::testing::TestParamInfo<BadFile>& p) {
                           std::string n = p.param.file.substr(0, p.param.file.find('.'));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(RobotModel, BadFolderListsEveryCaseTheIssueNames) {
  std::string all;
  for (const auto& b : badFiles()) all += b.file + " ";
  for (const char* f :
       {"malformed", "negative_mass", "nan_mass", "bad_inertia", "lower_above_upper",
        "sensor_missing_link", "unknown_joint_type", "missing_mesh", "kinematic_loop"})
    EXPECT_NE(all.find(std::string(f) + ".urdf"), std::string::npos) << f;
}

// --- meshes ---

const std::string kRobots = std::string(CRAWLER_SOURCE_DIR) + "/robots/";

TEST(RobotModel, LoadsMeshesWithTheirTrianglesScaled) {
  const RobotModel m = loadUrdfFile(kRobots + "crawler_mesh.urdf");
  ASSERT_EQ(m.actionSize(), 2);
  ASSERT_EQ(m.touchSensors().size(), 1u);
  for (const auto& l : m.links()) {
    ASSERT_EQ(l.visuals.size(), 1u) << l.name;
    ASSERT_EQ(l.collisions.size(), 1u) << l.name;
    const Geometry& g = l.collisions[0].geometry;
    ASSERT_EQ(g.kind, Geometry::Kind::Mesh) << l.name;
    ASSERT_TRUE(g.mesh) << l.name;
    EXPECT_FALSE(g.mesh->triangles.empty());
    for (const auto& t : g.mesh->triangles)
      for (int v : t) ASSERT_TRUE(v >= 0 && v < static_cast<int>(g.mesh->vertices.size()));
    // visual and collision of one file and scale share one load
    EXPECT_EQ(l.visuals[0].geometry.mesh.get(), g.mesh.get()) << l.name;
    EXPECT_EQ(g.mesh_file.find("robots/meshes/"),
              g.mesh_file.size() - std::string("robots/meshes/").size() -
                  g.mesh_file.substr(g.mesh_file.rfind('/') + 1).size());
  }
  // forearm.stl is in millimetres, scaled by 0.001: 0.12 m long
  const auto& fore =
      *m.links()[static_cast<std::size_t>(m.linkIndex("forearm"))].collisions[0].geometry.mesh;
  EXPECT_NEAR(fore.max.x() - fore.min.x(), 0.12, 1e-6);
  const auto& body =
      *m.links()[static_cast<std::size_t>(m.linkIndex("body"))].visuals[0].geometry.mesh;
  EXPECT_NEAR(body.min.z(), -0.03, 1e-6);
  EXPECT_NEAR(body.max.x(), 0.14, 1e-6);
}

// Signed volume of a closed mesh: positive when its triangles wind counter-clockwise outside.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles)
    v += m.vertices[static_cast<std::size_t>(t[0])].dot(
             m.vertices[static_cast<std::size_t>(t[1])].cross(
                 m.vertices[static_cast<std::size_t>(t[2])])) /
         6.0;
  return v;
}

std::string meshUrdf(const std::string& filename, const std::string& scale = "1 1 1") {
  return "<robot name=\"m\"><link name=\"base\">" + kInertial +
         "<collision><geometry><box size=\"0.2 0.1 0.05\"/></geometry></collision></link>"
         "<link name=\"arm\">" +
         kInertial + "<visual><geometry><mesh filename=\"" + filename + "\" scale=\"" + scale +
         "\"/></geometry></visual></link>"
         "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
         "<axis xyz=\"0 1 0\"/>" +
         kLimit + "</joint></robot>";
}

const TriangleMesh& armMesh(const RobotModel& m) {
  return *m.links()[1].visuals[0].geometry.mesh;
}

TEST(RobotModel, MeshWindingStaysOutwardUnderAMirroringScale) {
  LoadOptions o;
  o.base_dir = kRobots;
  const RobotModel plain = loadUrdfString(meshUrdf("meshes/tip.obj"), "m.urdf", o);
  const RobotModel mirrored = loadUrdfString(meshUrdf("meshes/tip.obj", "-2 1 1"), "m.urdf", o);
  const double v = signedVolume(armMesh(plain));
  EXPECT_GT(v, 0.0);
  EXPECT_NEAR(v, 4.0 / 3.0 * M_PI * std::pow(0.016, 3), 0.2 * v);  // an icosphere of r 16 mm
  EXPECT_NEAR(signedVolume(armMesh(mirrored)), 2.0 * v, 1e-9);
}

// A throw-away package tree in the build folder: ROOT/crawler_meshes/meshes/tip.obj
std::string makePackageRoot() {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(CRAWLER_BINARY_DIR) / "package_test_root";
  fs::create_directories(root / "crawler_meshes" / "meshes");
  fs::copy_file(kRobots + "meshes/tip.obj", root / "crawler_meshes" / "meshes" / "tip.obj",
                fs::copy_options::overwrite_existing);
  return root.string();
}

TEST(RobotModel, PackageUrisResolveAgainstOptionPaths) {
  const std::string root = makePackageRoot();
  LoadOptions o;
  o.use_environment = false;
  o.package_paths = {"/nonexistent/first", root};
  const RobotModel m =
      loadUrdfString(meshUrdf("package://crawler_meshes/meshes/tip.obj"), "pkg.urdf", o);
  EXPECT_EQ(m.links()[1].visuals[0].geometry.mesh_file, root + "/crawler_meshes/meshes/tip.obj");
  // a search path that is the package folder itself
  o.package_paths = {root + "/crawler_meshes/"};
  EXPECT_NO_THROW(
      loadUrdfString(meshUrdf("package://crawler_meshes/meshes/tip.obj"), "pkg.urdf", o));
}

TEST(RobotModel, PackageUrisResolveAgainstTheEnvironment) {
  const std::string root = makePackageRoot();
  ::setenv("CRAWLER_PACKAGE_PATH", ("/nonexistent/a::" + root).c_str(), 1);
  LoadOptions o;
  EXPECT_EQ(packageSearchPaths(o), (std::vector<std::string>{"/nonexistent/a", root}));
  o.package_paths = {"/first"};
  EXPECT_EQ(packageSearchPaths(o).front(), "/first");
  EXPECT_NO_THROW(
      loadUrdfString(meshUrdf("package://crawler_meshes/meshes/tip.obj"), "pkg.urdf", o));
  o.use_environment = false;
  EXPECT_EQ(packageSearchPaths(o), (std::vector<std::string>{"/first"}));
  ::unsetenv("CRAWLER_PACKAGE_PATH");
}

TEST(RobotModel, UnresolvedPackageUriListsWhereItLooked) {
  LoadOptions o;
  o.use_environment = false;
  o.package_paths = {"/nonexistent/a", "/nonexistent/crawler_meshes"};
  const std::string urdf = meshUrdf("package://crawler_meshes/meshes/gone.stl");
  try {
    loadUrdfString(urdf, "pkg.urdf", o);
    FAIL();
  } catch (const UrdfError& e) {
    const std::string msg = e.what();
    EXPECT_NE(
        msg.find("pkg.urdf: link 'arm' <visual>, line 1: mesh 'package://crawler_meshes/meshes/gone.stl' "
                 "not found; looked in: /nonexistent/a/crawler_meshes/meshes/gone.stl, "
                 "/nonexistent/crawler_meshes/crawler_meshes/meshes/gone.stl, "
                 "/nonexistent/crawler_meshes/meshes/gone.stl"),
        std::string::npos)
        << msg;
  }
  o.package_paths.clear();
  EXPECT_NE(errorOf(urdf).find("no package search paths"), std::string::npos);
}

TEST(RobotModel, FileUrisAndAbsolutePathsAreTakenAsTheyAre) {
  const std::string tip = kRobots + "meshes/tip.obj";
  EXPECT_NO_THROW(loadUrdfString(meshUrdf(tip)));
  EXPECT_NO_THROW(loadUrdfString(meshUrdf("file://" + tip)));
}

TEST(RobotModel, MeshesThatAreNotMeshesAreRefused) {
  LoadOptions o;
  o.base_dir = std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/bad";
  auto error = [&](const std::string& urdf) {
    try {
      loadUrdfString(urdf, "m.urdf", o);
    } catch (const UrdfError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(meshUrdf("corrupt.stl")).find("cannot read"), std::string::npos);
  EXPECT_NE(error(meshUrdf(".")).find("unsupported mesh format"), std::string::npos);
  EXPECT_NE(error(meshUrdf("/dev/null.stl")).find("not found"), std::string::npos);
  std::filesystem::create_directories(std::string(CRAWLER_BINARY_DIR) + "/dir.stl");
  EXPECT_NE(
      error(meshUrdf(std::string(CRAWLER_BINARY_DIR) + "/dir.stl")).find("not a regular file"),
      std::string::npos);
  EXPECT_NE(error(meshUrdf("corrupt.stl", "1 nan 1"))
                .find("scale was specified, but could not be parsed"),
            std::string::npos);
}

TEST(RobotModel, EveryShippedRobotLoads) {
  for (const auto& entry : std::filesystem::directory_iterator(kRobots)) {
    if (entry.path().extension() != ".urdf") continue;
    const RobotModel m = loadUrdfFile(entry.path().string());
    EXPECT_GE(m.actionSize(), 1) << entry.path();
    EXPECT_GE(m.touchSensors().size(), 1u) << entry.path();
    for (const auto& l : m.links()) {
      EXPECT_TRUE(l.lateral_friction.has_value()) << entry.path() << " " << l.name;
      EXPECT_FALSE(l.collisions.empty()) << entry.path() << " " << l.name;
    }
  }
}

TEST(RobotModel, ALongChainLoadsWithoutDeepRecursionAndTooManyLinksAreRefused) {
  auto chain = [](int n) {
    std::ostringstream o;
    o << "<robot name=\"chain\">";
    for (int i = 0; i <= n; ++i)
      o << "<link name=\"l" << i << "\">" << kInertial
        << "<collision><geometry><sphere radius=\"0.01\"/></geometry></collision></link>";
    for (int i = 0; i < n; ++i)
      o << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i
        << "\"/><child link=\"l" << i + 1 << "\"/><origin xyz=\"0.02 0 0\"/><axis xyz=\"0 1 0\"/>"
        << kLimit << "</joint>";
    o << "</robot>";
    return o.str();
  };
  const RobotModel m = loadUrdfString(chain(999));
  EXPECT_EQ(m.actionSize(), 999);
  EXPECT_EQ(m.topologicalLinks().back(), 999);
  EXPECT_NE(errorOf(chain(1000)).find("more than 1000 links"), std::string::npos);
}

}  // namespace
}  // namespace crawler::robot
