// Building and placing the bodies of a simulation (body_set.hpp).
#include "solver/body_set.hpp"

#include <algorithm>
#include <cmath>

#include "solver/body_build.hpp"
#include "solver/kinematics.hpp"
#include "solver/rotor_downwash.hpp"

namespace upanel::solver {

namespace {

/// Each strip's component and spanwise station in the component's own frame, where a wing's
/// span and a blade's radius are measured, so a wing and its tail, or blades lying along x and
/// along y, are plotted against the same coordinate.
void place_strips(BodyRuntime& rt) {
  const std::size_t nc = rt.mesh.component_names.size();
  std::vector<Pose> frame(nc);
  for (std::size_t c = 0; c < nc && c < rt.spec.components.size(); ++c)
    frame[c] = pose_from_placement(rt.spec.components[c].placement);
  auto local_y = [&](int c, const Eigen::Vector3d& p) {
    const Pose& f = frame[static_cast<std::size_t>(c)];
    return (f.rotation.transpose() * (p - f.translation)).y();
  };
  std::vector<double> lo(nc, 0.0), hi(nc, 0.0);
  for (int f = 0; f < rt.mesh.num_faces(); ++f) {
    const auto c = static_cast<std::size_t>(rt.mesh.component(f));
    for (int k = 0; k < 4; ++k) {
      const int v = rt.mesh.faces(f, k);
      if (v < 0) continue;
      const double y = local_y(static_cast<int>(c), rt.mesh.vertices.row(v).transpose());
      lo[c] = std::min(lo[c], y);
      hi[c] = std::max(hi[c], y);
    }
  }
  // A component wholly on the negative side (a clockwise rotor's blade, a port half-wing) is
  // measured from its root outwards, so r/R of a blade is positive whichever way it turns.
  std::vector<double> tip(nc), sense(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const bool negative = hi[c] <= 1e-9 * (hi[c] - lo[c]);
    sense[c] = negative ? -1.0 : 1.0;
    tip[c] = std::max(hi[c], -lo[c]);
  }
  for (Strip& s : rt.strips) {
    if (s.segment < 0 || s.panels.empty()) continue;
    const geometry::TrailingEdgeSegment& te = rt.mesh.trailing_edges[static_cast<std::size_t>(s.segment)];
    const Eigen::Vector3d mid =
        0.5 * (rt.mesh.vertices.row(te.v0).transpose() + rt.mesh.vertices.row(te.v1).transpose());
    s.component = rt.mesh.component(s.panels.front());
    s.span = sense[static_cast<std::size_t>(s.component)] * local_y(s.component, mid);
    const double t = tip[static_cast<std::size_t>(s.component)];
    s.eta = t > 0.0 ? s.span / t : 0.0;
  }
}

}  // namespace

BodySet BodySet::build(std::vector<BodySpec>& specs, std::vector<InputProblem>& problems) {
  BodySet set;
  int component_offset = 0;
  // A mesh body reads its file now; what it was left to derive from its surface is written back
  // into its spec, so everything downstream sees one value.
  for (BodySpec& b : specs) {
    BodyRuntime rt;
    try {
      BuiltBody built = build_body(b);
      rt.mesh = std::move(built.mesh);
      b.reference = built.reference;
      b.reference_from_surface = BodySpec::FromSurface{};
      rt.spec = b;
    } catch (const InputError& e) {
      for (const InputProblem& p : e.problems()) problems.push_back(p);
      continue;
    }
    rt.stencil = make_surface_stencil(rt.mesh);
    {
      auto locator = std::make_shared<surface::SurfaceLocator>();
      locator->build(rt.mesh.vertices, rt.mesh.faces);
      rt.locator = std::move(locator);
      rt.box_lo = rt.mesh.vertices.colwise().minCoeff().transpose();
      rt.box_hi = rt.mesh.vertices.colwise().maxCoeff().transpose();
    }
    rt.offset = set.total_panels;
    rt.vertex_offset = set.total_vertices;
    rt.component_offset = component_offset;
    set.total_panels += rt.mesh.num_faces();
    set.total_vertices += rt.mesh.num_vertices();
    component_offset += static_cast<int>(rt.mesh.component_names.size());
    // Strips for section loads, each tied to the trailing-edge segment of its upper TE panel.
    int max_strip = -1;
    for (Eigen::Index f = 0; f < rt.mesh.strip.size(); ++f) max_strip = std::max(max_strip, rt.mesh.strip(f));
    rt.strips.resize(static_cast<std::size_t>(max_strip + 1));
    for (Eigen::Index f = 0; f < rt.mesh.strip.size(); ++f)
      if (rt.mesh.strip(f) >= 0)
        rt.strips[static_cast<std::size_t>(rt.mesh.strip(f))].panels.push_back(static_cast<int>(f));
    for (std::size_t s = 0; s < rt.mesh.trailing_edges.size(); ++s) {
      const int strip = rt.mesh.strip(rt.mesh.trailing_edges[s].upper_panel);
      if (strip >= 0) rt.strips[static_cast<std::size_t>(strip)].segment = static_cast<int>(s);
    }
    place_strips(rt);
    set.bodies.push_back(std::move(rt));
  }
  set.panel_group.resize(set.total_panels);
  for (const BodyRuntime& rt : set.bodies)
    for (int f = 0; f < rt.mesh.num_faces(); ++f)
      set.panel_group(rt.offset + f) = rt.component_offset + rt.mesh.component(f);
  return set;
}

void BodySet::place(double t, const KinematicTree& tree, const Eigen::Vector3d& freestream) {
  states = tree.states(t);
  int total_faces = 0;
  for (const BodyRuntime& rt : bodies) total_faces += rt.mesh.num_faces();
  vertices.resize(total_vertices, 3);
  faces.resize(total_faces, 4);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const BodyRuntime& rt = bodies[b];
    const Pose& pose = states[b].pose;
    for (int v = 0; v < rt.mesh.num_vertices(); ++v)
      vertices.row(rt.vertex_offset + v) = pose.apply(rt.mesh.vertices.row(v).transpose()).transpose();
    for (int f = 0; f < rt.mesh.num_faces(); ++f)
      for (int c = 0; c < 4; ++c) {
        const int idx = rt.mesh.faces(f, c);
        faces(rt.offset + f, c) = idx < 0 ? -1 : idx + rt.vertex_offset;
      }
  }
  panels = kernels::make_panel_set(vertices, faces);
  // Kinematic velocity relative to the undisturbed fluid (paper eq. 3) and source strengths
  // (eq. 12): the normal velocity of the fluid at the surface, W.n, plus transpiration.
  kinematic.resize(total_faces, 3);
  sigma.resize(total_faces);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (int f = 0; f < bodies[b].mesh.num_faces(); ++f) {
      const int i = bodies[b].offset + f;
      const Eigen::Vector3d w = states[b].point_velocity(panels.centroid.row(i).transpose()) - freestream;
      kinematic.row(i) = w.transpose();
      sigma(i) = w.dot(panels.normal.row(i).transpose()) + bodies[b].spec.transpiration;
      speed_scale = std::max(speed_scale, w.norm());
    }
  for (std::size_t b = 0; b < bodies.size(); ++b)
    add_rotor_downwash(bodies[b].spec.downwash, states[b], freestream, panels, bodies[b].offset,
                       bodies[b].mesh.num_faces(), kinematic, sigma);
}

}  // namespace upanel::solver
