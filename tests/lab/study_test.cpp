// `study`: variants × replicates, overrides reaching the runs, the vibrate step, and the
// report's numbers being the runs' own.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>

#include "pb/core/error.hpp"
#include "pb/lab/run_control.hpp"
#include "pb/lab/study.hpp"
#include "support/bead_configs.hpp"
#include "support/temp_dir.hpp"

namespace pb::lab {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(test::read_text(p)); }

void write_case(const test::TempDir& dir, const std::string& thesis_key) {
  test::write_text(dir / "heap.yaml", test::kBinaryBeads2mm + test::kBinaryBeadHeap);
  test::write_text(dir / "thesis.yaml",
                   "demo:\n"
                   "  angle: {value: 20, ref: 'Table 0'}\n"
                   "  cut: {value: 0.4, ref: 'Fig. 0'}\n");
  test::write_text(dir / "case.yaml",
                   "title: a test case\n"
                   "chapter: demo\n"
                   "thesis: thesis.yaml\n"
                   "variants:\n"
                   "  - {name: a, config: heap.yaml, vibrate: {amplitude: 0.001, frequency: 5, duration: 0.02}}\n"
                   "  - {name: b, config: heap.yaml, set: {'interactions[*].rolling_friction': 0.3}}\n"
                   "compare:\n"
                   "  - {label: angle, variant: a, ours: heap.angle_of_repose_deg, thesis: " + thesis_key + "}\n"
                   "  - {label: cut, variant: b, reduction_from: a, ours: heap.segregation.whole.materials.blue.number.cov, thesis: cut}\n"
                   "  - {label: shaken, variant: a, ours: vibrated.whole.materials.blue.number.cov, thesis: cut}\n");
}

/// Two replicates per variant on `threads` threads, into dir/out.
StudyOptions two_replicates(const test::TempDir& dir, int threads, const char* out) {
  StudyOptions o;
  o.replicates = 2;
  o.run.threads = threads;
  o.run.out_dir = dir / out;
  return o;
}

TEST(Study, ReportHoldsTheRunsOwnNumbers) {
  test::TempDir dir;
  write_case(dir, "angle");
  const StudyOptions o = two_replicates(dir, 1, "out");
  const auto study = run_study(dir / "case.yaml", o);
  // The angle row: mean and population std of the two replicates' own heap.json.
  const double a0 = read_json(dir / "out/a/rep_0/heap.json")["angle_of_repose_deg"].get<double>();
  const double a1 = read_json(dir / "out/a/rep_1/heap.json")["angle_of_repose_deg"].get<double>();
  const auto& row = study["comparison"][0];
  EXPECT_NEAR(row["ours_mean"].get<double>(), 0.5 * (a0 + a1), 1e-12);
  EXPECT_NEAR(row["ours_std"].get<double>(), 0.5 * std::abs(a0 - a1), 1e-12);
  EXPECT_EQ(row["thesis"].get<double>(), 20.0);
  // The replicates are different seeds, and variant b ran with its override.
  EXPECT_NE(read_json(dir / "out/a/rep_0/heap.json")["seed"], read_json(dir / "out/a/rep_1/heap.json")["seed"]);
  EXPECT_EQ(read_json(dir / "out/b/rep_0/heap.json")["parameters"]["interactions[*].rolling_friction"].get<double>(), 0.3);
  // The reduction row is 1 − b/a of the replicate means.
  auto mean_cov = [&](const char* v) {
    double m = 0;
    for (int k = 0; k < 2; ++k)
      m += read_json(dir / fmt::format("out/{}/rep_{}/heap.json", v, k))["segregation"]["whole"]["materials"]["blue"]["number"]["cov"].get<double>() / 2;
    return m;
  };
  EXPECT_NEAR(study["comparison"][1]["ours_mean"].get<double>(), 1 - mean_cov("b") / mean_cov("a"), 1e-12);
  // The vibrated row comes from the vibrate step that followed each heap of variant a.
  double shaken = 0;
  for (int k = 0; k < 2; ++k)
    shaken += read_json(dir / fmt::format("out/a/rep_{}/vibrate/vibrate.json", k))["segregation"]["states"].back()["whole"]
                  ["materials"]["blue"]["number"]["cov"].get<double>() / 2;
  EXPECT_NEAR(study["comparison"][2]["ours_mean"].get<double>(), shaken, 1e-12);
  EXPECT_FALSE(std::filesystem::exists(dir / "out/b/rep_0/vibrate"));
  const std::string md = test::read_text(dir / "out/report.md");
  EXPECT_NE(md.find("| angle | a | "), std::string::npos) << md;
  EXPECT_NE(md.find("| cut | b vs a | "), std::string::npos) << md;
  EXPECT_TRUE(std::filesystem::exists(dir / "out/comparison.png"));
}

TEST(Study, AnInterruptedStudyResumesToTheSameReport) {
  test::TempDir dir;
  write_case(dir, "angle");
  const StudyOptions o = two_replicates(dir, 2, "whole");
  const auto whole = run_study(dir / "case.yaml", o);

  // The same study stopped in its second heap (variant a, replicate 1) after that heap's first
  // checkpoint: a finished heap and its vibration before it, variant b not started.
  std::atomic<bool> stop{false};
  StudyOptions cut = o;
  cut.run.out_dir = dir / "cut";
  cut.run.cancel = &stop;
  cut.run.progress_every = 0;  // a report at every check: the stop lands on the same step every time
  int heap = -1;
  double last = 1e9;
  cut.run.progress = [&](const Progress& p) {
    if (p.label != "heap") return;
    if (p.time < last) ++heap;
    last = p.time;
    if (heap == 1 && p.time >= 0.07) stop = true;
  };
  EXPECT_THROW(run_study(dir / "case.yaml", cut), Cancelled);
  ASSERT_TRUE(std::filesystem::exists(dir / "cut/a/rep_1/checkpoint.bin"));
  ASSERT_FALSE(std::filesystem::exists(dir / "cut/a/rep_1/heap.json"));
  ASSERT_FALSE(std::filesystem::exists(dir / "cut/b"));

  StudyOptions again = o;
  again.run.out_dir = dir / "cut";
  again.resume = true;
  const auto resumed = run_study(dir / "case.yaml", again);
  EXPECT_EQ(resumed["resumed_runs"].get<int>(), 2);
  // Every number of the report, and the interrupted heap's final state, as if never stopped.
  ASSERT_EQ(resumed["comparison"].size(), whole["comparison"].size());
  for (std::size_t i = 0; i < whole["comparison"].size(); ++i) {
    EXPECT_EQ(resumed["comparison"][i]["ours_mean"], whole["comparison"][i]["ours_mean"]) << i;
    EXPECT_EQ(resumed["comparison"][i]["ours_std"], whole["comparison"][i]["ours_std"]) << i;
  }
  for (const char* f : {"a/rep_1/particles_final.csv", "b/rep_1/particles_final.csv"})
    EXPECT_EQ(test::read_text(dir / "cut" / f), test::read_text(dir / "whole" / f)) << f;
  EXPECT_EQ(read_json(dir / "cut/a/rep_1/vibrate/vibrate.json")["segregation"],
            read_json(dir / "whole/a/rep_1/vibrate/vibrate.json")["segregation"]);
}

TEST(Study, AMissingThesisKeyIsNamedBeforeAnyRun) {
  test::TempDir dir;
  write_case(dir, "angel");
  StudyOptions o;
  o.run.out_dir = dir / "out";
  try {
    run_study(dir / "case.yaml", o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("angel"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out/a"));
}

}  // namespace
}  // namespace pb::lab
