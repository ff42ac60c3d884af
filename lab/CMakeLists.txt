# The virtual lab tests (heap, pack, drop, discharge, vibrate, drum) on top of the engine: typed
# set-ups and results, parameter sets and sweeps, runs with or without files.
add_library(pb_lab STATIC
  src/heap_profile.cpp
  src/packing.cpp
  src/lab_geometry.cpp
  src/line_fit.cpp
  src/outlet_counter.cpp
  src/lab_common.cpp
  src/lab_config.cpp
  src/parameter_set.cpp
  src/run_loop.cpp
  src/lab_outputs.cpp
  src/lab_plots.cpp
  src/heap.cpp
  src/pack.cpp
  src/drop.cpp
  src/discharge.cpp
  src/vibrate.cpp
  src/drum.cpp
  src/lab_tests.cpp
  src/measure_file.cpp
  src/segregation_setup.cpp
  src/study.cpp)
target_include_directories(pb_lab PUBLIC include PRIVATE src)
target_link_libraries(pb_lab PUBLIC pb_dem pb_imaging pb_core nlohmann_json::nlohmann_json PRIVATE pb_warnings pb_plot OpenMP::OpenMP_CXX)
