add_executable(powderbench main.cpp cmd_shape.cpp cmd_grain.cpp cmd_dem.cpp cmd_bench.cpp cmd_render.cpp cmd_image.cpp cli_values.cpp cmd_lab.cpp cmd_calibrate.cpp cmd_export.cpp cmd_study.cpp)
target_link_libraries(powderbench PRIVATE pb_shapegen pb_calibrate pb_lab pb_dem pb_imaging pb_core OpenMP::OpenMP_CXX CLI11::CLI11 fmt::fmt pb_warnings)
target_compile_definitions(powderbench PRIVATE PB_VERSION="${PROJECT_VERSION}")
