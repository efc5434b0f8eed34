// Facts about this program and machine recorded in every run's manifest.
#pragma once

#include "solver/simulation.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::app {

/// RunInfo for a run of `sim` started now from `case_file`.
snapshot::RunInfo make_run_info(const solver::Simulation& sim, const std::string& case_file);

/// Text form of reference values for tables ("S=6 m^2, c=1 m, ...").
std::string describe_reference(const case_file::ReferenceValues& ref);

}  // namespace upanel::app
