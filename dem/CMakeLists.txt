add_library(pb_dem STATIC
  src/materials.cpp
  src/scenario.cpp
  src/size_distribution.cpp
  src/scenario/scenario_includes.cpp
  src/scenario/read_scenario.cpp
  src/scenario/read_materials.cpp
  src/scenario/read_shapes.cpp
  src/scenario/read_bodies.cpp
  src/scenario/read_walls.cpp
  src/scenario/read_output.cpp
  src/neighbour_list.cpp
  src/pair_batch.cpp
  src/sphere_integrator.cpp
  src/mesh_wall.cpp
  src/simulation.cpp
  src/engine/pair_contacts.cpp
  src/engine/wall_contacts.cpp
  src/engine/force_pass.cpp
  src/engine/thread_shares.cpp
  src/engine/integration.cpp
  src/engine/factories.cpp
  src/engine/checkpoint.cpp
  src/engine/team_tuner.cpp
  src/run.cpp
  src/snapshots.cpp
  src/wall_geometry.cpp
  src/liggghts_deck.cpp
  src/output_files.cpp
  src/state_tables.cpp)
target_include_directories(pb_dem PUBLIC include PRIVATE src)
target_link_libraries(pb_dem PUBLIC pb_core Eigen3::Eigen
  PRIVATE pb_warnings pb_vtkio OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
# The vectorised pair kernel and sphere integrator: no errno from sqrt and no FP traps
# (lets sqrt, and divisions under a select, vectorise), no FMA contraction (every target
# clone then rounds exactly like the scalar path).
set_source_files_properties(src/pair_batch.cpp src/sphere_integrator.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
# Configs are read through pb::ConfigNode (core); VTK output goes through pb_vtkio.
