#include "crawler/render/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace crawler::render {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("Camera.") + field + " " + why);
}
}  // namespace

void Camera::validate() const {
  require(target.allFinite(), "target", "must be finite");
  require(std::isfinite(distance) && distance > 0.0, "distance", "must be > 0");
  require(std::isfinite(azimuth), "azimuth", "must be finite");
  require(std::isfinite(elevation) && std::abs(elevation) < 89.9, "elevation",
          "must be in (-89.9, 89.9) deg");
  require(std::isfinite(fov_y) && fov_y > 1.0 && fov_y < 170.0, "fov_y", "must be in (1, 170) deg");
  require(std::isfinite(z_near) && z_near > 0.0, "z_near", "must be > 0");
  require(std::isfinite(z_far) && z_far > z_near, "z_far", "must be > z_near");
}

Camera Camera::fixedAt(const Eigen::Vector3d& point) const {
  Camera c = *this;
  c.mode = Mode::Fixed;
  c.target = point;
  return c;
}

View computeView(const Camera& camera, const Eigen::Vector3d& root_position, double aspect) {
  camera.validate();
  if (!(aspect > 0.0) || !std::isfinite(aspect))
    throw std::invalid_argument("computeView: aspect must be > 0");
  View v;
  if (camera.mode == Camera::Mode::Follow)
    v.center = Eigen::Vector3d(root_position.x() + camera.target.x(),
                               root_position.y() + camera.target.y(), camera.target.z());
  else
    v.center = camera.target;
  const double az = camera.azimuth * kDeg, el = camera.elevation * kDeg;
  const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  v.eye = v.center + camera.distance * dir;
  v.up = Eigen::Vector3d::UnitZ();

  // gluLookAt
  const Eigen::Vector3d f = (v.center - v.eye).normalized();
  const Eigen::Vector3d s = f.cross(v.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  v.view.setIdentity();
  v.view.block<1, 3>(0, 0) = s.transpose();
  v.view.block<1, 3>(1, 0) = u.transpose();
  v.view.block<1, 3>(2, 0) = -f.transpose();
  v.view(0, 3) = -s.dot(v.eye);
  v.view(1, 3) = -u.dot(v.eye);
  v.view(2, 3) = f.dot(v.eye);

  // gluPerspective
  const double t = 1.0 / std::tan(0.5 * camera.fov_y * kDeg);
  const double n = camera.z_near, fa = camera.z_far;
  v.projection.setZero();
  v.projection(0, 0) = t / aspect;
  v.projection(1, 1) = t;
  v.projection(2, 2) = (fa + n) / (n - fa);
  v.projection(2, 3) = 2.0 * fa * n / (n - fa);
  v.projection(3, 2) = -1.0;
  return v;
}

bool projectToPixel(const View& view, const Eigen::Vector3d& world, int width, int height,
                    Eigen::Vector2d* pixel) {
  const Eigen::Vector4d clip = view.projection * view.view * world.homogeneous();
  if (clip.w() <= 0.0) return false;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (ndc.z() < -1.0 || ndc.z() > 1.0) return false;
  if (pixel) {
    pixel->x() = (ndc.x() + 1.0) * 0.5 * width;
    pixel->y() = (1.0 - ndc.y()) * 0.5 * height;
  }
  return true;
}

}  // namespace crawler::render
