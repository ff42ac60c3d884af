// powderbench bench shape — time per grain for the project's test grains.
#include <fmt/format.h>

#include <chrono>

#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/log.hpp"
#include "pb/shapegen/clump_builder.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"

#include <nlohmann/json.hpp>

namespace pb::app {
namespace {

int bench_shape(int triangles, const std::vector<int>& ns, const std::string& json_out) {
  using namespace pb::shapegen;
  nlohmann::json rows = nlohmann::json::array();
  fmt::print("{:<12} {:>9} {:>4} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "grain", "triangles", "N", "IoU", "V_ratio",
             "setup_s", "clump_s", "total_s");
  for (const auto& name : test_grain_names()) {
    for (int n : ns) {
      const auto t0 = std::chrono::steady_clock::now();
      TriMesh mesh = make_test_grain(name, triangles);
      scale_mesh(mesh, 1e-3);
      MeshReport report;
      validate_mesh(mesh, name, MeshLoadOptions{}, report);
      ClumpBuilder builder(mesh, ClumpOptions{});
      const Clump c = builder.build(n);
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print("{:<12} {:>9} {:>4} {:>8.4f} {:>8.4f} {:>8.2f} {:>8.2f} {:>8.2f}\n", name, mesh.faces.size(), n,
                 c.quality.iou, c.quality.volume_ratio, builder.setup_seconds(), c.seconds, total);
      rows.push_back({{"grain", name}, {"triangles", mesh.faces.size()}, {"n_spheres", n}, {"iou", c.quality.iou},
                      {"volume_ratio", c.quality.volume_ratio}, {"setup_seconds", builder.setup_seconds()},
                      {"clump_seconds", c.seconds}, {"total_seconds", total}});
    }
  }
  if (!json_out.empty()) write_file_atomic(json_out, rows.dump(2) + "\n");
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (speed targets live here, not in unit tests)");
  bench->require_subcommand(1);
  struct Args {
    int triangles = 60000;
    std::vector<int> spheres{10};
    std::string json;
  };
  auto a = std::make_shared<Args>();
  auto* shape = bench->add_subcommand("shape", "Time shapegen per grain (validation + set-up + clump) on the test grains");
  shape->add_option("--triangles", a->triangles, "Triangles per grain")->capture_default_str();
  shape->add_option("--spheres", a->spheres, "Sphere counts, comma separated")->delimiter(',')->capture_default_str();
  shape->add_option("--json", a->json, "Write the rows as JSON");
  shape->callback([&action, a] { action = [a] { return bench_shape(a->triangles, a->spheres, a->json); }; });
}

}  // namespace pb::app
