// Assembling body meshes from component specs, with the validity check at build time.
#include "solver/body_build.hpp"

#include <numbers>

#include "common/errors.hpp"
#include "solver/geometry/attitude.hpp"
#include "solver/geometry/reference.hpp"
#include "solver/geometry/revolution.hpp"
#include "solver/geometry/wing.hpp"
#include "solver/kinematics.hpp"
#include "solver/surface/surface.hpp"

namespace upanel::solver {

namespace {

/// The generated or imported surface, before any remeshing.
geometry::PanelMesh make_surface(const ComponentSpec& component) {
  switch (component.kind) {
    case ComponentSpec::Kind::Wing: {
      geometry::WingSpec spec = component.wing;
      spec.name = component.name;
      return geometry::make_wing(spec);
    }
    case ComponentSpec::Kind::Revolution: {
      geometry::RevolutionSpec spec = component.revolution;
      spec.name = component.name;
      return geometry::make_revolution(spec);
    }
    case ComponentSpec::Kind::Mesh: {
      surface::SurfaceImportOptions options;
      options.scale = component.mesh_scale;
      options.component_name = component.name;
      const InputProblem& at = component.mesh_file_at;
      try {
        geometry::PanelMesh mesh = surface::import_surface(component.mesh_file, options);
        mesh.component_names = {component.name};
        return mesh;
      } catch (const InputError& e) {
        // At the case file's `file` key, as if the parser had read it.
        std::vector<InputProblem> problems;
        for (const InputProblem& p : e.problems()) {
          InputProblem q = at;
          q.message = "mesh file '" + component.mesh_file + "': " + p.message;
          problems.push_back(std::move(q));
        }
        throw InputError(problems);
      } catch (const IoError& e) {
        InputProblem q = at;
        q.message = e.what();
        throw InputError(std::move(q));
      }
    }
  }
  return {};
}

/// The remeshed (or generated) panel mesh of a component, from its raw surface.
geometry::PanelMesh finish_component_mesh(const ComponentSpec& component, geometry::PanelMesh mesh) {
  // Wings keep their structured panels: the trailing edge and the strips need them.
  if (component.remesh && component.kind != ComponentSpec::Kind::Wing) {
    try {
      mesh = surface::remesh_surface(mesh, component.remesh_options);
    } catch (const InputError& e) {
      std::vector<InputProblem> problems;
      for (const InputProblem& p : e.problems()) {
        InputProblem q = component.remesh_at;  // at the case file's `remesh` key, when it came from one
        if (q.field.empty()) q = p;
        q.message = "remeshing component '" + component.name + "': " + p.message;
        problems.push_back(std::move(q));
      }
      throw InputError(problems);
    }
    mesh.component_names = {component.name};
  }
  return mesh;
}

}  // namespace

geometry::PanelMesh make_component_mesh(const ComponentSpec& component) {
  return finish_component_mesh(component, make_surface(component));
}

BuiltBody build_body(const BodySpec& body) {
  BuiltBody built;
  built.reference = body.reference;
  geometry::PanelMesh& merged = built.mesh;
  merged.vertices.resize(0, 3);
  merged.faces.resize(0, 4);
  merged.component.resize(0);
  merged.strip.resize(0);
  for (std::size_t i = 0; i < body.components.size(); ++i) {
    const ComponentSpec& component = body.components[i];
    geometry::PanelMesh raw = make_surface(component);
    if (i == 0 && body.reference_from_surface.any()) {
      // The reference values a mesh body's case left to its surface, as the parser derives those
      // of a body of revolution: about x, from the surface as imported (before remeshing).
      const geometry::RevolutionStats stats = geometry::mesh_stats(raw);
      ReferenceValues& r = built.reference;
      const BodySpec::FromSurface& from = body.reference_from_surface;
      if (from.area) r.area = std::numbers::pi * stats.max_radius * stats.max_radius;
      if (from.chord) r.chord = stats.length;
      if (from.span) r.span = stats.length;
      if (from.moment_point)
        r.moment_point = geometry::rotation_from_euler_deg(component.placement.attitude_deg) *
                             Eigen::Vector3d(stats.centroid_x, 0.0, 0.0) +
                         component.placement.position;
    }
    geometry::PanelMesh part = finish_component_mesh(component, std::move(raw));
    if (part.strip.size() != part.faces.rows()) part.strip = Eigen::VectorXi::Constant(part.num_faces(), -1);
    geometry::require_valid_mesh(part, "body '" + body.name + "', component '" + component.name + "'");
    const Pose pose = pose_from_placement(component.placement);
    geometry::transform_mesh(part, pose.rotation, pose.translation);
    // Strips are numbered per body so section loads of two wings do not collide.
    int strip_offset = 0;
    for (Eigen::Index f = 0; f < merged.strip.size(); ++f) strip_offset = std::max(strip_offset, merged.strip(f) + 1);
    for (Eigen::Index f = 0; f < part.strip.size(); ++f)
      if (part.strip(f) >= 0) part.strip(f) += strip_offset;
    part.component_names = {component.name};
    part.component.setZero();
    geometry::append_mesh(merged, part);
  }
  return built;
}

geometry::PanelMesh build_body_mesh(const BodySpec& body) { return build_body(body).mesh; }

}  // namespace upanel::solver
