# CGAL is confined to mesh_check.cpp, mesh_query.cpp and medial_axis.cpp; NLopt to
# sphere_refine.cpp (assimp lives in pb_core's mesh_file.cpp, VTK in pb_vtkio).
add_library(pb_shapegen STATIC
  src/mass_properties.cpp
  src/mesh_check.cpp
  src/mesh_query.cpp
  src/solid_grid.cpp
  src/surface_sampling.cpp
  src/medial_axis.cpp
  src/greedy_cover.cpp
  src/sphere_refine.cpp
  src/clump_quality.cpp
  src/clump_builder.cpp
  src/clump_io.cpp
  src/export_vtk.cpp
  src/sweep_report.cpp
  src/code_exports.cpp
  src/synthetic_grains.cpp)
target_include_directories(pb_shapegen PUBLIC include PRIVATE src)
target_link_libraries(pb_shapegen
  PUBLIC pb_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE pb_warnings pb_plot pb_vtkio CGAL::CGAL NLopt::nlopt_cxx OpenMP::OpenMP_CXX)
# CGAL's headers need no -frounding-math with Epick; keep its TUs at -O2 to save memory.
set_source_files_properties(src/mesh_check.cpp src/mesh_query.cpp src/medial_axis.cpp
  PROPERTIES COMPILE_OPTIONS "-O2")
