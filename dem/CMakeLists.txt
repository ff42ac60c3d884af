add_library(pb_dem STATIC
  src/materials.cpp
  src/jkr.cpp
  src/scenario.cpp
  src/scenario_yaml.cpp
  src/neighbour_list.cpp
  src/pair_batch.cpp
  src/sphere_integrator.cpp
  src/mesh_wall.cpp
  src/simulation.cpp
  src/run.cpp
  src/output_files.cpp)
target_include_directories(pb_dem PUBLIC include PRIVATE src)
target_link_libraries(pb_dem PUBLIC pb_core Eigen3::Eigen
  PRIVATE pb_warnings pb_vtkio yaml-cpp OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
# The vectorised pair kernel and sphere integrator: no errno from sqrt and no FP traps
# (lets sqrt, and divisions under a select, vectorise), no FMA contraction (every target
# clone then rounds exactly like the scalar path).
set_source_files_properties(src/pair_batch.cpp src/sphere_integrator.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
# yaml-cpp is confined to scenario_yaml.cpp; VTK output goes through pb_vtkio.

# The virtual lab tests (heap, pack, drop, discharge, vibrate) on top of the engine.
add_library(pb_lab STATIC
  src/lab/heap_profile.cpp
  src/lab/packing.cpp
  src/lab/lab_geometry.cpp
  src/lab/lab_common.cpp
  src/lab/heap_test.cpp
  src/lab/pack_test.cpp
  src/lab/drop_test.cpp
  src/lab/discharge_test.cpp
  src/lab/vibrate_test.cpp
  src/lab/measure.cpp)
target_include_directories(pb_lab PUBLIC include PRIVATE src/lab)
target_link_libraries(pb_lab PUBLIC pb_dem nlohmann_json::nlohmann_json PRIVATE pb_warnings OpenMP::OpenMP_CXX)
