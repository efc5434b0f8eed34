// Body meshes from case specs: generate each component, place it in the body frame, check.
#pragma once

#include "solver/geometry/mesh.hpp"
#include "solver/simulation_input.hpp"

namespace upanel::solver {

/// Mesh of one component in its own frame (before placement): the wing or body of revolution
/// generated from its spec, or the surface imported from its file (Kind::Mesh; a file that
/// cannot be imported is an InputError at ComponentSpec::mesh_file_at); bodies (not wings) with
/// `remesh` set are then passed through remesh_surface (InputError for bad remesh options,
/// naming the component).
[[nodiscard]] geometry::PanelMesh make_component_mesh(const ComponentSpec& component);

/// All components of a body placed in the body frame and merged; component_names are the
/// component names, trailing edges and strips kept (strips offset per component). Throws
/// InputError naming the body and component when a mesh is invalid.
[[nodiscard]] geometry::PanelMesh build_body_mesh(const BodySpec& body);

/// A body as built: its mesh (build_body_mesh) and the reference values it runs with, those the
/// case left to the surface of a mesh body (BodySpec::reference_from_surface) derived from it.
struct BuiltBody {
  geometry::PanelMesh mesh;
  ReferenceValues reference;
};
[[nodiscard]] BuiltBody build_body(const BodySpec& body);

}  // namespace upanel::solver
