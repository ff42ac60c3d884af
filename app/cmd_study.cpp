// powderbench study ch4|ch5|ch6|CASE — the study's case studies end to end (docs/study.md).
#include <memory>

#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/lab/study.hpp"

namespace pb::app {

void add_study_command(CLI::App& app, Action& action) {
  struct Args {
    std::string name, out;
    bool quick = false, no_progress = false, dry_run = false, resume = false;
    int replicates = 3, threads = 0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "study", "The study's case studies: each variant's heap (and vibration) for every replicate, segregation "
               "indices set beside the thesis' numbers in report.md (ours | thesis | difference) with plots, scale, "
               "particle counts and wall times");
  cmd->add_option("case", a->name,
                  "ch4 (binary BP/TAED: clumps vs rolling friction, vibration), ch5 (ternary with coated EP), ch6 (size "
                  "scaling of the TAED heap), ch6_ep (round vs agglomerated EP), or a case file like "
                  "data/study/cases/ch4.yaml")
      ->required();
  cmd->add_flag("--quick", a->quick, "Each variant's small quick_config and a short vibration (minutes, not hours)");
  cmd->add_option("--replicates", a->replicates, "Runs per variant (seeds seed, seed + 1, …)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "OpenMP threads per run (0: the cores this process may use)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--no-progress", a->no_progress, "No progress line");
  cmd->add_flag("--dry-run", a->dry_run, "Read and check the case, its configs and overrides; run nothing");
  cmd->add_flag("--resume", a->resume,
                "Continue an interrupted study in its output folder: each heap with a checkpoint there resumes bit for "
                "bit (a finished one is only measured again), the rest run from the start; vibrations rerun");
  cmd->add_option("-o,--output", a->out, "Output folder (default: study_<case>)");
  cmd->callback([&action, a] {
    action = [a] {
      lab::StudyOptions o;
      o.quick = a->quick;
      o.replicates = a->replicates;
      o.dry_run = a->dry_run;
      o.resume = a->resume;
      o.run.threads = a->threads;
      if (!a->no_progress) o.run.progress = lab::progress_printer();
      const auto file = lab::study_case_file(a->name, std::filesystem::current_path());
      o.run.out_dir = a->out.empty() ? std::filesystem::path("study_" + file.stem().string()) : std::filesystem::path(a->out);
      lab::run_study(file, o);
      return 0;
    };
  });
}

}  // namespace pb::app
