# upanel::sweep: families of runs of one case (docs/sweeps.md): the plan (sweep.json), the
# members' states and sweep.csv, and the engines that run members here or on a Slurm cluster.
add_library(upanel_sweep STATIC plan.cpp members.cpp process.cpp engines.cpp)
add_library(upanel::sweep ALIAS upanel_sweep)
target_link_libraries(upanel_sweep PUBLIC upanel::case_file upanel::snapshot
                                   PRIVATE nlohmann_json::nlohmann_json upanel::warnings)
