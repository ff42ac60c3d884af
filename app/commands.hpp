#pragma once
// Each subcommand: register options on the CLI11 app, return the action to run.
#include <CLI/CLI.hpp>
#include <functional>

namespace pb::app {

using Action = std::function<int()>;

/// Registers a subcommand; the returned pointer is set to its action when parsed.
void add_shape_command(CLI::App& app, Action& action);
void add_grain_command(CLI::App& app, Action& action);
void add_bench_command(CLI::App& app, Action& action);
void add_dem_command(CLI::App& app, Action& action);
void add_render_command(CLI::App& app, Action& action);
void add_image_command(CLI::App& app, Action& action);
void add_lab_commands(CLI::App& app, Action& action);
void add_calibrate_command(CLI::App& app, Action& action);
void add_export_commands(CLI::App& app, Action& action);
void add_study_command(CLI::App& app, Action& action);

}  // namespace pb::app
