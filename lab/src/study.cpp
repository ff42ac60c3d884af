// The study's case studies: variants × replicates of heap (and vibration) runs, then a
// report setting our numbers beside the thesis'.
#include "pb/lab/study.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "pb/core/atomic_file.hpp"
#include "pb/core/config_node.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/plot.hpp"
#include "pb/lab/lab_config.hpp"
#include "pb/lab/lab_tests.hpp"
#include "pb/lab/parameter_set.hpp"
#include "lab_common.hpp"

namespace pb::lab {
namespace {

struct Vibration {
  double amplitude = 0.006, frequency = 8, duration = 10, quick_duration = 1;
};

struct Variant {
  std::string name, label;
  std::filesystem::path config, quick_config;
  ParameterSet set;  ///< overrides of the config (lab ParameterSet paths)
  std::optional<Vibration> vibrate;
};

struct Comparison {
  std::string label, variant, ours, thesis_key;
  std::string reduction_from;  ///< a variant: ours is 1 − (variant's value)/(that variant's value)
  std::string reference_ours;  ///< the path in reduction_from's report (default: ours)
  double thesis = 0;
  std::string ref;
};

struct Case {
  std::string title, chapter;
  std::filesystem::path thesis_file;
  std::vector<Variant> variants;
  std::vector<Comparison> compare;
  std::vector<std::string> notes;
};

const Variant* find_variant(const Case& c, const std::string& name) {
  for (const auto& v : c.variants)
    if (v.name == name) return &v;
  return nullptr;
}

Case read_case(const std::filesystem::path& file) {
  const ConfigNode root(read_config_file(file), file.string(), "", file.parent_path());
  root.allow({"title", "chapter", "thesis", "variants", "compare", "notes"});
  Case c;
  c.title = root.text("title");
  c.chapter = root.text("chapter");
  c.thesis_file = root.file_path("thesis");
  for (const auto& n : root.list("notes")) c.notes.push_back(n.as_text());
  for (const auto& v : root.list("variants")) {
    v.allow({"name", "label", "config", "quick_config", "set", "vibrate"});
    Variant var;
    var.name = v.text("name");
    var.label = v.text("label", var.name);
    var.config = v.file_path("config");
    var.quick_config = v.has("quick_config") ? v.file_path("quick_config") : var.config;
    for (const auto& [path, value] : v.sub("set").entries()) {
      try {
        if (value.is_number()) var.set.set(path, value.as_number());
        else var.set.set(path, ParameterValue(value.as_text()));
      } catch (const Error& e) {
        v.fail("set", e.what());
      }
    }
    if (v.has("vibrate")) {
      const ConfigNode vb = v.sub("vibrate");
      vb.allow({"amplitude", "frequency", "duration", "quick_duration"});
      Vibration vib;
      vib.amplitude = vb.positive("amplitude", vib.amplitude);
      vib.frequency = vb.positive("frequency", vib.frequency);
      vib.duration = vb.positive("duration", vib.duration);
      vib.quick_duration = vb.positive("quick_duration", std::min(vib.quick_duration, vib.duration));
      var.vibrate = vib;
    }
    if (find_variant(c, var.name)) v.fail("name", fmt::format("variant '{}' is listed twice", var.name));
    c.variants.push_back(var);
  }
  if (c.variants.empty()) root.fail("variants", "list at least one variant");

  const ConfigNode thesis(read_config_file(c.thesis_file), c.thesis_file.string());
  const ConfigNode chapter = thesis.need(c.chapter);
  for (const auto& e : root.list("compare")) {
    e.allow({"label", "variant", "ours", "thesis", "reduction_from", "reference_ours"});
    Comparison k;
    k.label = e.text("label");
    k.variant = e.text("variant");
    k.ours = e.text("ours");
    k.thesis_key = e.text("thesis");
    const Variant* var = find_variant(c, k.variant);
    if (!var) e.fail("variant", fmt::format("'{}' is not one of the variants", k.variant));
    k.reduction_from = e.text("reduction_from", "");
    k.reference_ours = e.text("reference_ours", k.ours);
    if (!k.reduction_from.empty() && !find_variant(c, k.reduction_from))
      e.fail("reduction_from", fmt::format("'{}' is not one of the variants", k.reduction_from));
    const bool vibrated = k.ours.rfind("vibrated.", 0) == 0;
    if (!vibrated && k.ours.rfind("heap.", 0) != 0) e.fail("ours", "must start with heap. or vibrated.");
    if (vibrated && !var->vibrate) e.fail("ours", fmt::format("variant '{}' has no vibrate step", k.variant));
    const ConfigNode t = chapter.need(k.thesis_key);
    t.allow({"value", "ref"});
    k.thesis = t.number("value");
    k.ref = t.text("ref", "");
    c.compare.push_back(k);
  }
  return c;
}

/// The vibrate test continuing from a heap run's final state, in the heap's box.
LabConfig vibrate_config(const LabConfig& heap, const std::filesystem::path& heap_dir, const Vibration& v, bool quick) {
  const nlohmann::json& h = heap.section.json();
  nlohmann::json s = {{"from", (heap_dir / "particles_final.csv").string()},
                      {"box", h.at("box")},
                      {"amplitude", v.amplitude},
                      {"frequency", v.frequency},
                      {"duration", quick ? v.quick_duration : v.duration}};
  s["snapshots"] = {s["duration"]};
  if (h.contains("scale")) s["scale"] = h["scale"];
  if (h.contains("segregation")) s["segregation"] = h["segregation"];
  return make_lab_config("vibrate", heap.scenario, s);
}

/// heap.scale as run: the variant's override, else the config's (1 when absent).
double scale_of(const LabConfig& cfg, const ParameterSet& set) {
  if (const ParameterValue* s = set.find("heap.scale"); s && std::holds_alternative<double>(*s)) return std::get<double>(*s);
  return cfg.section.json().value("scale", 1.0);
}

struct Stat {
  double mean = NAN, std = NAN;
  bool found = false;
};

Stat stat_of(const nlohmann::json& summary, const std::string& path) {
  Stat s;
  if (summary.at("mean").contains(path)) {
    s.mean = summary["mean"][path].get<double>();
    s.std = summary["std"][path].get<double>();
    s.found = true;
  }
  return s;
}

std::string fmt_value(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "—"; }

std::string markdown(const Case& c, const StudyOptions& o, const nlohmann::json& study) {
  std::ostringstream md;
  md << "# " << c.title << "\n\n";
  md << fmt::format("Made by `powderbench study {}{} --replicates {}` ({} mode); every number below is from "
                    "that run. Thesis values: `{}`.\n\n",
                    c.chapter, o.quick ? " --quick" : "", o.replicates, o.quick ? "quick" : "full",
                    c.thesis_file.filename().string());
  md << "## Runs\n\n| variant | config | scale | particles | heap wall time [s] | vibration wall time [s] |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& v : study.at("variants")) {
    md << fmt::format("| {} | `{}` | {} | {} | {} | {} |\n", v.at("label").get<std::string>(),
                      v.at("config").get<std::string>(), fmt_value(v.at("scale").get<double>()),
                      fmt_value(v.at("particles").get<double>()), fmt_value(v.at("heap_wall_seconds").get<double>()),
                      v.contains("vibrate_wall_seconds") ? fmt_value(v["vibrate_wall_seconds"].get<double>()) : "—");
  }
  // The team the runs had: --threads, else OpenMP's default (OMP_NUM_THREADS or the cores
  // this process may use).
  const int threads = o.run.threads > 0 ? o.run.threads : omp_get_max_threads();
  md << fmt::format("\nWall times are means per replicate on this machine ({} thread{}); total {:.0f} s.\n\n",
                    threads, threads == 1 ? "" : "s", study.at("wall_seconds").get<double>());
  if (const int n = study.at("resumed_runs").get<int>(); n > 0)
    md << fmt::format("{} of the heaps resumed from their checkpoints (`--resume`): their wall times are their steps' "
                      "time over all their pieces, and the total is this last invocation's.\n\n", n);
  md << "## Ours and the thesis\n\n"
        "| quantity | variant | ours (mean ± std) | thesis | difference | source |\n|---|---|---|---|---|---|\n";
  for (const auto& r : study.at("comparison")) {
    const double ours = r.value("ours_mean", NAN), sd = r.value("ours_std", NAN), th = r.at("thesis").get<double>();
    const std::string diff = std::isfinite(ours) ? fmt::format("{:+.3g} ({:+.0f} %){}", ours - th, 100 * (ours - th) / th,
                                                              r.at("beyond_spread").get<bool>() ? " *" : "")
                                                 : "—";
    const std::string variant = r.at("reduction_from").get<std::string>().empty()
                                    ? r.at("variant").get<std::string>()
                                    : fmt::format("{} vs {}", r.at("variant").get<std::string>(),
                                                  r.at("reduction_from").get<std::string>());
    md << fmt::format("| {} | {} | {} ± {} | {} | {} | {} |\n", r.at("label").get<std::string>(), variant, fmt_value(ours), fmt_value(sd), fmt_value(th), diff,
                      r.at("ref").get<std::string>());
  }
  md << "\n`*`: ours and the thesis differ by more than twice the seed-to-seed spread.\n\n"
        "![ours against the thesis](comparison.png)\n\n";
  if (!c.notes.empty() || o.quick) {
    md << "## Notes\n\n";
    if (o.quick)
      md << "- Quick mode: each variant's `quick_config`, a heap far smaller than the study's, and a shortened "
            "vibration. The comparison shows the pipeline, not the study's values: segregation indices depend "
            "on the heap's size and the bins' particle counts.\n";
    for (const auto& n : c.notes) md << "- " << n << "\n";
  }
  return md.str();
}

void plot_comparison(const std::filesystem::path& path, const nlohmann::json& rows) {
  plot::Figure f;
  f.title = "Ours (mean, error bar = std over replicates) against the thesis";
  f.x_label = "row of the report's table";
  f.y_label = "value";
  plot::Series ours, thesis;
  ours.style = thesis.style = plot::Series::Style::points;
  ours.label = "ours";
  ours.colour = 2;
  thesis.label = "thesis";
  thesis.colour = 4;
  double x = 1;
  for (const auto& r : rows) {
    thesis.x.push_back(x), thesis.y.push_back(r.at("thesis").get<double>());
    const double m = r.value("ours_mean", NAN), s = r.value("ours_std", NAN);
    if (std::isfinite(m)) {
      ours.x.push_back(x), ours.y.push_back(m);
      ours.y_low.push_back(m - (std::isfinite(s) ? s : 0)), ours.y_high.push_back(m + (std::isfinite(s) ? s : 0));
    }
    x += 1;
  }
  f.series = {thesis, ours};
  plot::write_png(path, f);
}

}  // namespace

std::filesystem::path study_case_file(const std::string& name, const std::filesystem::path& source_dir) {
  if (name == "ch4" || name == "ch5" || name == "ch6" || name == "ch6_ep") {
    const auto f = source_dir / "data/study/cases" / (name + ".yaml");
    if (!std::filesystem::exists(f))
      throw Error(fmt::format("study {}: {}: no such case file (run from the repository root)", name, f.string()));
    return f;
  }
  if (!std::filesystem::exists(name)) throw Error(fmt::format("study: '{}' is not ch4, ch5, ch6, ch6_ep or a case file", name));
  return name;
}

nlohmann::json run_study(const std::filesystem::path& case_file, const StudyOptions& o) {
  require(o.dry_run || o.run.out_dir.has_value(), "study: give an output folder");
  require(o.replicates >= 1, "--replicates: must be at least 1");
  const Case c = read_case(case_file);
  const std::filesystem::path out = o.run.out_dir.value_or(".");
  if (!o.dry_run) std::filesystem::create_directories(out);
  // Every config read and checked before the first run.
  std::vector<LabConfig> configs;
  for (const auto& v : c.variants) {
    configs.push_back(load_lab_config(o.quick ? v.quick_config : v.config, "heap"));
    check_parameters(configs.back(), v.set);
  }

  if (o.dry_run) {
    for (std::size_t i = 0; i < c.variants.size(); ++i)
      log::info("study {}: {}: {} × {} replicate(s){}{}", c.chapter, c.variants[i].label, configs[i].file.string(),
                o.replicates, c.variants[i].set.empty() ? "" : ", set " + c.variants[i].set.to_json().dump(),
                c.variants[i].vibrate ? ", then vibrated" : "");
    return {{"dry_run", true}};
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const int total = static_cast<int>(c.variants.size()) * o.replicates;
  int done = 0, resumed = 0;
  double fresh_wall = 0;  // this invocation's runs from the start: the ETA's rate
  nlohmann::json variants = nlohmann::json::array();
  std::map<std::string, nlohmann::json> summaries;
  for (std::size_t i = 0; i < c.variants.size(); ++i) {
    const Variant& v = c.variants[i];
    const LabConfig& cfg = configs[i];
    std::vector<nlohmann::json> reps;
    double heap_wall = 0, vib_wall = 0;
    for (int k = 0; k < o.replicates; ++k) {
      ParameterSet p = v.set;
      p.set("seed", static_cast<double>(cfg.scenario.seed + k));
      RunControl rc = o.run;
      rc.out_dir = out / v.name / fmt::format("rep_{}", k);
      rc.resume = o.resume && has_lab_checkpoint(*rc.out_dir, "heap");
      const int fresh = done - resumed;
      log::info("study {}: {} replicate {}/{} (run {}/{}){}{}", c.chapter, v.label, k + 1, o.replicates, done + 1, total,
                rc.resume ? ", resumed from its checkpoint" : "",
                fresh > 0 ? fmt::format(", ETA ≤ {:.0f} s", fresh_wall / fresh * (total - done)) : "");
      const auto rep_start = Clock::now();
      nlohmann::json rep = {{"heap", run_lab(cfg, p, rc)}};
      // A resumed heap's time is its steps' time over all its pieces, as its report counts it.
      heap_wall += rc.resume ? rep["heap"]["run"]["wall_seconds"].get<double>()
                             : std::chrono::duration<double>(Clock::now() - rep_start).count();
      if (rc.resume) ++resumed;
      if (v.vibrate) {
        const auto ts = Clock::now();
        RunControl vr = rc;
        vr.resume = false;
        vr.out_dir = *rc.out_dir / "vibrate";
        const nlohmann::json vib = run_lab(vibrate_config(cfg, *rc.out_dir, *v.vibrate, o.quick), p, vr);
        vib_wall += std::chrono::duration<double>(Clock::now() - ts).count();
        if (vib.contains("segregation")) {
          rep["vibrated"] = vib["segregation"]["states"].back();
          rep["vibrated_time"] = vib["segregation"]["time"].back();
        }
      }
      if (!rc.resume) fresh_wall += std::chrono::duration<double>(Clock::now() - rep_start).count();
      reps.push_back(rep);
      ++done;
    }
    const nlohmann::json summary = summarise_replicates(reps);
    summaries[v.name] = summary;
    nlohmann::json entry = {{"name", v.name},
                            {"label", v.label},
                            {"config", std::filesystem::relative(o.quick ? v.quick_config : v.config,
                                                                 std::filesystem::current_path())
                                           .string()},
                            {"scale", scale_of(cfg, v.set)},
                            {"particles", stat_of(summary, "heap.run.inserted").mean},
                            {"heap_wall_seconds", heap_wall / o.replicates}};
    if (v.vibrate) entry["vibrate_wall_seconds"] = vib_wall / o.replicates;
    entry["summary"] = summary;
    variants.push_back(entry);
  }

  nlohmann::json rows = nlohmann::json::array();
  for (const auto& k : c.compare) {
    Stat s = stat_of(summaries.at(k.variant), k.ours);
    if (!k.reduction_from.empty()) {  // 1 − a/b, its spread from both relative spreads
      const Stat b = stat_of(summaries.at(k.reduction_from), k.reference_ours);
      const double ratio = s.mean / b.mean;
      s.found = s.found && b.found && b.mean != 0;
      s.std = std::abs(ratio) * std::hypot(s.std / s.mean, b.std / b.mean);
      s.mean = 1 - ratio;
    }
    nlohmann::json r = {{"label", k.label}, {"variant", k.variant}, {"ours_path", k.ours},
                        {"reduction_from", k.reduction_from},
                        {"thesis", k.thesis}, {"thesis_key", k.thesis_key}, {"ref", k.ref}};
    if (s.found) {
      r["ours_mean"] = s.mean;
      r["ours_std"] = s.std;
    } else {
      log::warn("study {}: '{}' of variant {} is in no run's report (e.g. a bin count too small); left empty",
                c.chapter, k.ours, k.variant);
    }
    r["beyond_spread"] = s.found && std::abs(s.mean - k.thesis) > 2 * s.std;
    rows.push_back(r);
  }
  nlohmann::json study = {{"title", c.title},
                          {"chapter", c.chapter},
                          {"mode", o.quick ? "quick" : "full"},
                          {"replicates", o.replicates},
                          {"resumed_runs", resumed},
                          {"variants", variants},
                          {"comparison", rows},
                          {"wall_seconds", std::chrono::duration<double>(Clock::now() - t0).count()},
                          {"units", {{"wall_seconds", "s"}, {"lengths", "m"}, {"CoV", "1"}}}};
  write_file_atomic(out / "study.json", study.dump(2) + "\n");
  plot_comparison(out / "comparison.png", rows);
  write_file_atomic(out / "report.md", markdown(c, o, study));
  log::info("study {}: report in {}", c.chapter, (out / "report.md").string());
  return study;
}

}  // namespace pb::lab
