# upanel::snapshot: the run directory, the only interface between the solver and the rest:
# Snapshot and RunSummary values, .vtp/.pvd, loads.csv, manifest.json.
add_library(upanel_snapshot STATIC snapshot.cpp vtp.cpp run_dir.cpp tables.cpp validation_file.cpp ownership.cpp
                                   panel_samples.cpp)
add_library(upanel::snapshot ALIAS upanel_snapshot)
# pugixml (Debian libpugixml-dev) parses the .vtp/.pvd XML in vtp.cpp only: a DOM parser suits
# these small trees with long text nodes, and it is fuzzed upstream (OSS-Fuzz).
find_package(pugixml REQUIRED)
target_link_libraries(upanel_snapshot PUBLIC upanel::common PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml
                                                                     upanel::warnings)
