include(GoogleTest)
add_executable(pb_tests
  core/atomic_file_test.cpp
  core/csv_test.cpp
  core/threads_test.cpp
  shapegen/mass_properties_test.cpp
  shapegen/union_properties_test.cpp
  shapegen/medial_axis_test.cpp
  shapegen/mesh_input_test.cpp
  shapegen/clump_test.cpp
  shapegen/exports_test.cpp)
target_include_directories(pb_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pb_tests PRIVATE pb_shapegen pb_core GTest::gtest_main pb_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(pb_tests PRIVATE PB_CLI="$<TARGET_FILE:powderbench>" PB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pb_tests powderbench)
gtest_discover_tests(pb_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

add_executable(pb_dem_tests
  dem/impact_test.cpp
  dem/contact_law_test.cpp
  dem/rotation_test.cpp
  dem/rotating_wall_test.cpp
  dem/scenario_physics_test.cpp
  dem/engine_test.cpp
  dem/neighbour_list_test.cpp
  dem/checkpoint_test.cpp
  dem/size_distribution_test.cpp
  dem/wall_geometry_test.cpp
  dem/liggghts_deck_test.cpp
  dem/scenario_file_test.cpp
  dem/cli_run_test.cpp
  dem/lab_measure_test.cpp
  dem/lab_cli_test.cpp
  dem/drum_cli_test.cpp
  dem/done_mark_test.cpp)
target_include_directories(pb_dem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/dem/src ${PROJECT_SOURCE_DIR}/lab/src)  # pair_batch.hpp
target_link_libraries(pb_dem_tests PRIVATE pb_lab pb_dem pb_core GTest::gtest_main pb_warnings nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
add_dependencies(pb_dem_tests powderbench)
target_compile_definitions(pb_dem_tests PRIVATE PB_CLI="$<TARGET_FILE:powderbench>" PB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pb_dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

add_executable(pb_imaging_tests
  imaging/pixel_analysis_test.cpp
  imaging/bins3d_test.cpp
  imaging/render_test.cpp
  imaging/plot_test.cpp
  imaging/photo_robustness_test.cpp
  imaging/segregation_test.cpp)
target_include_directories(pb_imaging_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pb_imaging_tests PRIVATE pb_imaging pb_plot pb_core GTest::gtest_main pb_warnings fmt::fmt)
add_dependencies(pb_imaging_tests powderbench)
target_compile_definitions(pb_imaging_tests PRIVATE PB_CLI="$<TARGET_FILE:powderbench>" PB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(pb_imaging_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# A suite of the newer modules: its sources, the libraries it tests.
function(pb_test_suite name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} pb_core GTest::gtest_main pb_warnings nlohmann_json::nlohmann_json)
  add_dependencies(${name} powderbench)
  target_compile_definitions(${name} PRIVATE PB_CLI="$<TARGET_FILE:powderbench>" PB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

pb_test_suite(pb_lab_tests SOURCES lab/lab_api_test.cpp lab/parameter_set_test.cpp lab/config_node_test.cpp lab/study_test.cpp LIBS pb_lab pb_dem fmt::fmt)
pb_test_suite(pb_calibrate_tests SOURCES calibrate/calibrate_test.cpp calibrate/calibrate_dem_test.cpp LIBS pb_calibrate pb_lab)

# kill -9 at three moments and --resume: the uninterrupted history.
add_test(NAME CalibrateCli.KillNineAndResumeGiveTheSameHistory
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/kill_resume.sh $<TARGET_FILE:powderbench>)
set_tests_properties(CalibrateCli.KillNineAndResumeGiveTheSameHistory PROPERTIES TIMEOUT 600)

# The MPI farm (a -DPB_WITH_MPI=ON build only): mpirun -np 3 gives the --jobs 1 history.
if(PB_WITH_MPI)
  add_test(NAME CalibrateMpi.SameHistoryAsOneProcess
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/mpi_history.sh $<TARGET_FILE:powderbench>)
  set_tests_properties(CalibrateMpi.SameHistoryAsOneProcess PROPERTIES TIMEOUT 600)
endif()
