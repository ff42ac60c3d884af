# Calibration of DEM parameters against lab measurements, on the lab API; NLopt for every
# optimisation, Eigen for the Gaussian processes.
add_library(pb_calibrate STATIC
  src/cohesion.cpp
  src/gaussian_process.cpp
  src/calibration_config.cpp
  src/evaluation.cpp
  src/calibrate.cpp)
target_include_directories(pb_calibrate PUBLIC include PRIVATE src)
target_link_libraries(pb_calibrate PUBLIC pb_lab pb_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE pb_warnings NLopt::nlopt_cxx Threads::Threads)
