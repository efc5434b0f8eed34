// Assembling body meshes from component specs, with the validity check at build time.
#include "solver/body_build.hpp"

#include "solver/common/errors.hpp"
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
      geometry::PanelMesh mesh = component.surface;
      mesh.component_names = {component.name};
      return mesh;
    }
  }
  return {};
}

}  // namespace

geometry::PanelMesh make_component_mesh(const ComponentSpec& component) {
  geometry::PanelMesh mesh = make_surface(component);
  // Wings keep their structured panels: the trailing edge and the strips need them.
  if (component.remesh && component.kind != ComponentSpec::Kind::Wing) {
    try {
      mesh = surface::remesh_surface(mesh, component.remesh_options);
    } catch (const InputError& e) {
      std::vector<InputProblem> problems = e.problems();
      for (InputProblem& p : problems) p.message = "remeshing component '" + component.name + "': " + p.message;
      throw InputError(problems);
    }
    mesh.component_names = {component.name};
  }
  return mesh;
}

geometry::PanelMesh build_body_mesh(const BodySpec& body) {
  geometry::PanelMesh merged;
  merged.vertices.resize(0, 3);
  merged.faces.resize(0, 4);
  merged.component.resize(0);
  merged.strip.resize(0);
  for (const ComponentSpec& component : body.components) {
    geometry::PanelMesh part = make_component_mesh(component);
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
  return merged;
}

}  // namespace upanel::solver
