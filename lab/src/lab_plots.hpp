#pragma once
// The PNG beside each lab result: the heap profile with its slopes, the outlet stream, the
// discharge curve, and sweeps and replicates of the headline quantities.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pb/lab/discharge.hpp"
#include "pb/lab/heap.hpp"

namespace pb::lab {

/// A lab test's headline number: its JSON key, unit and a label for axes and tables.
struct Headline {
  const char* key;
  const char* unit;
  const char* label;
};
const std::vector<Headline>& headline_quantities();

/// heap.png: the surface profile, each side's 10–90 % window, the study-method line and the
/// least-squares line with their angles; outlet.png: the outlet mass fraction per material
/// vs time (thesis Fig. 5.16), when anything left the funnel.
void plot_heap(const std::filesystem::path& dir, const HeapResult& r);

/// discharge.png: discharged mass vs time, the 20–80 % window and the steady-rate line.
void plot_discharge(const std::filesystem::path& dir, const DischargeResult& r);

/// <kind>_sweep_<key>.png per headline quantity: the value (mean ± std over replicates) vs
/// the first swept parameter, one series per value of the others. `sweep` as run_lab_sweep.
void plot_sweep(const std::filesystem::path& dir, const std::string& kind, const nlohmann::json& sweep);

/// <kind>_replicates.png: each headline quantity per seed, normalised by its mean, with the
/// mean ± std in the legend.
void plot_replicates(const std::filesystem::path& dir, const std::string& kind, const nlohmann::json& summary);

/// <dir>/cov_vs_time.png: per material the CoV of the front view, the front layer and the
/// whole heap (by number) against time, from vibrate's {time, states}.
void plot_segregation_vs_time(const std::filesystem::path& dir, const nlohmann::json& series);

}  // namespace pb::lab
