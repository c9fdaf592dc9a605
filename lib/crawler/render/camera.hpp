// Camera: where the renderer looks from. Follow mode tracks the robot's root link from the side
// (the robot walks toward +x, so an azimuth of -90 deg puts +x to the right of the picture);
// Fixed mode looks at one world point. Pure math, shared by the renderer and by tests that need
// to know where a world point lands in the picture.
#pragma once

#include <Eigen/Geometry>

namespace crawler::render {

struct Camera {
  enum class Mode { Follow, Fixed };
  Mode mode = Mode::Follow;
  // Follow: the look-at point is the root link origin plus (target.x, target.y) in the ground
  //   plane, at the absolute height target.z (the camera does not bob with the body).
  // Fixed: the world point looked at [m].
  Eigen::Vector3d target{0.12, 0.0, 0.05};
  double distance = 1.0;   // eye to look-at point [m]
  double azimuth = -72.0;  // direction from look-at point to eye in the ground plane, from +x [deg]
  double elevation = 14.0;  // of the eye above the look-at point [deg], in (-90, 90)
  double fov_y = 35.0;      // vertical field of view [deg]
  double z_near = 0.02;     // [m]
  double z_far = 40.0;      // [m]
  void validate() const;    // throws std::invalid_argument naming the field

  // A fixed camera looking at `point` from the same direction and distance as this one.
  Camera fixedAt(const Eigen::Vector3d& point) const;
};

struct View {
  Eigen::Vector3d eye, center, up;
  Eigen::Matrix4d view;        // world -> eye (OpenGL conventions, column-major)
  Eigen::Matrix4d projection;  // eye -> clip
};

// `root_position`: the robot's root link origin in world [m] (used by Follow only).
View computeView(const Camera& camera, const Eigen::Vector3d& root_position, double aspect);

// Pixel coordinates of a world point in a width x height picture rendered with `view`:
// x to the right, y down from the top row, pixel (i, j) covering [i, i+1) x [j, j+1).
// Returns false when the point is behind the eye or outside the near/far range.
bool projectToPixel(const View& view, const Eigen::Vector3d& world, int width, int height,
                    Eigen::Vector2d* pixel);

}  // namespace crawler::render
