cmake_minimum_required(VERSION 3.20)
# C is enabled because VTK's CMake config probes it.
project(powderbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(PB_BUILD_TESTS "Build the GoogleTest suite" ON)

add_library(pb_warnings INTERFACE)
target_compile_options(pb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# Debian ships two NLopt configs; the C++ one provides NLopt::nlopt_cxx.
if(NOT NLopt_DIR AND EXISTS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx)
  set(NLopt_DIR /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

add_subdirectory(core)
add_subdirectory(shapegen)
add_subdirectory(dem)
add_subdirectory(lab)
add_subdirectory(calibrate)
add_subdirectory(imaging)
add_subdirectory(app)

if(PB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
