// powderbench export liggghts CONFIG -o DECK — a runnable LIGGGHTS 3.8 deck; and
// powderbench import liggghts DUMP --deck DECK — its dump back as a sphere table.
#include <fmt/format.h>

#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/state_tables.hpp"
#include "pb/dem/liggghts_deck.hpp"
#include "pb/dem/scenario_reader.hpp"
#include "pb/lab/heap.hpp"
#include "pb/lab/lab_config.hpp"

namespace pb::app {

void add_export_commands(CLI::App& app, Action& action) {
  struct Args {
    std::string config, out, dump, deck;
    double duration = 0;
    long seed = -1;
  };
  auto a = std::make_shared<Args>();
  auto* ex = app.add_subcommand("export", "Write a run for another code");
  ex->require_subcommand(1);
  auto* lg = ex->add_subcommand(
      "liggghts", "A runnable LIGGGHTS 3.8 deck (in.liggghts, walls/*.stl, templates/*.txt, types.json) from a DEM scenario "
                  "or a heap config, for `mpirun -np N liggghts -in in.liggghts`; JKR, size distributions and initial "
                  "particles are refused, rolling friction is mapped with a warning (docs/liggghts.md)");
  lg->add_option("config", a->config, "Scenario file, or a lab config with a heap: section (exported as the heap test runs it)")
      ->required();
  lg->add_option("-o,--out", a->out, "Deck folder (default: <config stem>_liggghts)");
  lg->add_option("--duration", a->duration, "Simulated time to run [s] (default: the scenario's duration, or the heap's max_time)")
      ->check(CLI::PositiveNumber);
  lg->add_option("--seed", a->seed, "Seed for the deck's insertion seeds (default: the config's seed)")->check(CLI::NonNegativeNumber);
  lg->callback([&action, a] {
    action = [a] {
      const std::filesystem::path out = a->out.empty() ? std::filesystem::path(a->config).stem().string() + "_liggghts" : a->out;
      require_output_folder(out);  // its parent exists; the deck folder is made
      const ConfigNode root = dem::load_scenario_node(a->config);
      dem::Scenario s;
      if (root.has("heap")) {
        const lab::LabConfig c = lab::load_lab_config(a->config, "heap");
        s = lab::heap_scenario(c.scenario, lab::read_heap_setup(c.section, c.scenario));
      } else {
        s = dem::load_scenario(a->config);
      }
      if (a->seed >= 0) s.seed = static_cast<unsigned long>(a->seed);
      dem::DeckOptions o;
      o.duration = a->duration;
      o.source = a->config;
      const dem::DeckReport r = dem::write_liggghts_deck(s, out, o);
      for (const auto& w : r.warnings) log::warn("export liggghts: {}", w);
      log::info("export liggghts: {} steps of {:.4g} s in {}; run: cd {} && mpirun -np 2 liggghts -in in.liggghts", r.steps,
                r.dt, (out / "in.liggghts").string(), out.string());
      return 0;
    };
  });

  auto* im = app.add_subcommand("import", "Read another code's output");
  im->require_subcommand(1);
  auto* il = im->add_subcommand("liggghts", "A LIGGGHTS dump (custom: id type x y z radius; its last snapshot) of an exported "
                                            "deck as a powderbench sphere table, for measure, render, image and bins3d");
  il->add_option("dump", a->dump, "LIGGGHTS dump file, e.g. DECK/final.dump")->required();
  il->add_option("--deck", a->deck, "The exported deck folder (its types.json names the materials)")->required();
  il->add_option("-o,--output", a->out, "Sphere table CSV (particle,material,x,y,z,r)")->required();
  il->callback([&action, a] {
    action = [a] {
      require_output_folder(a->out);
      const auto spheres = dem::read_liggghts_dump(a->dump, dem::read_deck_types(a->deck));
      std::string csv = std::string(state::kSpheresHeader) + "\n";
      for (const auto& d : spheres)
        csv += fmt::format("{},{},{:.9g},{:.9g},{:.9g},{:.9g}\n", d.id, d.material, d.sphere.centre.x(), d.sphere.centre.y(),
                           d.sphere.centre.z(), d.sphere.radius);
      write_file_atomic(a->out, csv);
      log::info("import liggghts: {} spheres → {}", spheres.size(), a->out);
      return 0;
    };
  });
}

}  // namespace pb::app
