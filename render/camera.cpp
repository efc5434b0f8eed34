// Camera presets, look-at/perspective matrices and automatic framing of a box.
#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "render/errors.hpp"

namespace upanel::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
// Below this |cross| the up vector is taken as parallel to the view direction.
constexpr double kParallelTolerance = 1e-9;

Eigen::Vector3d rotate_about(const Eigen::Vector3d& v, const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()) * v;
}

/// Screen axes (right, up) for a view along -direction with approximate up `up`.
bool screen_axes(const Eigen::Vector3d& direction, const Eigen::Vector3d& up, Eigen::Vector3d& right,
                 Eigen::Vector3d& true_up) {
  const Eigen::Vector3d forward = -direction.normalized();
  const Eigen::Vector3d r = forward.cross(up);
  if (r.norm() < kParallelTolerance * std::max(1.0, up.norm())) return false;
  right = r.normalized();
  true_up = right.cross(forward);
  return true;
}

}  // namespace

std::string to_string(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::Iso: return "iso";
    case CameraPreset::Top: return "top";
    case CameraPreset::Side: return "side";
    case CameraPreset::Front: return "front";
  }
  return "iso";
}

CameraPreset camera_preset_from_string(const std::string& text, const std::string& option) {
  if (text == "iso") return CameraPreset::Iso;
  if (text == "top") return CameraPreset::Top;
  if (text == "side") return CameraPreset::Side;
  if (text == "front") return CameraPreset::Front;
  throw RenderOptionError(option + ": '" + text + "' is not one of iso, top, side, front");
}

void Bounds::include(const Eigen::Vector3d& p) {
  if (!p.allFinite()) return;
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

void Bounds::include(const Bounds& other) {
  if (other.empty()) return;
  include(other.min);
  include(other.max);
}

std::array<Eigen::Vector3d, 8> Bounds::corners() const {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i)
    c[static_cast<std::size_t>(i)] =
        Eigen::Vector3d((i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(), (i & 4) ? max.z() : min.z());
  return c;
}

Bounds Bounds::shifted(const Eigen::Vector3d& offset) const {
  if (empty()) return *this;
  Bounds b;
  b.min = min - offset;
  b.max = max - offset;
  return b;
}

Bounds Bounds::intersected(const Bounds& other) const {
  Bounds b;
  b.min = min.cwiseMax(other.min);
  b.max = max.cwiseMin(other.max);
  return b.empty() ? Bounds{} : b;
}

Bounds Bounds::expanded(double distance) const {
  if (empty()) return *this;
  Bounds b;
  b.min = min.array() - distance;
  b.max = max.array() + distance;
  return b;
}

Eigen::Matrix4d Camera::view_matrix() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection_matrix(double aspect) const {
  const double t = 1.0 / std::tan(0.5 * fov_deg * kDegree);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = -(far_plane + near_plane) / (far_plane - near_plane);
  p(2, 3) = -2.0 * far_plane * near_plane / (far_plane - near_plane);
  p(3, 2) = -1.0;
  return p;
}

void Camera::fit_clip_planes(const Bounds& scene) {
  const Eigen::Vector3d f = (target - eye).normalized();
  double far_depth = 0.0;
  if (!scene.empty())
    for (const Eigen::Vector3d& c : scene.corners()) far_depth = std::max(far_depth, (c - eye).dot(f));
  const double scale = std::max({(target - eye).norm(), scene.diagonal(), 1e-6});
  // A 1/2000 near/far ratio keeps 24-bit depth resolution far finer than a panel's thickness.
  far_plane = std::max(far_depth, 1e-3 * scale) * 1.02 + 1e-3 * scale;
  const Eigen::Vector3d nearest = eye.cwiseMax(scene.min).cwiseMin(scene.max);
  const double gap = scene.empty() ? 0.0 : (nearest - eye).norm();
  near_plane = std::max(far_plane / 2000.0, 0.9 * gap);
  if (near_plane >= far_plane) near_plane = far_plane / 2000.0;
}

void preset_direction(CameraPreset preset, Eigen::Vector3d& direction, Eigen::Vector3d& up) {
  up = Eigen::Vector3d::UnitZ();
  switch (preset) {
    case CameraPreset::Iso: direction = Eigen::Vector3d(-1.0, -1.3, 0.9).normalized(); break;
    case CameraPreset::Top:
      direction = Eigen::Vector3d::UnitZ();
      up = Eigen::Vector3d::UnitY();
      break;
    case CameraPreset::Side: direction = -Eigen::Vector3d::UnitY(); break;
    case CameraPreset::Front: direction = -Eigen::Vector3d::UnitX(); break;
  }
}

Camera frame_camera(const CameraOptions& options, const Bounds& framed, double aspect, double orbit_angle_deg,
                    const Eigen::Vector3d& follow_offset) {
  if (!(options.fov_deg > 0.0 && options.fov_deg < 170.0))
    throw RenderOptionError("fov: " + std::to_string(options.fov_deg) + " deg is outside (0, 170)");
  if (!(options.margin >= 0.0 && options.margin < 0.9))
    throw RenderOptionError("margin: " + std::to_string(options.margin) + " is outside [0, 0.9)");
  if (!(aspect > 0.0)) throw RenderOptionError("aspect ratio must be > 0");

  Eigen::Vector3d direction;
  Eigen::Vector3d up;
  preset_direction(options.preset, direction, up);
  if (options.up) {
    if (!(options.up->norm() > 0.0)) throw RenderOptionError("up: the up vector must not be zero");
    up = options.up->normalized();
  }
  // Orbits turn about the world vertical (or the explicit up), whatever the preset's screen up.
  const Eigen::Vector3d orbit_axis = options.up ? up : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d box_centre = framed.empty() ? Eigen::Vector3d::Zero() : framed.centre();

  Camera cam;
  cam.fov_deg = options.fov_deg;
  cam.up = up;
  if (options.eye) {
    cam.target = options.target ? *options.target : box_centre;
    cam.eye = *options.eye;
    if ((cam.eye - cam.target).norm() <= 0.0) throw RenderOptionError("eye: the eye coincides with the target");
    if (orbit_angle_deg != 0.0) {
      cam.eye = cam.target + rotate_about(cam.eye - cam.target, orbit_axis, orbit_angle_deg * kDegree);
      cam.up = rotate_about(cam.up, orbit_axis, orbit_angle_deg * kDegree);
    }
    Eigen::Vector3d r;
    Eigen::Vector3d u;
    if (!screen_axes(cam.eye - cam.target, cam.up, r, u))
      throw RenderOptionError("up: the up vector is parallel to the view direction");
  } else {
    cam.target = options.target ? *options.target : box_centre;
    if (orbit_angle_deg != 0.0) {
      direction = rotate_about(direction, orbit_axis, orbit_angle_deg * kDegree);
      up = rotate_about(up, orbit_axis, orbit_angle_deg * kDegree);
      cam.up = up;
    }
    Eigen::Vector3d right;
    Eigen::Vector3d true_up;
    if (!screen_axes(direction, up, right, true_up))
      throw RenderOptionError("up: the up vector is parallel to the view direction");
    const double half = 0.5 * options.fov_deg * kDegree;
    const double ty = std::tan(half) * (1.0 - options.margin);
    const double tx = std::tan(half) * aspect * (1.0 - options.margin);
    double distance = 0.0;
    const double size = std::max(framed.diagonal(), 1e-3);
    if (framed.empty()) {
      distance = 1.0;
    } else if (options.orbit_deg != 0.0) {
      // Bounding sphere about the target: the same distance fits at every azimuth.
      double radius = 0.0;
      for (const Eigen::Vector3d& c : framed.corners()) radius = std::max(radius, (c - cam.target).norm());
      distance = std::max(radius, 1e-3) / std::sin(std::atan(std::min(tx, ty)));
    } else {
      // The nearest distance along `direction` at which every corner is inside the frustum.
      for (const Eigen::Vector3d& c : framed.corners()) {
        const Eigen::Vector3d rel = c - cam.target;
        const double z = rel.dot(direction);
        distance = std::max(
            {distance, z + std::abs(rel.dot(right)) / tx, z + std::abs(rel.dot(true_up)) / ty, z + 0.05 * size});
      }
    }
    cam.eye = cam.target + distance * direction;
  }
  cam.eye += follow_offset;
  cam.target += follow_offset;
  return cam;
}

}  // namespace upanel::render
