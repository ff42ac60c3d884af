add_library(pb_core STATIC
  src/error.cpp
  src/atomic_file.cpp
  src/units.cpp
  src/log.cpp)
target_include_directories(pb_core PUBLIC include)
target_link_libraries(pb_core PUBLIC fmt::fmt PRIVATE pb_warnings)
