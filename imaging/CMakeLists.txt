# OSMesa (OpenGL) is confined to osmesa_renderer.cpp; stb (PNG/JPEG) to image_io.cpp.
# Only libOSMesa is linked — never libGL, which would break the off-screen context.
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

add_library(pb_imaging STATIC
  src/colour.cpp
  src/image_io.cpp
  src/sphere_table.cpp
  src/render.cpp
  src/osmesa_renderer.cpp
  src/pixel_bins.cpp
  src/mixing_indices.cpp
  src/image_analysis.cpp
  src/bins3d.cpp)
target_include_directories(pb_imaging PUBLIC include PRIVATE src)
target_link_libraries(pb_imaging PUBLIC pb_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE pb_warnings pb_plot ${STB_LIBRARY} ${OSMESA_LIBRARY})
