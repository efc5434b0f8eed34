// Wake topology from trailing edges and flattening of wake rows into panels.
#include "solver/wake.hpp"

#include <map>

namespace upanel::solver {

WakeSheet make_wake_topology(const geometry::PanelMesh& mesh, int body, int panel_offset, int component_offset) {
  WakeSheet sheet;
  sheet.body = body;
  std::map<int, int> node_of_vertex;
  auto node = [&](int v) {
    const auto it = node_of_vertex.find(v);
    if (it != node_of_vertex.end()) return it->second;
    const int id = static_cast<int>(sheet.node_vertex.size());
    node_of_vertex.emplace(v, id);
    sheet.node_vertex.push_back(v);
    return id;
  };
  for (const geometry::TrailingEdgeSegment& te : mesh.trailing_edges) {
    sheet.segment_nodes.push_back({node(te.v0), node(te.v1)});
    sheet.upper.push_back(panel_offset + te.upper_panel);
    sheet.lower.push_back(panel_offset + te.lower_panel);
    sheet.component.push_back(component_offset + mesh.component(te.upper_panel));
    sheet.flip.push_back(0);
  }
  return sheet;
}

void append_wake_panels(const WakeSheet& sheet, int first_row, int last_row, std::vector<Eigen::Vector3d>& vertices,
                        std::vector<Eigen::Vector4i>& faces, std::vector<double>& strengths,
                        std::vector<int>* segment_of) {
  if (last_row <= first_row) return;
  const int nodes = sheet.num_nodes();
  // Point rows first_row .. last_row, each appended once; panels index into them.
  const int base = static_cast<int>(vertices.size());
  for (int r = first_row; r <= last_row; ++r)
    for (int n = 0; n < nodes; ++n) vertices.push_back(sheet.rows[static_cast<std::size_t>(r)].row(n).transpose());
  for (int r = first_row; r < last_row; ++r) {
    const int row0 = base + (r - first_row) * nodes;
    const int row1 = row0 + nodes;
    for (int s = 0; s < sheet.num_segments(); ++s) {
      const int a = sheet.segment_nodes[static_cast<std::size_t>(s)][0];
      const int b = sheet.segment_nodes[static_cast<std::size_t>(s)][1];
      const Eigen::Vector4i f = sheet.flip[static_cast<std::size_t>(s)]
                                    ? Eigen::Vector4i(row0 + a, row1 + a, row1 + b, row0 + b)
                                    : Eigen::Vector4i(row0 + a, row0 + b, row1 + b, row1 + a);
      faces.push_back(f);
      strengths.push_back(sheet.mu[static_cast<std::size_t>(r)](s));
      if (segment_of) segment_of->push_back(s);
    }
  }
}

}  // namespace upanel::solver
