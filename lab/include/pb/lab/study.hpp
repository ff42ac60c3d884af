#pragma once
/// `powderbench study ch4|ch5|ch6`: the study's case studies end to end. A case file
/// (data/study/cases/<chapter>.yaml) names variants — a heap config each, optionally then
/// vibrated — and the quantities to set beside the thesis' numbers
/// (data/study/thesis_results.yaml). Every variant runs for each replicate (seed, seed + 1, …);
/// the report gives ours (mean ± std over the replicates) | thesis | difference, with the
/// scale, particle counts and wall times.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pb/lab/run_control.hpp"

namespace pb::lab {

struct StudyOptions {
  bool quick = false;     ///< each variant's quick_config (a small heap) and quick vibration
  int replicates = 3;
  bool dry_run = false;   ///< read and check every config and override, run nothing
  /// Continue an interrupted study in run.out_dir: each replicate's heap with a checkpoint
  /// there resumes from it bit for bit (a finished one is only measured again), the others
  /// run from the start; vibrations rerun from their heap's final state.
  bool resume = false;
  RunControl run;         ///< out_dir is required: the runs, study.json, report.md, comparison.png
};

/// The case file for `name`: a path to a file, or ch4|ch5|ch6|ch6_ep in data/study/cases/.
std::filesystem::path study_case_file(const std::string& name, const std::filesystem::path& source_dir);

/// Runs the case and writes study.json, report.md and comparison.png into run.out_dir.
/// Errors (a bad case file, a missing thesis key, a failed run) name the file and key.
nlohmann::json run_study(const std::filesystem::path& case_file, const StudyOptions& options);

}  // namespace pb::lab
