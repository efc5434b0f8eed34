// Facts about this program and machine recorded in every run's manifest.
#pragma once

#include "solver/case_file/case_file.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::app {

/// RunInfo for a run of case `c` (its source file and resolved YAML) simulated by `sim`, started now.
snapshot::RunInfo make_run_info(const case_file::CaseFile& c, const solver::Simulation& sim);

/// The run directory of case `c` when no --out is given: its output.directory, else runs/NAME.
std::string default_run_directory(const case_file::CaseFile& c);

/// Text form of reference values for tables ("S=6 m^2, c=1 m, ...").
std::string describe_reference(const solver::ReferenceValues& ref);

}  // namespace upanel::app
