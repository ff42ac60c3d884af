// powderbench — one executable, a table of subcommands. Each cmd_*.cpp parses options,
// validates them, calls the library and returns an exit code.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/threads.hpp"

int main(int argc, char** argv) {
  pb::use_short_openmp_spins(argv);
  pb::use_available_cores();
  CLI::App app{
      "powderbench — segregation workbench for formulated powders (DEM).\n"
      "Subcommands: shape (STL -> sphere clump), grain (synthetic test grains), dem run (DEM engine),\n"
      "heap|pack|drop|discharge|vibrate|drum (virtual lab tests), geometry (box + funnel STL),\n"
      "render (off-screen heap image), image analyse|bins3d (segregation analysis), bench (shape, pour, render)."};
  app.set_version_flag("--version", PB_VERSION);
  app.require_subcommand(1);
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "Print debug detail (timings, candidate counts)");
  app.add_flag("-q,--quiet", quiet, "Print errors only");
  pb::app::Action action;
  pb::app::add_shape_command(app, action);
  pb::app::add_grain_command(app, action);
  pb::app::add_dem_command(app, action);
  pb::app::add_lab_commands(app, action);
  pb::app::add_calibrate_command(app, action);
  pb::app::add_export_commands(app, action);
  pb::app::add_study_command(app, action);
  pb::app::add_render_command(app, action);
  pb::app::add_image_command(app, action);
  pb::app::add_bench_command(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  pb::log::set_level(quiet ? pb::log::Level::quiet : verbose ? pb::log::Level::debug : pb::log::Level::info);
  try {
    return action ? action() : 0;
  } catch (const pb::Error& e) {
    std::fprintf(stderr, "powderbench: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "powderbench: internal error: %s\n", e.what());
    return 3;
  }
}
