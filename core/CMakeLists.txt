# assimp is confined to mesh_file.cpp, yaml-cpp to config_file.cpp.
add_library(pb_core STATIC
  src/error.cpp
  src/atomic_file.cpp
  src/units.cpp
  src/log.cpp
  src/tri_mesh.cpp
  src/mesh_file.cpp
  src/mass_properties.cpp
  src/csv.cpp
  src/parse_numbers.cpp
  src/json_file.cpp
  src/config_node.cpp
  src/config_file.cpp
  src/state_tables.cpp
  src/threads.cpp)
target_include_directories(pb_core PUBLIC include)
target_link_libraries(pb_core PUBLIC fmt::fmt Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE pb_warnings assimp::assimp yaml-cpp OpenMP::OpenMP_CXX)

# The one PLplot translation unit (PNG plots through its cairo driver), in its own library.
add_library(pb_plot STATIC src/plot.cpp)
target_link_libraries(pb_plot PUBLIC pb_core PRIVATE pb_warnings PkgConfig::PLPLOT)

# The one VTK translation unit, in its own library so only its users link VTK.
add_library(pb_vtkio STATIC src/point_cloud_vtp.cpp)
target_link_libraries(pb_vtkio PUBLIC pb_core PRIVATE pb_warnings VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
