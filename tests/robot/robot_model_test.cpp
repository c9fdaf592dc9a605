#include "crawler/robot/robot_model.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>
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
        BadCase{"infinite inertia",
                tinyUrdf("<inertial><mass value=\"1\"/><inertia ixx=\"inf\" iyy=\"1\" izz=\"1\" "
                         "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"),
                "inertial has non-finite values"},
        BadCase{"equal limits",
                tinyUrdf(kInertial, "<limit lower=\"0.5\" upper=\"0.5\" effort=\"2\" velocity=\"3\"/>"),
                "joint 'j', line 1: lower limit equals upper limit"},
        BadCase{
            "lower > upper",
            tinyUrdf(kInertial, "<limit lower=\"1\" upper=\"-1\" effort=\"2\" velocity=\"3\"/>"),
            "joint 'j', line 1: lower limit"},
        BadCase{
            "negative effort",
            tinyUrdf(kInertial, "<limit lower=\"-1\" upper=\"1\" effort=\"-2\" velocity=\"3\"/>"),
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
    EXPECT_NE(msg.find("pkg.urdf: link 'arm' <visual>, line 1: mesh "
                       "'package://crawler_meshes/meshes/gone.stl' "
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

// --- robots as people publish them (issue 21) ---

const std::string kBox = "<box size=\"0.1 0.1 0.1\"/>";
std::string inertial(double mass, const std::string& inertia = "0.01 0.02 0.03",
                     const std::string& origin = "") {
  std::istringstream in(inertia);
  std::string ixx, iyy, izz;
  in >> ixx >> iyy >> izz;
  return "<inertial>" + origin + "<mass value=\"" + std::to_string(mass) + "\"/><inertia ixx=\"" +
         ixx + "\" iyy=\"" + iyy + "\" izz=\"" + izz +
         "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
}
std::string link(const std::string& name, const std::string& body = "") {
  return "<link name=\"" + name + "\">" + body + "</link>\n";
}
std::string collision(const std::string& origin = "", const std::string& geometry = kBox) {
  return "<collision>" + origin + "<geometry>" + geometry + "</geometry></collision>";
}
std::string visual(const std::string& origin = "", const std::string& geometry = kBox) {
  return "<visual>" + origin + "<geometry>" + geometry + "</geometry></visual>";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& origin = "",
                  const std::string& extra = "") {
  std::string limit;
  if (type == "revolute" || type == "prismatic")
    limit = "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>";
  else if (type == "continuous")
    limit = "<limit effort=\"2\" velocity=\"3\"/>";
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + origin + "<axis xyz=\"0 1 0\"/>" + limit + extra +
         "</joint>\n";
}
std::string robot(const std::string& body) {
  return "<robot name=\"r\">\n" + body + "</robot>";
}
std::string origin(const std::string& xyz, const std::string& rpy = "0 0 0") {
  return "<origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>";
}
bool hasNote(const RobotModel& m, const std::string& fragment) {
  for (const auto& n : m.notes())
    if (n.find(fragment) != std::string::npos) return true;
  return false;
}
std::string allNotes(const RobotModel& m) {
  std::string out;
  for (const auto& n : m.notes()) out += n + "\n";
  return out;
}
std::vector<std::string> problemsOf(const std::string& xml, const LoadOptions& o = {}) {
  try {
    loadUrdfString(xml, "r.urdf", o);
  } catch (const UrdfError& e) {
    return e.problems();
  }
  return {};
}

TEST(PublishedRobots, AMasslessFrameOnAFixedJointMergesIntoItsParent) {
  const RobotModel m = loadUrdfString(robot(
      link("base", inertial(1.0) + collision()) +
      link("imu_link", visual(origin("0 0 0.1")) + collision(origin("0 0 0.1"))) +
      link("arm", inertial(0.1) + collision()) +
      joint("imu_joint", "fixed", "base", "imu_link", origin("0.1 0 0", "0 0 1.5707963267948966")) +
      joint("j", "revolute", "imu_link", "arm", origin("0 0.2 0"))));
  ASSERT_EQ(m.links().size(), 2u);
  ASSERT_EQ(m.joints().size(), 1u);
  EXPECT_EQ(m.links()[0].name, "base");
  EXPECT_NEAR(m.totalMass(), 1.1, 1e-12);
  const Joint& j = m.joints()[0];
  EXPECT_EQ(j.parent_link, 0);
  EXPECT_EQ(j.child_link, 1);
  EXPECT_TRUE(j.origin.translation().isApprox(Eigen::Vector3d(-0.1, 0, 0), 1e-12))
      << j.origin.translation().transpose();
  EXPECT_TRUE(j.origin.linear().isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  const Link& base = m.links()[0];
  ASSERT_EQ(base.visuals.size(), 1u);
  ASSERT_EQ(base.collisions.size(), 2u);
  EXPECT_TRUE(base.visuals[0].origin.translation().isApprox(Eigen::Vector3d(0.1, 0, 0.1), 1e-12));
  EXPECT_TRUE(
      base.collisions[1].origin.translation().isApprox(Eigen::Vector3d(0.1, 0, 0.1), 1e-12));
  EXPECT_EQ(base.child_joints, std::vector<int>{0});
  // frames: every URDF link, in file order
  ASSERT_EQ(m.frames().size(), 3u);
  EXPECT_EQ(m.frames()[1].name, "imu_link");
  const Frame* imu = m.frame("imu_link");
  ASSERT_NE(imu, nullptr);
  EXPECT_EQ(imu->link, 0);
  EXPECT_TRUE(imu->offset.translation().isApprox(Eigen::Vector3d(0.1, 0, 0), 1e-12));
  EXPECT_EQ(m.frame("arm")->link, 1);
  EXPECT_TRUE(m.frame("arm")->offset.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(m.frame("nowhere"), nullptr);
  EXPECT_TRUE(
      hasNote(m, "link 'imu_link': no <inertial>, on fixed joint 'imu_joint': merged into 'base'"))
      << allNotes(m);
  EXPECT_FALSE(m.fixedBase());
}

TEST(PublishedRobots, AMasslessRootTakesInTheMassiveLinksFixedToIt) {
  // base_footprint (no inertial) carries two massive links on fixed joints: their inertials
  // combine. a: 1 kg at (0.1, 0, 0), b: 3 kg at (-0.1, 0, 0) turned 90 degrees about z.
  const RobotModel m = loadUrdfString(robot(
      link("base_footprint") + link("a", inertial(1.0) + collision()) +
      link("b", inertial(3.0) + collision()) + link("leg", inertial(0.1) + collision()) +
      joint("fa", "fixed", "base_footprint", "a", origin("0.1 0 0")) +
      joint("fb", "fixed", "base_footprint", "b", origin("-0.1 0 0", "0 0 1.5707963267948966")) +
      joint("knee", "revolute", "a", "leg", origin("0 0 -0.1"))));
  ASSERT_EQ(m.links().size(), 2u);
  EXPECT_FALSE(m.fixedBase());
  const Link& root = m.links()[static_cast<std::size_t>(m.rootLink())];
  EXPECT_EQ(root.name, "base_footprint");
  EXPECT_NEAR(root.inertial.mass, 4.0, 1e-12);
  // COM: (1 * 0.1 + 3 * -0.1) / 4 = -0.05
  EXPECT_TRUE(root.inertial.origin.translation().isApprox(Eigen::Vector3d(-0.05, 0, 0), 1e-12));
  // about the COM in the root's axes: a adds diag(.01 .02 .03) + 1 * 0.15^2 (y, z);
  // b rotated is diag(.02 .01 .03), plus 3 * 0.05^2 (y, z)
  Eigen::Matrix3d expected = Eigen::Vector3d(0.03, 0.06, 0.09).asDiagonal();
  const Eigen::Matrix3d got = root.inertial.origin.linear() * root.inertial.inertia *
                              root.inertial.origin.linear().transpose();
  EXPECT_TRUE(got.isApprox(expected, 1e-9)) << got;
  EXPECT_EQ(root.collisions.size(), 2u);
  const Joint& knee = m.joints()[0];
  EXPECT_EQ(knee.name, "knee");
  EXPECT_TRUE(knee.origin.translation().isApprox(Eigen::Vector3d(0.1, 0, -0.1), 1e-12));
  EXPECT_EQ(m.frame("b")->link, m.rootLink());
  EXPECT_TRUE(hasNote(m, "link 'a': on fixed joint 'fa' under massless 'base_footprint'"))
      << allNotes(m);
}

TEST(PublishedRobots, ARosBaseFootprintTakesOverTheBaseLinkExactly) {
  const RobotModel m = loadUrdfString(
      robot(link("base_footprint") +
            link("base_link",
                 inertial(2.0, "0.01 0.02 0.03", origin("0 0 0.05", "0.1 0 0")) + collision()) +
            link("wheel", inertial(0.1) + collision()) +
            joint("base_joint", "fixed", "base_footprint", "base_link", origin("0 0 0.2")) +
            joint("wheel_joint", "continuous", "base_link", "wheel")));
  ASSERT_EQ(m.links().size(), 2u);
  const Inertial& in = m.links()[0].inertial;
  EXPECT_DOUBLE_EQ(in.mass, 2.0);
  EXPECT_TRUE(in.origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.25), 1e-12));
  EXPECT_TRUE(in.inertia.isApprox(Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(
      m.links()[0].collisions[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.2), 1e-12));
  EXPECT_TRUE(m.joints()[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.2), 1e-12));
}

TEST(PublishedRobots, AChainOfDummyFramesMergesToAFixedPoint) {
  const RobotModel m =
      loadUrdfString(robot(link("base", inertial(1.0) + collision()) + link("d1") +
                           link("d2", "<inertial><mass value=\"0\"/></inertial>") +
                           link("tool", collision("", "<sphere radius=\"0.01\"/>")) +
                           link("arm", inertial(0.1) + collision()) +
                           joint("f1", "fixed", "base", "d1", origin("0.1 0 0")) +
                           joint("f2", "fixed", "d1", "d2", origin("0 0.1 0")) +
                           joint("f3", "fixed", "d2", "tool", origin("0 0 0.1")) +
                           joint("j", "revolute", "tool", "arm")));
  ASSERT_EQ(m.links().size(), 2u);
  ASSERT_EQ(m.joints().size(), 1u);
  EXPECT_TRUE(m.joints()[0].origin.translation().isApprox(Eigen::Vector3d(0.1, 0.1, 0.1), 1e-12));
  ASSERT_EQ(m.links()[0].collisions.size(), 2u);
  EXPECT_EQ(m.links()[0].collisions[1].geometry.kind, Geometry::Kind::Sphere);
  EXPECT_TRUE(m.links()[0].collisions[1].origin.translation().isApprox(
      Eigen::Vector3d(0.1, 0.1, 0.1), 1e-12));
  EXPECT_TRUE(m.frame("d2")->offset.translation().isApprox(Eigen::Vector3d(0.1, 0.1, 0), 1e-12));
  EXPECT_EQ(m.frame("tool")->link, 0);
  EXPECT_TRUE(hasNote(m, "link 'd2': mass 0, on fixed joint 'f2': merged into 'base'"))
      << allNotes(m);
  EXPECT_EQ(m.notes().size(), 3u) << allNotes(m);
}

TEST(PublishedRobots, AWorldRootIsAFixedBaseAndKeepsTheRobotsBase) {
  const std::string urdf =
      robot(link("world") + link("base", inertial(1.0) + collision()) +
            link("arm", inertial(0.1) + collision()) + joint("anchor", "fixed", "world", "base") +
            joint("j", "revolute", "base", "arm"));
  const RobotModel m = loadUrdfString(urdf);
  EXPECT_TRUE(m.fixedBase());
  ASSERT_EQ(m.links().size(), 3u);
  EXPECT_EQ(m.links()[static_cast<std::size_t>(m.rootLink())].name, "world");
  EXPECT_EQ(m.links()[0].inertial.mass, 0.0);
  EXPECT_TRUE(m.links()[0].inertial.inertia.isZero());
  EXPECT_DOUBLE_EQ(m.links()[1].inertial.mass, 1.0);
  EXPECT_TRUE(hasNote(m, "robot: root link 'world': fixed to the world")) << allNotes(m);
  // the option overrides: a floating `world` takes in the base fixed to it
  LoadOptions floating;
  floating.fixed_base = false;
  const RobotModel f = loadUrdfString(urdf, "r.urdf", floating);
  EXPECT_FALSE(f.fixedBase());
  EXPECT_EQ(f.links().size(), 2u);
  EXPECT_DOUBLE_EQ(f.links()[0].inertial.mass, 1.0);
  EXPECT_TRUE(hasNote(f, "floating by LoadOptions::fixed_base")) << allNotes(f);
}

const std::string kGood = std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/good/";

TEST(PublishedRobots, AMassZeroRootIsAFixedBaseUnlessTheOptionSaysOtherwise) {
  const RobotModel m = loadUrdfFile(kGood + "zero_mass.urdf");
  EXPECT_TRUE(m.fixedBase());
  EXPECT_EQ(m.links()[0].inertial.mass, 0.0);
  EXPECT_TRUE(m.links()[0].inertial.inertia.isZero());
  LoadOptions floating;
  floating.fixed_base = false;
  const RobotModel f = loadUrdfFile(kGood + "zero_mass.urdf", floating);
  EXPECT_FALSE(f.fixedBase());
  EXPECT_DOUBLE_EQ(f.links()[0].inertial.mass, 1e-3);
  EXPECT_TRUE(f.links()[0].inertial.inertia.isApprox(1e-6 * Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(hasNote(f, "link 'base': mass 0, a floating root: given mass 0.001 kg"))
      << allNotes(f);
  // and fixes a robot the file leaves floating, its masses untouched
  LoadOptions fixed;
  fixed.fixed_base = true;
  const RobotModel c = loadUrdfFile(kCrawler, fixed);
  EXPECT_TRUE(c.fixedBase());
  EXPECT_NEAR(c.totalMass(), 1.2, 1e-12);
  EXPECT_TRUE(hasNote(c, "fixed to the world by LoadOptions::fixed_base")) << allNotes(c);
}

TEST(PublishedRobots, AMasslessLinkOnAMovingJointGetsATinyMass) {
  const RobotModel m =
      loadUrdfString(robot(link("base", inertial(1.0) + collision()) + link("arm", collision()) +
                           joint("j", "revolute", "base", "arm")));
  EXPECT_DOUBLE_EQ(m.links()[1].inertial.mass, 1e-3);
  EXPECT_TRUE(hasNote(m, "link 'arm': no <inertial>, on moving joint 'j': given mass 0.001 kg"))
      << allNotes(m);
}

TEST(PublishedRobots, FilesThatLoadSinceIssue21GiveTheirNotes) {
  std::ifstream in(kGood + "expected.txt");
  int cases = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    LoadOptions no_env;
    no_env.use_environment = false;
    const RobotModel m = loadUrdfFile(kGood + line.substr(0, tab), no_env);
    EXPECT_TRUE(hasNote(m, line.substr(tab + 1))) << line << "\n" << allNotes(m);
    ++cases;
  }
  EXPECT_EQ(cases, 6);
}

// --- inertias that are not positive definite (zeros, 1e-6 placeholders, CAD slips): point
// masses. Reference values by hand: for two point-like bodies a distance d apart, the
// parallel-axis theorem adds the reduced mass m1 m2 / (m1 + m2) times d^2 about the common COM.

TEST(PointMasses, OnAFixedJointTheyMergeIntoTheParentByTheParallelAxisTheorem) {
  // base: 1 kg, inertia diag(0.01, 0.02, 0.03) at its origin; a 0.5 kg sensor with a zero
  // inertia fixed 0.2 m along x
  const RobotModel m = loadUrdfString(robot(
      link("base", inertial(1.0) + collision()) + link("sensor", inertial(0.5, "0 0 0")) +
      link("arm", inertial(0.1) + collision()) +
      joint("s", "fixed", "base", "sensor", origin("0.2 0 0")) +
      joint("j", "revolute", "base", "arm")));
  ASSERT_EQ(m.links().size(), 2u) << allNotes(m);
  const Inertial& in = m.links()[0].inertial;
  EXPECT_DOUBLE_EQ(in.mass, 1.5);
  EXPECT_NEAR(in.origin.translation().x(), 0.5 * 0.2 / 1.5, 1e-15);
  const double reduced = 1.0 * 0.5 / 1.5 * 0.2 * 0.2;  // 0.013333 kg m^2
  const Eigen::Matrix3d world = in.origin.linear() * in.inertia * in.origin.linear().transpose();
  EXPECT_NEAR(world(0, 0), 0.01, 1e-15);
  EXPECT_NEAR(world(1, 1), 0.02 + reduced, 1e-15);
  EXPECT_NEAR(world(2, 2), 0.03 + reduced, 1e-15);
  EXPECT_NEAR(world(0, 1), 0.0, 1e-15);
  EXPECT_TRUE(hasNote(m, "link 'sensor': inertia not positive definite (least principal moment 0 "
                         "kg m^2), on fixed joint 's': merged into 'base' as a point mass of 0.5 kg"))
      << allNotes(m);
  ASSERT_NE(m.frame("sensor"), nullptr);  // still a frame (touch and reach links)
  EXPECT_NEAR(m.frame("sensor")->offset.translation().x(), 0.2, 1e-15);
}

TEST(PointMasses, AStaticBaseTakesNoMassFromThem) {
  // a mass-0 root (a static base) with a zero-inertia link fixed to it: the link stays a link
  // of its own (given its bounding box's inertia), the base keeps mass 0
  const RobotModel m = loadUrdfString(robot(
      link("world_base", "<inertial><mass value=\"0\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\" "
                         "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
      link("pedestal", inertial(3.0, "0 0 0") + collision()) +
      link("arm", inertial(0.1) + collision()) + joint("f", "fixed", "world_base", "pedestal") +
      joint("j", "revolute", "pedestal", "arm")));
  ASSERT_TRUE(m.fixedBase());
  ASSERT_EQ(m.links().size(), 3u) << allNotes(m);
  EXPECT_EQ(m.links()[0].inertial.mass, 0.0);
  EXPECT_DOUBLE_EQ(m.links()[1].inertial.mass, 3.0);
  EXPECT_GT(m.links()[1].inertial.inertia.diagonal().minCoeff(), 0.0);
  EXPECT_TRUE(hasNote(m, "link 'pedestal': inertia not positive definite (least principal moment "
                         "0 kg m^2), on fixed joint 'f': given the inertia of the solid box"))
      << allNotes(m);
}

TEST(PointMasses, APlaceholderRootTakesInTheTrunkFixedToIt) {
  // KDL's workaround as published (a1, go1, hyq, anymal): a 1e-6 kg root whose inertia is 1e-6
  // in every entry (rank one), fixed to the real trunk
  const std::string placeholder =
      "<inertial><mass value=\"1e-06\"/><inertia ixx=\"1e-06\" ixy=\"1e-06\" ixz=\"1e-06\" "
      "iyy=\"1e-06\" iyz=\"1e-06\" izz=\"1e-06\"/></inertial>";
  const RobotModel m = loadUrdfString(robot(
      link("base", placeholder) + link("trunk", inertial(2.0) + collision()) +
      link("leg", inertial(0.1) + collision()) + joint("f", "fixed", "base", "trunk") +
      joint("j", "revolute", "trunk", "leg")));
  ASSERT_EQ(m.links().size(), 2u) << allNotes(m);
  const Inertial& in = m.links()[0].inertial;
  EXPECT_NEAR(in.mass, 2.0 + 1e-6, 1e-15);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(in.inertia);
  EXPECT_NEAR(eig.eigenvalues()(0), 0.01, 1e-12);  // the trunk's, the placeholder's dropped
  EXPECT_NEAR(eig.eigenvalues()(2), 0.03, 1e-12);
  EXPECT_TRUE(hasNote(m, "link 'trunk': on fixed joint 'f' under point-mass 'base' (inertia not "
                         "positive definite"))
      << allNotes(m);
  EXPECT_FALSE(m.fixedBase());
}

TEST(PointMasses, OnAMovingJointTheyGetTheInertiaOfTheirBoundingBox) {
  // a 1.2 kg arm with a zero inertia and a 0.1 x 0.2 x 0.3 m box: m/12 (b^2 + c^2) per axis
  const std::string box = "<box size=\"0.1 0.2 0.3\"/>";
  const RobotModel m = loadUrdfString(robot(
      link("base", inertial(1.0) + collision()) +
      link("arm", inertial(1.2, "0 0 0") + collision(origin("0 0 0.5"), box)) +
      joint("j", "revolute", "base", "arm")));
  const Inertial& in = m.links()[1].inertial;
  EXPECT_DOUBLE_EQ(in.mass, 1.2);
  EXPECT_NEAR(in.inertia(0, 0), 0.1 * (0.04 + 0.09), 1e-15);
  EXPECT_NEAR(in.inertia(1, 1), 0.1 * (0.01 + 0.09), 1e-15);
  EXPECT_NEAR(in.inertia(2, 2), 0.1 * (0.01 + 0.04), 1e-15);
  EXPECT_TRUE(hasNote(m, "link 'arm': inertia not positive definite (least principal moment 0 "
                         "kg m^2), on moving joint 'j': given the inertia of the solid box bounding "
                         "its collision shapes (0.1 x 0.2 x 0.3 m) at its mass 1.2 kg"))
      << allNotes(m);
  // indefinite (a negative principal moment) and without any shape: a 1 cm sphere's
  const RobotModel n = loadUrdfString(robot(
      link("base", inertial(1.0) + collision()) +
      link("arm", "<inertial><mass value=\"2\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.01\" "
                  "ixy=\"0\" ixz=\"0.2\" iyz=\"0\"/></inertial>") +
      joint("j", "revolute", "base", "arm")));
  EXPECT_NEAR(n.links()[1].inertial.inertia(1, 1), 0.4 * 2.0 * 0.01 * 0.01, 1e-15);
  EXPECT_TRUE(hasNote(n, "given the inertia of a solid sphere of 0.01 m radius at its mass 2 kg"))
      << allNotes(n);
}

TEST(PointMasses, EveryLinkOfARobotOfThemEndsPositiveDefinite) {
  // every rule at once: a placeholder root, a zero-inertia foot on a fixed joint (with the
  // touch sensor), a zero-inertia moving link (tests/env: it steps without a fault)
  const RobotModel m = loadUrdfFile(kGood + "point_masses.urdf");
  EXPECT_EQ(m.links().size(), 2u) << allNotes(m);  // base (with the trunk), leg (with the foot)
  for (const Link& l : m.links()) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(l.inertial.inertia);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << l.name;
  }
}

TEST(PublishedRobots, PackageUrisWithAnEmptyNameReadAsTheNameAfterTheSlashes) {
  const std::string root = makePackageRoot();
  LoadOptions o;
  o.use_environment = false;
  o.package_paths = {root};
  const RobotModel m =
      loadUrdfString(meshUrdf("package:///crawler_meshes/meshes/tip.obj"), "pkg.urdf", o);
  EXPECT_EQ(m.links()[1].visuals[0].geometry.mesh_file, root + "/crawler_meshes/meshes/tip.obj");
  EXPECT_TRUE(hasNote(m, "robot: mesh URIs written package:///NAME/PATH (first: "
                         "'package:///crawler_meshes/meshes/tip.obj') read as package://NAME/PATH"))
      << allNotes(m);
}

TEST(PublishedRobots, ARevoluteJointWithoutARangeIsContinuousAndAWheelIsAVelocityServo) {
  const RobotModel m =
      loadUrdfString(tinyUrdf(kInertial, "<limit effort=\"2\" velocity=\"3\"/>", "revolute"));
  const Joint& j = m.joints()[0];
  EXPECT_EQ(j.type, JointType::Continuous);
  EXPECT_EQ(j.drive, Joint::Drive::Position) << "a box link is a leg, not a wheel";
  EXPECT_TRUE(hasNote(m, "is not round about its axis: a position servo")) << allNotes(m);
  EXPECT_DOUBLE_EQ(j.lower, -M_PI);
  EXPECT_DOUBLE_EQ(j.upper, M_PI);
  EXPECT_DOUBLE_EQ(j.effort, 2.0);
  EXPECT_TRUE(hasNote(m, "joint 'j': revolute without lower/upper: continuous")) << allNotes(m);
  // a wheel: a sphere on the axis, or a cylinder along it (the joint axis is y), is a velocity
  // servo; a cylinder across the axis, or off it, is not
  const std::string lim = "<limit effort=\"2\" velocity=\"3\"/>";
  auto drive = [&](const std::string& geometry) {
    return loadUrdfString(tinyUrdf(kInertial, lim, "continuous", "", geometry)).joints()[0].drive;
  };
  EXPECT_EQ(drive("<sphere radius=\"0.05\"/>"), Joint::Drive::Velocity);
  auto cylinder = [&](const std::string& origin) {
    const std::string u = tinyUrdf(kInertial, lim, "continuous", "", "<cylinder radius=\"0.05\" length=\"0.02\"/>");
    std::string with = u;
    const std::string at = "<collision><geometry><cylinder";
    with.replace(with.find(at), at.size(), "<collision>" + origin + "<geometry><cylinder");
    return loadUrdfString(with).joints()[0].drive;
  };
  EXPECT_EQ(cylinder("<origin rpy=\"1.5708 0 0\"/>"), Joint::Drive::Velocity) << "along y";
  EXPECT_EQ(cylinder(""), Joint::Drive::Position) << "along z, across the axis";
  EXPECT_EQ(cylinder("<origin rpy=\"1.5708 0 0\" xyz=\"0.1 0 0\"/>"), Joint::Drive::Position)
      << "along y but off the axis";
  EXPECT_EQ(loadUrdfString(tinyUrdf()).joints()[0].drive, Joint::Drive::Position);
}

TEST(PublishedRobots, MissingEffortAndVelocityTakeTheDefaults) {
  const RobotModel m = loadUrdfString(tinyUrdf(kInertial, "<limit lower=\"-1\" upper=\"1\"/>"));
  const Joint& j = m.joints()[0];
  EXPECT_EQ(j.type, JointType::Revolute);
  EXPECT_DOUBLE_EQ(j.effort, kDefaultEffort);
  EXPECT_DOUBLE_EQ(j.velocity, kDefaultVelocity);
  EXPECT_DOUBLE_EQ(j.upper, 1.0);
  EXPECT_TRUE(hasNote(
      m,
      "joint 'j': <limit> has no effort and velocity (servo; 0 counts as none): effort 10 N m and "
      "velocity 5 rad/s by default"))
      << allNotes(m);
  // no <limit> at all (urdfdom refuses that): defaults, and no range, so continuous
  const RobotModel n = loadUrdfString(tinyUrdf(kInertial, "", "revolute"));
  EXPECT_EQ(n.joints()[0].type, JointType::Continuous);
  EXPECT_DOUBLE_EQ(n.joints()[0].effort, kDefaultEffort);
  EXPECT_EQ(n.notes().size(), 3u) << allNotes(n);  // defaults, continuous, its drive
  const RobotModel p = loadUrdfString(
      tinyUrdf(kInertial, "<limit lower=\"0\" upper=\"0.1\" effort=\"20\"/>", "prismatic"));
  EXPECT_DOUBLE_EQ(p.joints()[0].velocity, kDefaultVelocity);
  EXPECT_TRUE(hasNote(p, "velocity 5 m/s by default")) << allNotes(p);
  // explicit non-positive values and a prismatic joint without a range stay errors
  EXPECT_NE(errorOf(tinyUrdf(kInertial, "<limit lower=\"-1\" upper=\"1\" effort=\"-1\"/>"))
                .find("joint 'j', line 1: effort must be positive, got '-1'"),
            std::string::npos);
  EXPECT_NE(errorOf(tinyUrdf(kInertial, "", "prismatic")).find("prismatic joint needs a range"),
            std::string::npos);
}

TEST(PublishedRobots, MimicJointsFollowTheirRootLeaderAndTakeNoAction) {
  const std::string body =
      link("base", inertial(1.0) + collision()) + link("a", inertial(0.1) + collision()) +
      link("b", inertial(0.1) + collision()) + link("c", inertial(0.1) + collision()) +
      joint("j1", "revolute", "base", "a") +
      joint("j2", "revolute", "base", "b", "",
            "<mimic joint=\"j1\" multiplier=\"2\" offset=\"0.1\"/>") +
      joint("j3", "revolute", "base", "c", "",
            "<mimic joint=\"j2\" multiplier=\"3\" offset=\"0.5\"/>");
  const RobotModel m = loadUrdfString(robot(body));
  EXPECT_EQ(m.actuatedJoints(), std::vector<int>{0});
  EXPECT_EQ(m.actionSize(), 1);
  EXPECT_EQ(m.mimicJoints(), (std::vector<int>{1, 2}));
  ASSERT_TRUE(m.joints()[1].mimic.has_value());
  EXPECT_EQ(m.joints()[1].mimic->leader, 0);
  EXPECT_DOUBLE_EQ(m.joints()[1].mimic->multiplier, 2.0);
  EXPECT_DOUBLE_EQ(m.joints()[1].mimic->offset, 0.1);
  // q3 = 3 q2 + 0.5 = 3 (2 q1 + 0.1) + 0.5
  ASSERT_TRUE(m.joints()[2].mimic.has_value());
  EXPECT_EQ(m.joints()[2].mimic->leader, 0);
  EXPECT_DOUBLE_EQ(m.joints()[2].mimic->multiplier, 6.0);
  EXPECT_NEAR(m.joints()[2].mimic->offset, 0.8, 1e-12);
  EXPECT_FALSE(m.joints()[0].mimic.has_value());
  // defaults: multiplier 1, offset 0
  const RobotModel d =
      loadUrdfString(robot(link("base", inertial(1.0)) + link("a", inertial(0.1)) +
                           link("b", inertial(0.1)) + joint("j1", "revolute", "base", "a") +
                           joint("j2", "revolute", "base", "b", "", "<mimic joint=\"j1\"/>")));
  EXPECT_DOUBLE_EQ(d.joints()[1].mimic->multiplier, 1.0);
  EXPECT_DOUBLE_EQ(d.joints()[1].mimic->offset, 0.0);
  // a missing or fixed leader is a problem; every joint a mimic leaves nothing to actuate
  const auto bad =
      problemsOf(robot(link("base", inertial(1.0)) + link("a", inertial(0.1)) +
                       link("b", inertial(0.1)) + joint("f", "fixed", "base", "a") +
                       joint("j2", "revolute", "base", "b", "", "<mimic joint=\"f\"/>")));
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_NE(bad[0].find("joint 'j2', line 6: <mimic> names fixed joint 'f'"), std::string::npos)
      << bad[0];
  const auto missing =
      problemsOf(robot(link("base", inertial(1.0)) + link("a", inertial(0.1)) +
                       joint("j", "revolute", "base", "a", "", "<mimic joint=\"ghost\"/>")));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_NE(missing[0].find("<mimic> names joint 'ghost', which does not exist"),
            std::string::npos);
}

// A unit cube [0, 1]^3 as COLLADA text, in centimetres, Z up.
std::string colladaCube(const std::string& up = "Z_UP") {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>)" +
         up + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube"><mesh>
      <source id="cube-pos">
        <float_array id="cube-pos-array" count="24">0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1</float_array>
        <technique_common><accessor source="#cube-pos-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
      <triangles count="12">
        <input semantic="VERTEX" source="#cube-vtx" offset="0"/>
        <p>0 2 1 0 3 2 4 5 6 4 6 7 0 1 5 0 5 4 1 2 6 1 6 5 2 3 7 2 7 6 3 0 4 3 4 7</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="cube-node" name="cube">
      <instance_geometry url="#cube"/>
    </node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

TEST(PublishedRobots, ColladaMeshesKeepTheirUnitAndUpAxisThroughPackagePaths) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(CRAWLER_BINARY_DIR) / "collada_test_root";
  fs::create_directories(root / "cube_description" / "meshes");
  {
    std::ofstream out(root / "cube_description" / "meshes" / "cube.dae");
    out << colladaCube();
  }
  LoadOptions o;
  o.use_environment = false;
  o.package_paths = {root.string()};
  const RobotModel m =
      loadUrdfString(meshUrdf("package://cube_description/meshes/cube.dae"), "dae.urdf", o);
  const Geometry& g = m.links()[1].visuals[0].geometry;
  EXPECT_EQ(g.mesh_file, (root / "cube_description" / "meshes" / "cube.dae").string());
  const TriangleMesh& cube = *g.mesh;
  EXPECT_EQ(cube.triangles.size(), 12u);
  // centimetres applied, Z up kept (assimp's own Y-up rotation would put z in [-0.01, 0])
  EXPECT_TRUE(cube.min.isZero(1e-9)) << cube.min.transpose();
  EXPECT_TRUE(cube.max.isApprox(Eigen::Vector3d::Constant(0.01), 1e-6)) << cube.max.transpose();
  EXPECT_GT(signedVolume(cube), 0.0);
  EXPECT_NEAR(signedVolume(cube), 1e-6, 1e-11);
}

TEST(PublishedRobots, TouchLinksAddSensorsOnTheLinksTheirFramesLiveIn) {
  const std::string urdf =
      robot(link("base", inertial(1.0) + collision()) + link("foot_frame") +
            link("arm", inertial(0.1) + collision()) + link("bare", inertial(0.1)) +
            joint("ff", "fixed", "arm", "foot_frame", origin("0.1 0 0")) +
            joint("j", "revolute", "base", "arm") + joint("k", "revolute", "base", "bare") +
            "<gazebo reference=\"arm\"><sensor name=\"arm_touch\" type=\"contact\"/></gazebo>");
  LoadOptions o;
  o.touch_links = {"base", "foot_frame", "arm"};
  const RobotModel m = loadUrdfString(urdf, "r.urdf", o);
  // the file's sensor on arm stays; foot_frame and arm name that link again: not added twice
  ASSERT_EQ(m.touchSensors().size(), 2u);
  EXPECT_EQ(m.touchSensors()[0].name, "arm_touch");
  EXPECT_EQ(m.touchSensors()[1].name, "base");
  EXPECT_EQ(m.touchSensors()[1].link, m.linkIndex("base"));
  EXPECT_EQ(m.observationSize(), 2 + 2);
  o.touch_links = {"foot_frame"};
  const RobotModel f = loadUrdfString(
      robot(link("base", inertial(1.0) + collision()) + link("foot_frame") +
            link("arm", inertial(0.1) + collision()) + joint("ff", "fixed", "arm", "foot_frame") +
            joint("j", "revolute", "base", "arm")),
      "r.urdf", o);
  ASSERT_EQ(f.touchSensors().size(), 1u);
  EXPECT_EQ(f.touchSensors()[0].name, "foot_frame");
  EXPECT_EQ(f.touchSensors()[0].link, f.linkIndex("arm"));
  o.touch_links = {"ghost", "bare"};
  const auto bad = problemsOf(urdf, o);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_NE(bad[0].find("touch link 'ghost': no link of this name"), std::string::npos) << bad[0];
  EXPECT_NE(bad[1].find("touch link 'bare': link 'bare' has no <collision>"), std::string::npos)
      << bad[1];
}

TEST(PublishedRobots, EveryProblemOfAFileIsReportedInOneError) {
  const std::string urdf =
      "<robot name=\"r\">\n"                                                    // 1
      "<link name=\"base\"><inertial><mass value=\"-1\"/></inertial></link>\n"  // 2
      "<link name=\"arm\">" +
      kInertial +
      "</link>\n"  // 3
      "<link name=\"hand\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"-1\" "
      "izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"                           // 4
      "<joint name=\"j\" type=\"ball\"><parent link=\"base\"/><child link=\"arm\"/></joint>\n"  // 5
      "<joint name=\"k\" type=\"revolute\"><parent link=\"arm\"/><child link=\"hand\"/>"
      "<limit lower=\"1\" upper=\"-1\" effort=\"-3\" velocity=\"1\"/></joint>\n"  // 6
      "</robot>";
  const auto problems = problemsOf(urdf);
  ASSERT_GE(problems.size(), 4u);
  auto has = [&](const std::string& fragment) {
    return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) {
      return p.rfind("r.urdf: ", 0) == 0 && p.find(fragment) != std::string::npos;
    });
  };
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_TRUE(has("link 'base', line 2: mass must be positive")) << all;
  // the hand's indefinite inertia is not among them: it is a point mass (PointMasses tests)
  EXPECT_FALSE(has("link 'hand'")) << all;
  EXPECT_TRUE(has("joint 'j', line 5: unsupported joint type 'ball'")) << all;
  EXPECT_TRUE(has("joint 'k', line 6: effort must be positive")) << all;
  EXPECT_TRUE(has("joint 'k', line 6: lower limit 1 > upper limit -1")) << all;
  // what() is the problems, one per line
  try {
    loadUrdfString(urdf, "r.urdf");
  } catch (const UrdfError& e) {
    EXPECT_EQ(std::string(e.what()), all.substr(0, all.size() - 1));
  }
}

TEST(PublishedRobots, UrdfdomErrorsNameTheElementTheyComeFrom) {
  const auto problems =
      problemsOf(robot(link("base", inertial(1.0)) + link("arm", inertial(0.1)) +
                       joint("j", "revolute", "base", "arm", "<origin xyz=\"1 2\"/>")));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("r.urdf: joint 'j', line 4: urdfdom: ", 0), 0u) << problems[0];
}

TEST(PublishedRobots, UnexpandedXacroIsNamedAsSuch) {
  const auto ns = problemsOf(
      "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"r\">\n"
      "<xacro:property name=\"w\" value=\"0.1\"/>\n"
      "<link name=\"base\"><visual><geometry><box size=\"${w} ${w} ${w}\"/></geometry></visual>"
      "</link>\n</robot>");
  ASSERT_EQ(ns.size(), 1u);
  EXPECT_EQ(ns[0],
            "r.urdf: robot: unexpanded xacro (<xacro:property> at line 2): run xacro first, e.g. "
            "`xacro robot.urdf.xacro > robot.urdf`");
  // xacro's output keeps the namespace declaration: that alone loads
  EXPECT_NO_THROW(loadUrdfString("<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"" +
                                 tinyUrdf().substr(6)));
  const auto expr =
      problemsOf(robot(link("base", inertial(1.0)) + link("arm", inertial(0.1)) +
                       joint("j", "revolute", "base", "arm", "<origin xyz=\"$(arg x) 0 0\"/>")));
  ASSERT_EQ(expr.size(), 1u);
  EXPECT_NE(expr[0].find("unexpanded xacro ($(..) in <origin xyz=..> at line 4)"),
            std::string::npos)
      << expr[0];
  const auto macro = problemsOf("<robot name=\"r\">\n\n<xacro:arm prefix=\"l\"/>\n</robot>");
  ASSERT_EQ(macro.size(), 1u);
  EXPECT_NE(macro[0].find("(<xacro:arm> at line 3)"), std::string::npos) << macro[0];
}

TEST(PublishedRobots, TheShippedRobotsLoadAsBefore) {
  struct Expected {
    const char* file;
    std::size_t links;
    int action, observation;
    double mass;
  };
  for (const Expected& e :
       {Expected{"crawler.urdf", 4, 2, 3, 1.2}, Expected{"crawler_arm3.urdf", 5, 3, 4, 1.22},
        Expected{"crawler_cylinder.urdf", 4, 2, 3, 1.425},
        Expected{"crawler_mesh.urdf", 4, 2, 3, 1.2},
        Expected{"crawler_twin.urdf", 7, 4, 6, 1.56},
        Expected{"quadruped8.urdf", 13, 8, 12, 1.48},
        Expected{"quadruped12.urdf", 17, 12, 16, 1.6},
        Expected{"hexapod.urdf", 19, 12, 18, 1.92}}) {
    const RobotModel m = loadUrdfFile(kRobots + e.file);
    EXPECT_EQ(m.links().size(), e.links) << e.file;
    EXPECT_EQ(m.actionSize(), e.action) << e.file;
    EXPECT_EQ(m.observationSize(), e.observation) << e.file;
    EXPECT_NEAR(m.totalMass(), e.mass, 1e-9) << e.file;
    EXPECT_TRUE(m.notes().empty()) << e.file << "\n" << allNotes(m);
    EXPECT_FALSE(m.fixedBase()) << e.file;
    EXPECT_TRUE(m.mimicJoints().empty()) << e.file;
    ASSERT_EQ(m.frames().size(), m.links().size()) << e.file;
    for (std::size_t i = 0; i < m.links().size(); ++i) {
      EXPECT_EQ(m.frames()[i].name, m.links()[i].name);
      EXPECT_EQ(m.frames()[i].link, static_cast<int>(i));
      EXPECT_EQ(m.joints().size() + 1, m.links().size());
    }
    for (const Joint& j : m.joints())  // the shipped robots have no wheels
      EXPECT_EQ(j.drive, Joint::Drive::Position);
  }
}

}  // namespace
}  // namespace crawler::robot
