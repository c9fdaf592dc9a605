#include "crawler/render/camera.hpp"

#include <gtest/gtest.h>

namespace crawler::render {
namespace {

TEST(Camera, LookAtPointProjectsToImageCentre) {
  Camera c;
  const View v = computeView(c, Eigen::Vector3d(1.0, 2.0, 0.03), 4.0 / 3.0);
  EXPECT_NEAR(v.center.x(), 1.0 + c.target.x(), 1e-12);
  EXPECT_NEAR(v.center.z(), c.target.z(), 1e-12);  // no bobbing with the body
  EXPECT_NEAR((v.eye - v.center).norm(), c.distance, 1e-12);
  Eigen::Vector2d px;
  ASSERT_TRUE(projectToPixel(v, v.center, 640, 480, &px));
  EXPECT_NEAR(px.x(), 320.0, 1e-9);
  EXPECT_NEAR(px.y(), 240.0, 1e-9);
}

TEST(Camera, SideViewPutsForwardToTheRightAndUpToTheTop) {
  Camera c;
  c.azimuth = -90.0;
  c.elevation = 0.0;
  const View v = computeView(c, Eigen::Vector3d::Zero(), 1.0);
  Eigen::Vector2d centre, ahead, above;
  ASSERT_TRUE(projectToPixel(v, v.center, 100, 100, &centre));
  ASSERT_TRUE(projectToPixel(v, v.center + Eigen::Vector3d(0.1, 0, 0), 100, 100, &ahead));
  ASSERT_TRUE(projectToPixel(v, v.center + Eigen::Vector3d(0, 0, 0.1), 100, 100, &above));
  EXPECT_GT(ahead.x(), centre.x() + 1.0);
  EXPECT_LT(above.y(), centre.y() - 1.0);
  EXPECT_FALSE(projectToPixel(v, v.eye - Eigen::Vector3d(0, 1, 0), 100, 100, nullptr));
}

TEST(Camera, FixedIgnoresTheBody) {
  const Camera c = Camera{}.fixedAt({0.5, 0.0, 0.1});
  const View a = computeView(c, Eigen::Vector3d::Zero(), 1.0);
  const View b = computeView(c, Eigen::Vector3d(3.0, 1.0, 0.0), 1.0);
  EXPECT_TRUE(a.view.isApprox(b.view));
}

TEST(Camera, BadFieldsAreNamed) {
  Camera c;
  c.fov_y = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fov_y"), std::string::npos);
  }
}

}  // namespace
}  // namespace crawler::render
