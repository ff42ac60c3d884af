// The tests by name; replicates and sweeps are loops over run_lab.
#include "pb/lab/lab_tests.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "lab_plots.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/statistics.hpp"
#include "pb/lab/discharge.hpp"
#include "pb/lab/drop.hpp"
#include "pb/lab/drum.hpp"
#include "pb/lab/heap.hpp"
#include "pb/lab/pack.hpp"
#include "pb/lab/vibrate.hpp"

namespace pb::lab {

const std::vector<std::string>& lab_test_names() {
  static const std::vector<std::string> names = {"heap", "pack", "drop", "discharge", "vibrate", "drum"};
  return names;
}

namespace {

/// The config with `params` applied: scenario and section.
struct Prepared {
  dem::Scenario scenario;
  ConfigNode section;
};

Prepared prepare(const LabConfig& c, const ParameterSet& params) {
  Prepared p{c.scenario, c.section};
  params.apply(p.scenario);
  nlohmann::json section = c.section.json();
  if (section.is_null()) section = nlohmann::json::object();
  params.apply_section(section, c.kind);
  p.section = ConfigNode(section, c.section.file(), c.kind, c.section.dir());
  return p;
}

/// Reads the set-up and, if `run`, runs the test; the report JSON.
nlohmann::json dispatch(const LabConfig& c, const ParameterSet& params, const RunControl& rc, bool run) {
  const Prepared p = prepare(c, params);
  auto go = [&](auto&& read, auto&& exec) -> nlohmann::json {
    const auto setup = read(p.section, p.scenario);
    if (!run) return nullptr;
    return to_json(exec(p.scenario, setup, rc));
  };
  if (c.kind == "heap") return go(read_heap_setup, run_heap);
  if (c.kind == "pack") return go(read_pack_setup, run_pack);
  if (c.kind == "drop") return go(read_drop_setup, run_drop);
  if (c.kind == "discharge") return go(read_discharge_setup, run_discharge);
  if (c.kind == "vibrate") return go(read_vibrate_setup, run_vibrate);
  if (c.kind == "drum") return go(read_drum_setup, run_drum);
  throw Error(fmt::format("unknown lab test '{}' ({})", c.kind, fmt::join(lab_test_names(), ", ")));
}

void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, std::vector<double>>& out) {
  if (j.is_number() && !j.is_boolean()) {
    out[prefix].push_back(j.get<double>());
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  }
}

RunControl in_folder(const RunControl& rc, const std::string& sub) {
  RunControl r = rc;
  if (rc.out_dir) r.out_dir = *rc.out_dir / sub;
  return r;
}

}  // namespace

void check_parameters(const LabConfig& config, const ParameterSet& params) { dispatch(config, params, {}, false); }

nlohmann::json run_lab(const LabConfig& config, const ParameterSet& params, const RunControl& rc) {
  if (rc.out_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*rc.out_dir, ec);
    if (ec) throw Error(fmt::format("{}: cannot create output folder '{}': {}", config.kind, rc.out_dir->string(), ec.message()));
  }
  nlohmann::json r = dispatch(config, params, rc, true);
  r["config"] = config.file.string();
  r["parameters"] = params.to_json();
  if (rc.out_dir) write_file_atomic(*rc.out_dir / (config.kind + ".json"), r.dump(2) + "\n");
  return r;
}

nlohmann::json summarise_replicates(const std::vector<nlohmann::json>& runs) {
  std::map<std::string, std::vector<double>> values;
  for (const auto& r : runs) flatten(r, "", values);
  nlohmann::json mean = nlohmann::json::object(), stdev = nlohmann::json::object();
  for (const auto& [k, v] : values) {
    if (v.size() != runs.size()) continue;  // present in every run only
    const MeanSd s = mean_sd(v);
    mean[k] = s.mean;
    stdev[k] = s.sd;
  }
  return {{"replicates", runs.size()}, {"mean", mean}, {"std", stdev}};
}

nlohmann::json run_lab_replicates(const LabConfig& config, const ParameterSet& params, int replicates,
                                  const RunControl& rc) {
  if (replicates < 1) throw Error("--replicates: must be at least 1");
  if (replicates == 1) return run_lab(config, params, rc);
  const ParameterValue* seed = params.find("seed");  // set() checked it is an integer >= 0
  const unsigned long seed0 = seed ? static_cast<unsigned long>(std::get<double>(*seed)) : config.scenario.seed;
  std::vector<nlohmann::json> runs;
  for (int k = 0; k < replicates; ++k) {
    ParameterSet p = params;
    p.set("seed", static_cast<double>(seed0 + k));
    log::info("{}: replicate {}/{} (seed {})", config.kind, k + 1, replicates, seed0 + k);
    runs.push_back(run_lab(config, p, in_folder(rc, fmt::format("rep_{}", k))));
  }
  nlohmann::json summary = summarise_replicates(runs);
  summary["test"] = config.kind;
  summary["config"] = config.file.string();
  summary["parameters"] = params.to_json();
  summary["runs"] = runs;
  if (runs.front().contains("units")) summary["units"] = runs.front()["units"];
  if (rc.out_dir) {
    write_file_atomic(*rc.out_dir / (config.kind + "_replicates.json"), summary.dump(2) + "\n");
    plot_replicates(*rc.out_dir, config.kind, summary);
  }
  return summary;
}

nlohmann::json run_lab_sweep(const LabConfig& config, const std::vector<Sweep>& sweeps, const ParameterSet& base,
                             int replicates, const RunControl& rc) {
  if (sweeps.empty()) throw Error("--sweep: give at least one PATH=v1,v2,…");
  const auto grid = sweep_grid(sweeps, base);
  for (const auto& point : grid) check_parameters(config, point);  // every point, before the first run
  nlohmann::json rows = nlohmann::json::array();
  std::string csv;
  for (const auto& sw : sweeps) {  // a pair path's comma would split the column: `;` in the header
    std::string name = sw.path;
    std::replace(name.begin(), name.end(), ',', ';');
    csv += name + ",";
  }
  for (const auto& h : headline_quantities()) csv += fmt::format("{} [{}],", h.key, h.unit);
  for (const auto& h : headline_quantities()) csv += fmt::format("{}_std [{}],", h.key, h.unit);
  csv.back() = '\n';
  for (std::size_t k = 0; k < grid.size(); ++k) {
    log::info("{}: sweep point {}/{}: {}", config.kind, k + 1, grid.size(), grid[k].to_json().dump());
    const RunControl rk = in_folder(rc, fmt::format("sweep_{}", k));
    nlohmann::json r = run_lab_replicates(config, grid[k], replicates, rk);
    const nlohmann::json& values = r.contains("mean") ? r["mean"] : r;
    const nlohmann::json params = grid[k].to_json();
    for (const auto& sw : sweeps) csv += params[sw.path].dump() + ",";
    std::vector<std::string> cells;  // one per headline column, empty where the test has no such number
    const nlohmann::json* spread = r.contains("std") ? &r["std"] : nullptr;
    for (const nlohmann::json* table : {&values, spread})
      for (const auto& h : headline_quantities()) {
        const bool has = table && table->contains(h.key) && (*table)[h.key].is_number();
        cells.push_back(has ? fmt::format("{:.6g}", (*table)[h.key].get<double>()) : std::string());
      }
    csv += fmt::format("{}\n", fmt::join(cells, ","));
    rows.push_back({{"parameters", params}, {"result", r}, {"out", rk.out_dir ? rk.out_dir->string() : ""}});
  }
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& sw : sweeps) paths.push_back(sw.path);
  nlohmann::json j = {{"test", config.kind}, {"config", config.file.string()}, {"sweep", paths}, {"runs", rows}};
  const nlohmann::json& first = rows.front()["result"];
  const nlohmann::json& first_run = first.contains("runs") ? first["runs"].front() : first;
  if (first_run.contains("units")) j["units"] = first_run["units"];
  if (rc.out_dir) {
    write_file_atomic(*rc.out_dir / (config.kind + "_sweep.json"), j.dump(2) + "\n");
    write_file_atomic(*rc.out_dir / (config.kind + "_sweep.csv"), csv);
    plot_sweep(*rc.out_dir, config.kind, j);
  }
  return j;
}

}  // namespace pb::lab
