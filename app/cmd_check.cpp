// `upanel check`: validate a case and print what it describes, without solving.
#include <cstdio>

#include "app/commands.hpp"
#include "app/render_commands.hpp"
#include "app/run_info.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/overlap.hpp"
#include "solver/simulation.hpp"

namespace upanel::app {

ExitCode cmd_check(const CheckOptions& options) {
  const case_file::CaseFile spec = case_file::load_case(options.case_file, options.overrides);
  const solver::Simulation sim(spec.input);
  solver::require_no_overlap_at_start(sim.input(), sim.body_meshes());
  if (spec.output.render.enabled) (void)case_render_views(spec.output.render, spec.output.render.video);
  std::printf("case %s: OK\n", spec.name.c_str());
  if (!spec.description.empty()) std::printf("  %s\n", spec.description.c_str());
  std::printf("  freestream: (%g, %g, %g) m/s\n", spec.input.freestream.x(), spec.input.freestream.y(),
              spec.input.freestream.z());
  for (std::size_t b = 0; b < sim.bodies().size(); ++b) {
    const solver::BodyInfo& info = sim.bodies()[b];
    const solver::BodySpec& body = spec.input.bodies[b];
    std::printf("  body %s: %d panels, %d trailing-edge segments, area %.6g m^2, volume %.6g m^3\n", info.name.c_str(),
                info.panels, info.trailing_edge_segments, info.surface_area, info.volume);
    for (std::size_t c = 0; c < info.components.size(); ++c)
      std::printf("    component %s: %d panels\n", info.components[c].c_str(), info.component_panels[c]);
    std::printf("    velocity (%g, %g, %g) m/s, position (%g, %g, %g) m, attitude (%g, %g, %g) deg\n",
                body.motion.velocity.x(), body.motion.velocity.y(), body.motion.velocity.z(),
                body.placement.position.x(), body.placement.position.y(), body.placement.position.z(),
                body.placement.attitude_deg.x(), body.placement.attitude_deg.y(), body.placement.attitude_deg.z());
    std::printf("    reference: %s\n", describe_reference(info.reference).c_str());
  }
  std::printf("  total: %d panels\n", sim.total_panels());
  for (const std::string& w : sim.warnings()) std::printf("  warning: %s\n", w.c_str());
  return ExitCode::Ok;
}

}  // namespace upanel::app
