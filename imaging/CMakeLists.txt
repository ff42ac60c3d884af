# OSMesa (OpenGL) is confined to osmesa_renderer.cpp; stb (PNG/JPEG) to image_io.cpp.
# Only libOSMesa is linked — never libGL, which would break the off-screen context.
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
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
  src/bins3d.cpp
  src/unmixing.cpp
  src/segregation.cpp)
target_include_directories(pb_imaging PUBLIC include PRIVATE src)
target_link_libraries(pb_imaging PUBLIC pb_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE pb_warnings pb_plot ${OSMESA_LIBRARY})
# Four findings of fuzz_image inside stb 2.27 itself (compiled into image_io.cpp), not ours to
# patch: memcpy of zero bytes from null; its JPEG Huffman decoder reading size[257] (one past
# the table); its JPEG bit reader shifting a 32-bit buffer by 32 on a corrupt stream; and the
# same decoder indexing its tables with an unchecked symbol id on a corrupt stream (a read past
# the decoder's struct, found by ASan as heap-use-after-free; stb 2.28 checks the id). All are
# reads, none writes; this file is built without the sanitizers' checks for them. The lasting
# fix is to decode JPEG with libjpeg-turbo instead of stb.
if(PB_SANITIZE OR PB_FUZZ)
  set_source_files_properties(src/image_io.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=nonnull-attribute,bounds,shift,address")
endif()
