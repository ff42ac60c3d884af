# Calibration of DEM parameters against lab measurements, on the lab API; NLopt for every
# optimisation, Eigen for the Gaussian processes.
add_library(pb_calibrate STATIC
  src/cohesion.cpp
  src/gaussian_process.cpp
  src/calibration_config.cpp
  src/evaluation.cpp
  src/surface_energy_scaling.cpp
  src/calibrate.cpp)
target_include_directories(pb_calibrate PUBLIC include PRIVATE src)
target_link_libraries(pb_calibrate PUBLIC pb_lab pb_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE pb_warnings pb_plot NLopt::nlopt_cxx Threads::Threads)

# Beyond one machine: -DPB_WITH_MPI=ON (Debian libopenmpi-dev) builds the MPI farm; the
# default build stays MPI-free.
option(PB_WITH_MPI "Build calibrate with Open MPI (mpirun -np K powderbench calibrate …)" OFF)
if(PB_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(pb_calibrate PRIVATE src/mpi_farm.cpp)
  target_link_libraries(pb_calibrate PRIVATE MPI::MPI_CXX)
else()
  target_sources(pb_calibrate PRIVATE src/mpi_none.cpp)
endif()
