add_library(pb_dem STATIC
  src/materials.cpp
  src/jkr.cpp
  src/scenario.cpp
  src/scenario_yaml.cpp
  src/neighbour_list.cpp
  src/mesh_wall.cpp
  src/simulation.cpp
  src/run.cpp
  src/output_csv.cpp
  src/output_vtk.cpp)
target_include_directories(pb_dem PUBLIC include PRIVATE src)
target_link_libraries(pb_dem PUBLIC pb_core Eigen3::Eigen
  PRIVATE pb_warnings yaml-cpp OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
          VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# VTK is confined to output_vtk.cpp, yaml-cpp to scenario_yaml.cpp.
