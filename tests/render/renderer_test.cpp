// Headless rendering of the default crawler: pixels, determinism, sizes. No X, no GPU.
#include "crawler/render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>

#include "crawler/robot/robot_model.hpp"

namespace crawler::render {
namespace {

const robot::RobotModel& crawlerModel() {
  static const robot::RobotModel m =
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf");
  return m;
}

// The crawler's body resting on the ground (body box 0.06 m tall, origin at its centre).
LinkPoses restOnGround() {
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.translation() = Eigen::Vector3d(0.0, 0.0, 0.03);
  return restPoses(crawlerModel(), root);
}

Rgb toRgb(const Eigen::Vector4d& c) {
  auto b = [](double v) { return static_cast<std::uint8_t>(v * 255.0 + 0.5); };
  return {b(c[0]), b(c[1]), b(c[2])};
}

bool near(Rgb a, Rgb b, int tol) {
  for (std::size_t i = 0; i < 3; ++i)
    if (std::abs(int(a[i]) - int(b[i])) > tol) return false;
  return true;
}

std::string str(Rgb c) {
  return "(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + ")";
}

Eigen::Vector2d pixelOf(const Renderer& r, const LinkPoses& poses, const Camera& cam,
                        const Eigen::Vector3d& p) {
  Eigen::Vector2d px;
  EXPECT_TRUE(projectToPixel(r.view(poses, cam), p, r.options().width, r.options().height, &px));
  return px;
}

TEST(Renderer, FlatRestPoseHasBodyColourOnBodyAndGroundElsewhere) {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.lighting = false;
  o.fog = false;
  Renderer r(crawlerModel(), o);
  const LinkPoses poses = restOnGround();
  const Camera cam;
  const Image img = r.render(poses, cam);
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 120);

  const robot::RobotModel& m = crawlerModel();
  const int body = m.linkIndex("body");
  const Rgb body_rgb = toRgb(m.links()[static_cast<std::size_t>(body)].visuals[0].rgba);
  // Top face centre and the camera-side face of the body (0.30 x 0.20 x 0.06 box).
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(-0.05, 0.0, 0.06), Eigen::Vector3d(-0.08, -0.10, 0.03)}) {
    const Eigen::Vector2d px = pixelOf(r, poses, cam, p);
    const Rgb c = img.at(int(px.x()), int(px.y()));
    EXPECT_TRUE(near(c, body_rgb, 2))
        << "at body point " << p.transpose() << " pixel " << px.transpose() << ": " << str(c);
  }
  // Ground well away from the robot: one of the checker colours.
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.05, -0.35, 0.0), Eigen::Vector3d(-0.25, 0.55, 0.0)}) {
    const Eigen::Vector2d px = pixelOf(r, poses, cam, p);
    const Rgb c = img.at(int(px.x()), int(px.y()));
    const bool ground = near(c, SceneColours::kGroundLight, 3) ||
                        near(c, SceneColours::kGroundDark, 3) ||
                        near(c, SceneColours::kGroundLine, 3);
    EXPECT_TRUE(ground) << "at ground point " << p.transpose() << ": " << str(c);
  }
  // Top rows are sky: bluish.
  const Rgb sky = img.at(80, 1);
  EXPECT_GT(sky[2], sky[0]);
}

TEST(Renderer, LitRestPoseBodyIsBlueAndGroundIsGrey) {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  Renderer r(crawlerModel(), o);
  const LinkPoses poses = restOnGround();
  const Camera cam;
  const Image img = r.render(poses, cam);
  const Eigen::Vector2d body_px = pixelOf(r, poses, cam, {-0.05, 0.0, 0.06});
  const Rgb b = img.at(int(body_px.x()), int(body_px.y()));
  EXPECT_GT(b[2], b[0] + 60) << str(b);
  EXPECT_GT(b[2], b[1] + 30) << str(b);
  const Eigen::Vector2d g_px = pixelOf(r, poses, cam, {-0.1, -0.35, 0.0});
  const Rgb g = img.at(int(g_px.x()), int(g_px.y()));
  EXPECT_LT(std::abs(int(g[0]) - int(g[2])), 25) << str(g);
  EXPECT_GT(int(g[0]), 90) << str(g);
}

TEST(Renderer, SameInputsGiveIdenticalImages) {
  RenderOptions o;
  o.width = 128;
  o.height = 96;
  const LinkPoses poses = restOnGround();
  Renderer a(crawlerModel(), o);
  const Image first = a.render(poses, Camera{});
  const Image again = a.render(poses, Camera{});
  Renderer b(crawlerModel(), o);
  const Image fresh = b.render(poses, Camera{});
  EXPECT_TRUE(first == again);
  EXPECT_TRUE(first == fresh);
  // ...and different inputs give a different image.
  LinkPoses moved = poses;
  for (auto& p : moved) p.translation().x() += 0.05;
  Camera fixed = Camera{}.fixedAt({0.1, 0.0, 0.05});
  EXPECT_FALSE(first == a.render(moved, fixed));
}

TEST(Renderer, MultisamplingChangesOnlyEdges) {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.samples = 1;
  Renderer one(crawlerModel(), o);
  o.samples = 4;
  Renderer four(crawlerModel(), o);
  const LinkPoses poses = restOnGround();
  const Image a = one.render(poses, Camera{}), b = four.render(poses, Camera{});
  int differ = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (!near(a.at(x, y), b.at(x, y), 8)) ++differ;
  EXPECT_GT(differ, 0);                             // some edges are smoothed...
  EXPECT_LT(differ, a.width * a.height * 4 / 100);  // ...and nothing else changes
}

TEST(Renderer, FollowCameraKeepsBodyInPlaceFixedCameraDoesNot) {
  RenderOptions o;
  o.width = 96;
  o.height = 72;
  o.lighting = false;
  Renderer r(crawlerModel(), o);
  LinkPoses poses = restOnGround();
  LinkPoses moved = poses;
  for (auto& p : moved) p.translation().x() += 0.3;
  const Camera follow;
  const Eigen::Vector2d a = pixelOf(r, poses, follow, poses[0].translation());
  const Eigen::Vector2d b = pixelOf(r, moved, follow, moved[0].translation());
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
  const Camera fixed = follow.fixedAt({0.12, 0.0, 0.05});
  const Eigen::Vector2d c = pixelOf(r, moved, fixed, moved[0].translation());
  EXPECT_GT(c.x() - a.x(), 10.0);  // +x is to the right
}

TEST(Renderer, WrongPoseCountThrows) {
  RenderOptions o;
  o.width = 32;
  o.height = 32;
  Renderer r(crawlerModel(), o);
  EXPECT_THROW(r.render(LinkPoses(1), Camera{}), std::invalid_argument);
}

TEST(Renderer, BadOptionsThrowNamingTheField) {
  RenderOptions o;
  o.width = 0;
  try {
    Renderer r(crawlerModel(), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
  }
}

TEST(Renderer, DrawsCylindersAndSpheres) {
  const robot::RobotModel m = robot::loadUrdfString(R"(<robot name="shapes">
      <link name="base">
        <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
        <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.05" length="0.1"/></geometry>
          <material name="g"><color rgba="0 1 0 1"/></material></visual>
        </link>
      <joint name="j" type="revolute"><parent link="base"/><child link="ball"/>
        <origin xyz="0.2 0 0.05"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <link name="ball">
        <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
        <visual><geometry><sphere radius="0.05"/></geometry>
          <material name="m"><color rgba="1 0 1 1"/></material></visual>
      </link></robot>)");
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.lighting = false;
  Renderer r(m, o);
  const LinkPoses poses = restPoses(m);
  const Camera cam = Camera{}.fixedAt({0.1, 0.0, 0.05});
  const Image img = r.render(poses, cam);
  const Eigen::Vector2d cyl = pixelOf(r, poses, cam, {0.0, -0.05, 0.05});
  const Eigen::Vector2d sph = pixelOf(r, poses, cam, {0.2, -0.05, 0.05});
  EXPECT_TRUE(near(img.at(int(cyl.x()), int(cyl.y())), {0, 255, 0}, 2));
  EXPECT_TRUE(near(img.at(int(sph.x()), int(sph.y())), {255, 0, 255}, 2));
}

}  // namespace
}  // namespace crawler::render

namespace crawler::render {
namespace {

// Issue 21: a cart on a 30 m rail (the fixed base, as pybullet's cartpole): the default view
// frames the cart, large enough to see, not the whole rail with the cart a few pixels wide.
TEST(FrameRobot, ALongFixedBaseDoesNotPushTheMovingRobotOutOfSight) {
  const robot::RobotModel m = robot::loadUrdfString(R"(<robot name="rail_cart">
  <link name="rail"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
    <visual><geometry><box size="30 0.05 0.05"/></geometry></visual></link>
  <link name="cart">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><box size="0.3 0.2 0.1"/></geometry></visual>
  </link>
  <joint name="slide" type="prismatic"><parent link="rail"/><child link="cart"/>
    <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit lower="-15" upper="15" effort="100" velocity="5"/></joint>
</robot>)",
                                                    "rail_cart.urdf");
  ASSERT_TRUE(m.fixedBase());
  const LinkPoses poses = restPoses(m, Eigen::Isometry3d::Identity());
  const Camera cam = frameRobot(m, poses);
  const View v = computeView(cam, poses[static_cast<std::size_t>(m.rootLink())].translation(), 640.0 / 480.0);
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? 0.15 : -0.15, (k & 2) ? 0.1 : -0.1, 0.1 + ((k & 4) ? 0.05 : -0.05));
    Eigen::Vector2d px;
    ASSERT_TRUE(projectToPixel(v, corner, 640, 480, &px));
    EXPECT_GE(px.x(), 0.0);
    EXPECT_LT(px.x(), 640.0);
    EXPECT_GE(px.y(), 0.0);
    EXPECT_LT(px.y(), 480.0);
    lo = std::min(lo, px.x());
    hi = std::max(hi, px.x());
  }
  // framed whole, the 0.3 m cart would be about 640 x 0.3 / 30 = 6 px wide
  EXPECT_GT(hi - lo, 0.1 * 640) << "the cart is " << hi - lo << " px wide";
}

}  // namespace
}  // namespace crawler::render
