// Cameras: presets, explicit eye/target/up/fov, automatic framing over a run, orbits.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <string>

namespace upanel::render {

/// View directions in the world frame of the solver (x aft / downstream, y to starboard,
/// z up). Iso looks from ahead, port and above; Top from +z (x to the right, y up the
/// screen); Side from port (−y, x to the right); Front from upstream (−x).
enum class CameraPreset { Iso, Top, Side, Front };

/// "iso", "top", "side", "front".
[[nodiscard]] std::string to_string(CameraPreset preset);
/// Inverse of to_string; throws RenderOptionError naming `option`.
[[nodiscard]] CameraPreset camera_preset_from_string(const std::string& text, const std::string& option = "camera");

/// An axis-aligned box [m]; empty until a point is included.
struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  [[nodiscard]] bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y() && min.z() <= max.z()); }
  /// Grows the box to contain p; points with a non-finite coordinate are ignored.
  void include(const Eigen::Vector3d& p);
  void include(const Bounds& other);
  [[nodiscard]] Eigen::Vector3d centre() const { return 0.5 * (min + max); }
  /// Length of the diagonal [m] (0 for an empty box).
  [[nodiscard]] double diagonal() const { return empty() ? 0.0 : (max - min).norm(); }
  /// The 8 corners (the same point 8 times for a point box).
  [[nodiscard]] std::array<Eigen::Vector3d, 8> corners() const;
  /// The box shifted by -offset.
  [[nodiscard]] Bounds shifted(const Eigen::Vector3d& offset) const;
  /// The intersection with `other` (empty when they do not overlap).
  [[nodiscard]] Bounds intersected(const Bounds& other) const;
  /// The box grown by `distance` [m] on every side.
  [[nodiscard]] Bounds expanded(double distance) const;
};

/// How the camera of a frame is chosen. Defaults give an automatically framed iso view.
struct CameraOptions {
  CameraPreset preset = CameraPreset::Iso;  ///< view direction when no eye is given
  /// Explicit eye position [m], world frame (relative to the followed body when following).
  /// Given: the camera is not auto-framed. Absent: the eye is placed along the preset direction
  /// at the distance that fits the framed box.
  std::optional<Eigen::Vector3d> eye;
  /// Explicit point looked at [m]; absent: the centre of the framed box.
  std::optional<Eigen::Vector3d> target;
  /// Up direction on screen; absent: the preset's (z, or +y for Top).
  std::optional<Eigen::Vector3d> up;
  double fov_deg = 30.0;  ///< vertical field of view [deg], (0, 170); 30 keeps perspective mild
  /// Fraction of the half-frame kept free around the framed box, [0, 0.9): room for the overlay.
  double margin = 0.1;
  /// Azimuth swept about the up axis over the whole animation [deg] (turntables: 360). While
  /// orbiting, framing uses the bounding sphere so the distance stays fixed.
  double orbit_deg = 0.0;
};

/// A resolved camera: eye, target, up [m] in the world frame, vertical fov [deg], clip planes [m].
struct Camera {
  Eigen::Vector3d eye{0.0, 0.0, 1.0};
  Eigen::Vector3d target{0.0, 0.0, 0.0};
  Eigen::Vector3d up{0.0, 1.0, 0.0};
  double fov_deg = 30.0;
  double near_plane = 0.01;
  double far_plane = 100.0;

  /// World → view (right-handed, looking down −z), OpenGL convention.
  [[nodiscard]] Eigen::Matrix4d view_matrix() const;
  /// View → clip, OpenGL perspective with this fov, `aspect` = width/height.
  [[nodiscard]] Eigen::Matrix4d projection_matrix(double aspect) const;
  /// Sets near/far so that everything inside `scene` [m] lies between them.
  void fit_clip_planes(const Bounds& scene);
};

/// The preset's direction from target to eye (unit) and its default up.
void preset_direction(CameraPreset preset, Eigen::Vector3d& direction, Eigen::Vector3d& up);

/// The camera of one frame. `framed` is the box to keep in view (over the whole run, in the
/// frame of the followed body, so the view does not jump); `orbit_angle_deg` rotates the eye
/// about the up axis through the target; `follow_offset` [m] (the followed body's reference
/// point at this frame, else zero) is added to eye and target. Clip planes are left for
/// fit_clip_planes. Throws RenderOptionError for a degenerate explicit camera.
[[nodiscard]] Camera frame_camera(const CameraOptions& options, const Bounds& framed, double aspect,
                                  double orbit_angle_deg = 0.0,
                                  const Eigen::Vector3d& follow_offset = Eigen::Vector3d::Zero());

}  // namespace upanel::render
