# upanel::snapshot: the run directory, the only interface between the solver and the rest:
# Snapshot and RunSummary values, .vtp/.pvd, loads.csv, manifest.json.
add_library(upanel_snapshot STATIC snapshot.cpp vtp.cpp run_dir.cpp tables.cpp validation_file.cpp)
add_library(upanel::snapshot ALIAS upanel_snapshot)
target_link_libraries(upanel_snapshot PUBLIC upanel::common PRIVATE nlohmann_json::nlohmann_json upanel::warnings)
