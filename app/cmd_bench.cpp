// powderbench bench shape — time per grain for the project's test grains.
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "commands.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/threads.hpp"
#include "pb/shapegen/clump_builder.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <csignal>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pb/lab/lab_tests.hpp"
#include "pb/dem/simulation.hpp"
#include "pb/imaging/image_analysis.hpp"
#include "pb/imaging/render.hpp"

namespace pb::app {
namespace {

/// Resident memory of this process [bytes] (Linux /proc/self/statm).
double resident_bytes() {
  std::ifstream in("/proc/self/statm");
  double pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * 4096.0;
}

/// The pour benchmark of data/bench/pour_10k.yaml, built in code: d = 1 mm spheres (or
/// 5-sphere clumps of the same element size), ρ = 1000, E = 25 MPa, ν = 0.25, e = 0.3,
/// μ = 0.5, μr = 0.05, a 30×16×60 mm box, dt = 20 % T_R; bodies start on a jittered
/// lattice near the floor so the bed settles quickly. surface_energy > 0: JKR contacts.
dem::Scenario pour_scenario(long bodies, bool clumps, double surface_energy = 0.0) {
  using namespace pb::dem;
  Scenario s;
  s.seed = 1;
  s.rayleigh_fraction = 0.2;
  s.duration = 1e9;
  const int m = s.materials.add(Material{"glass", 1000.0, 25e6 / 2.5, 0.25});
  Interaction in;
  in.restitution = 0.3;
  in.friction = 0.5;
  in.rolling_friction = 0.05;
  in.surface_energy = surface_energy;
  s.materials.set_interaction(m, m, in);
  const double r = 0.5e-3;
  if (clumps) {
    const double o = 0.6 * r;  // TAED-like 5-sphere clump: a centre and four satellites
    s.shapes.push_back(clump_shape("clump5", {{Eigen::Vector3d(0, 0, 0), r}, {Eigen::Vector3d(o, 0, 0), 0.8 * r},
                                              {Eigen::Vector3d(-o, 0, 0), 0.8 * r}, {Eigen::Vector3d(0, o, 0), 0.8 * r},
                                              {Eigen::Vector3d(0, 0, o), 0.8 * r}}));
  } else {
    s.shapes.push_back(sphere_shape("bead", r));
  }
  Wall box;
  box.kind = Wall::Kind::box;
  box.min = {0, 0, 0};
  box.max = {30e-3, 16e-3, 60e-3};
  box.material = m;
  s.walls.push_back(box);
  const double pitch = 2.05 * s.shapes[0].bounding_radius();
  const int nx = static_cast<int>((30e-3 - pitch) / pitch), ny = static_cast<int>((16e-3 - pitch) / pitch);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.02 * pitch, 0.02 * pitch);
  for (long k = 0; k < bodies; ++k) {
    const long layer = k / (nx * ny), in_layer = k % (nx * ny);
    Particle p;
    p.shape = 0;
    p.material = m;
    p.position = {pitch * (1 + in_layer % nx) + jitter(rng), pitch * (1 + in_layer / nx) + jitter(rng),
                  pitch * (0.6 + layer) + jitter(rng)};
    s.particles.push_back(p);
  }
  return s;
}

/// Busy-looping child processes for the lifetime of this object: the load of a browser, a
/// second calibration job or a neighbour on a shared node, started by the benchmark itself.
class BusyCores {
 public:
  explicit BusyCores(int n) {
    for (int k = 0; k < n; ++k) {
      const pid_t pid = ::fork();
      if (pid == 0)
        for (;;) asm volatile("" ::: "memory");  // a spinning core, until killed
      if (pid < 0) throw Error("bench: cannot start a busy process (fork failed)");
      pids_.push_back(pid);
    }
  }
  ~BusyCores() {
    for (pid_t pid : pids_) ::kill(pid, SIGKILL);
    for (pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
  }
  BusyCores(const BusyCores&) = delete;
  BusyCores& operator=(const BusyCores&) = delete;

 private:
  std::vector<pid_t> pids_;
};

/// The pour from insertion, as data/bench/pour_10k.yaml: the same bodies rained from a
/// factory over the top of the box at 0.5 m/s, instead of a lattice near the floor.
dem::Scenario whole_pour_scenario(long bodies, bool clumps, double surface_energy) {
  dem::Scenario s = pour_scenario(0, clumps, surface_energy);
  dem::Factory f;
  f.count = bodies;
  f.region_min = {0.5e-3, 0.5e-3, 20e-3};
  f.region_max = {29.5e-3, 15.5e-3, 59e-3};
  f.velocity = {0, 0, -0.5};
  s.factories.push_back(f);
  return s;
}

struct PourArgs {
  long spheres = 10000;
  long clumps = 0;
  double settle = 0.05;
  long steps = 2000;
  int repeat = 3;
  std::vector<int> threads{1, 2};
  int busy = 0;
  double surface_energy = 0.0;
  bool whole = false;
  std::string normal = "substeps";  // Scenario::substep_normal
  std::string bed, json;
  /// The benchmark's scenario with the chosen normal integration.
  dem::Scenario with_normal(dem::Scenario s) const {
    s.substep_normal = normal == "substeps";
    return s;
  }
};

/// "10000 spheres (d = 1 mm)" or "2000 5-sphere clumps", for the first line of a pour bench.
std::string pour_bodies(const PourArgs& a) {
  return a.clumps > 0 ? fmt::format("{} 5-sphere clumps", a.clumps) : fmt::format("{} spheres (d = 1 mm)", a.spheres);
}
std::string busy_note(const PourArgs& a) {
  return fmt::format(", normal integration: {}", a.normal) +
         (a.busy ? fmt::format(", {} busy process(es) running", a.busy) : "");
}

/// A cache line's round trip between two cores, measured in a child process: its two
/// threads' allocations would otherwise change where this process' later arrays lie, which
/// moved the two-thread settled bed by up to 15 % here (docs/dem.md, stop 28).
std::optional<double> round_trip_in_child() {
  int fd[2];
  if (::pipe(fd) != 0) return std::nullopt;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const double ns = core_round_trip_ns().value_or(-1.0);
    [[maybe_unused]] const auto written = ::write(fd[1], &ns, sizeof(ns));
    ::_exit(0);
  }
  ::close(fd[1]);
  double ns = -1.0;
  if (pid > 0) {
    pollfd ready{fd[0], POLLIN, 0};
    if (::poll(&ready, 1, 2000) != 1 || ::read(fd[0], &ns, sizeof(ns)) != sizeof(ns)) ns = -1.0;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  ::close(fd[0]);
  return ns > 0.0 ? std::optional<double>(ns) : std::nullopt;
}

/// Measures and prints a cache line's round trip between two cores (before any busy process
/// starts): the machine's figure that bounds what the two-thread rows can gain.
std::optional<double> print_core_round_trip() {
  const std::optional<double> ns = round_trip_in_child();
  if (ns) fmt::print("a cache line's round trip between two cores: {:.0f} ns (two threads gain less as it grows)\n", *ns);
  else fmt::print("a cache line's round trip between two cores: not measured (fewer than two cores, or one held)\n");
  return ns;
}
nlohmann::json round_trip_json(const std::optional<double>& ns) { return ns ? nlohmann::json(*ns) : nlohmann::json(nullptr); }

/// The surface energies each thread count times: 0 (the baseline, in the same run) and
/// --surface-energy if given.
std::vector<double> pour_gammas(const PourArgs& a) {
  std::vector<double> g{0.0};
  if (a.surface_energy > 0) g.push_back(a.surface_energy);
  return g;
}

/// --whole: each thread count pours from insertion for --steps steps, once, timed whole
/// (with --surface-energy: without and then with JKR contacts).
int bench_whole_pour(const PourArgs& a) {
  const bool clumps = a.clumps > 0;
  const long bodies = clumps ? a.clumps : a.spheres;
  fmt::print("pour from insertion: {} rained into the box, {} steps timed whole{}\n", pour_bodies(a), a.steps, busy_note(a));
  const std::optional<double> round_trip = print_core_round_trip();
  fmt::print("{:>8} {:>10} {:>12} {:>14} {:>10}\n", "threads", "bodies", "wall_s", "sphere-steps/s", "speed-up");
  const BusyCores busy(a.busy);
  nlohmann::json rows = nlohmann::json::array();
  double base = 0.0;
  for (int th : a.threads) {
    double hertz_wall = 0.0;
    for (double gamma : pour_gammas(a)) {
      omp_set_num_threads(th);
      dem::Simulation sim(a.with_normal(whole_pour_scenario(bodies, clumps, gamma)));
      const auto t0 = std::chrono::steady_clock::now();
      for (long k = 0; k < a.steps; ++k) sim.step();
      const double element_steps = sim.stats().element_steps;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (base == 0.0) base = wall;
      if (gamma == 0.0) hertz_wall = wall;
      const double fewer = static_cast<double>(sim.stats().steps_on_fewer_threads) / sim.stats().steps;
      fmt::print("{:>8} {:>10} {:>12.2f} {:>14.3g} {:>9.2f}x   ({:.0f} % of the steps on fewer threads, {} neighbour "
                 "builds)\n", th, sim.bodies().size(), wall, element_steps / wall, base / wall, 100 * fewer,
                 sim.stats().neighbour_builds);
      if (gamma > 0.0)
        fmt::print("{:>8} JKR, surface energy {:.3g} J/m2: {:.2f}x the non-cohesive pour's wall time above ({} contacts "
                   "at the end)\n", "", gamma, wall / hertz_wall, sim.contact_count());
      rows.push_back({{"threads", th}, {"bodies", sim.bodies().size()}, {"steps", a.steps}, {"wall_seconds", wall},
                      {"sphere_steps_per_s", element_steps / wall}, {"busy_processes", a.busy},
                      {"speed_up_over_first_row", base / wall}, {"fraction_of_steps_on_fewer_threads", fewer},
                      {"neighbour_builds", sim.stats().neighbour_builds}, {"surface_energy", gamma},
                      {"wall_over_non_cohesive", wall / hertz_wall}});
    }
  }
  if (!a.json.empty())
    write_file_atomic(a.json, nlohmann::json{{"units", {{"wall_seconds", "s"}, {"sphere_steps_per_s", "1/s"}, {"core_round_trip_ns", "ns"}}},
                                             {"core_round_trip_ns", round_trip_json(round_trip)},
                                             {"rows", rows}}.dump(2) + "\n");
  return 0;
}

int bench_pour(const PourArgs& a) {
  const bool clumps = a.clumps > 0;
  const long bodies = clumps ? a.clumps : a.spheres;
  if (a.whole) return bench_whole_pour(a);
  fmt::print("pour: {}, settle {:.3g} s, then the best of {} x {} timed steps{}\n", pour_bodies(a), a.settle, a.repeat,
             a.steps, busy_note(a));
  const std::optional<double> round_trip = print_core_round_trip();
  const BusyCores busy(a.busy);
  // Sleeping OpenMP threads wake in ~25 µs per parallel region instead of ~3 µs spinning:
  // multi-thread rows then measure the wake-ups (scripts/test.sh sets PASSIVE for tests).
  if (const char* policy = std::getenv("OMP_WAIT_POLICY"); policy && std::string(policy) == "PASSIVE")
    fmt::print("note: OMP_WAIT_POLICY=PASSIVE slows the multi-thread rows; unset it to time them\n");
  fmt::print("{:>8} {:>10} {:>10} {:>14} {:>14} {:>12}\n", "threads", "spheres", "contacts", "steps/s",
             "sphere-steps/s", "B/sphere");
  double base = 0.0;
  nlohmann::json rows = nlohmann::json::array();
  // With --surface-energy, each thread count times the non-cohesive bed first: the baseline
  // the JKR rate is compared with, measured in the same run.
  for (int th : a.threads) {
    double hertz_rate = 0.0;
    for (double gamma : pour_gammas(a)) {
      omp_set_num_threads(th);
      const double rss0 = resident_bytes();
      dem::Simulation sim(a.with_normal(pour_scenario(bodies, clumps, gamma)));
      if (!a.bed.empty() && std::filesystem::exists(a.bed) && gamma == 0.0) {
        sim.load_checkpoint(a.bed);  // the settled bed of an earlier run with the same --spheres/--clumps
      } else {
        sim.run_until(a.settle);
        if (!a.bed.empty() && gamma == 0.0) sim.save_checkpoint(a.bed);
      }
      const double bytes = (resident_bytes() - rss0) / sim.elements().size();
      const long builds0 = sim.stats().neighbour_builds, steps0 = sim.stats().steps, fewer0 = sim.stats().steps_on_fewer_threads;
      const double sphere_steps = a.steps * static_cast<double>(sim.elements().size());  // per block
      std::vector<double> rates;  // sphere-steps/s of each block
      for (int rep = 0; rep < a.repeat; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        for (long k = 0; k < a.steps; ++k) sim.step();
        rates.push_back(sphere_steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      const double fewer = static_cast<double>(sim.stats().steps_on_fewer_threads - fewer0) / std::max(1L, sim.stats().steps - steps0);
      const double rate = *std::max_element(rates.begin(), rates.end());
      const double slowest = *std::min_element(rates.begin(), rates.end());
      if (base == 0.0) base = rate;
      if (gamma == 0.0) hertz_rate = rate;
      fmt::print("{:>8} {:>10} {:>10} {:>14.0f} {:>14.3g} {:>12.0f}   ({:.2f}x the first row; slowest block {:.3g})\n", th,
                 sim.elements().size(), sim.contact_count(), rate / sim.elements().size(), rate, bytes, rate / base, slowest);
      if (gamma > 0.0)
        fmt::print("{:>8} JKR, surface energy {:.3g} J/m2: {:.2f}x the non-cohesive rate above ({} bonded contacts)\n", "",
                   gamma, rate / hertz_rate, sim.contact_count());
      std::string blocks;
      for (double r : rates) blocks += fmt::format(" {:.3g}", r);
      fmt::print("{:>8} blocks (sphere-steps/s):{}\n", "", blocks);
      const long builds = sim.stats().neighbour_builds - builds0;
      if (fewer > 0) fmt::print("{:>8} {:.0f} % of the steps on fewer threads (another process held a core)\n", "", 100 * fewer);
      fmt::print("{:>8} {} listed pairs ({:.2f} per sphere), a neighbour-list build every {:.0f} steps\n", "",
                 sim.neighbour_pairs(), static_cast<double>(sim.neighbour_pairs()) / sim.elements().size(),
                 builds > 0 ? static_cast<double>(a.steps * a.repeat) / builds : 0.0);
      rows.push_back({{"threads", th}, {"spheres", sim.elements().size()}, {"contacts", sim.contact_count()},
                      {"sphere_steps_per_s", rate}, {"slowest_block_sphere_steps_per_s", slowest},
                      {"bytes_per_sphere", bytes}, {"neighbour_pairs", sim.neighbour_pairs()},
                      {"fraction_of_steps_on_fewer_threads", fewer}, {"surface_energy", gamma},
                      {"rate_over_non_cohesive", rate / hertz_rate}});
    }
  }
  if (!a.json.empty())
    write_file_atomic(a.json, nlohmann::json{{"units", {{"sphere_steps_per_s", "1/s"}, {"slowest_block_sphere_steps_per_s", "1/s"},
                                                        {"surface_energy", "J/m2"},
                                                        {"bytes_per_sphere", "B"}, {"core_round_trip_ns", "ns"}}},
                                             {"core_round_trip_ns", round_trip_json(round_trip)},
                                             {"rows", rows}}.dump(2) + "\n");
  return 0;
}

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
  if (!json_out.empty())
    write_file_atomic(json_out, nlohmann::json{{"units", {{"seconds", "s"}, {"iou", "1"}}}, {"rows", rows}}.dump(2) + "\n");
  return 0;
}

/// Random element spheres of two materials filling a 191 × 16 × 200 mm heap box.
imaging::SphereTable random_heap_spheres(long n) {
  imaging::SphereTable t;
  t.materials = {"BP", "TAED"};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0, 0.191), uy(0, 0.016), uz(0, 0.2), ur(0.2e-3, 0.5e-3);
  for (long i = 0; i < n; ++i)
    t.spheres.push_back({i, static_cast<int>(i % 2), Eigen::Vector3d(ux(rng), uy(rng), uz(rng)), ur(rng)});
  return t;
}

int bench_render(long spheres, int width, int height, int analyse_side, const std::string& json_out) {
  using namespace pb::imaging;
  const SphereTable table = random_heap_spheres(spheres);
  auto seconds_since = [](auto t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  RenderOptions o;
  o.width = width;
  o.height = height;
  o.colours = {{"BP", {242, 242, 242}}, {"TAED", {31, 79, 209}}};
  nlohmann::json rows = nlohmann::json::array();
  fmt::print("{:<28} {:>10} {:>12} {:>10}\n", "case", "spheres", "image", "seconds");
  for (auto mode : {RenderMode::id, RenderMode::shaded}) {
    o.mode = mode;
    const auto t0 = std::chrono::steady_clock::now();
    const RenderResult r = render_spheres(table, o);
    const double sec = seconds_since(t0);
    const std::string name = mode == RenderMode::id ? "render id" : "render shaded";
    fmt::print("{:<28} {:>10} {:>5}x{:<6} {:>10.2f}   (GL {:.2f} s)\n", name, r.spheres_drawn, width, height, sec, r.gl_seconds);
    rows.push_back({{"case", name}, {"spheres", r.spheres_drawn}, {"width", width}, {"height", height}, {"seconds", sec},
                    {"gl_seconds", r.gl_seconds}});
  }
  // Analysis of an analyse_side² ID render of the same spheres.
  o.mode = RenderMode::id;
  o.width = o.height = analyse_side;
  const RenderResult big = render_spheres(table, o);
  ImageAnalysisOptions a;
  a.classify.materials = o.colours;
  a.bins.px_per_mm = big.mapping.px_per_m * 1e-3;
  a.bins.bin_mm = 10;
  a.particle_mm = {{"*", 0.7}};
  const auto t0 = std::chrono::steady_clock::now();
  const ImageAnalysis res = analyse_image(big.image, a);
  const double sec = seconds_since(t0);
  fmt::print("{:<28} {:>10} {:>5}x{:<6} {:>10.2f}   ({} bins used)\n", "image analyse (10 mm bins)", "", analyse_side,
             analyse_side, sec, res.report["bins_used"].get<long>());
  rows.push_back({{"case", "image analyse"}, {"width", analyse_side}, {"height", analyse_side}, {"seconds", sec},
                  {"bins_used", res.report["bins_used"]}});
  if (!json_out.empty())
    write_file_atomic(json_out, nlohmann::json{{"units", {{"seconds", "s"}, {"width", "px"}, {"height", "px"}}}, {"rows", rows}}.dump(2) + "\n");
  return 0;
}

struct HeapArgs {
  std::string config = "data/lab/heap_taed_scale2.yaml", out = "bench_heap_out", json;
  double scale = 0.0;     ///< > 0: overrides heap.scale (the same feed mass: 8× the clumps at 1 than at 2)
  double max_time = 0.0;  ///< > 0: overrides heap.max_time (a partial run: its rate, how far it got)
  bool resume = false;    ///< continue from the output folder's checkpoint (hours-long full-size runs)
};

int bench_heap(const HeapArgs& a) {
  if (!std::filesystem::exists(a.config))
    throw Error(fmt::format("bench heap: {}: no such config (run from the repository root or give --config)", a.config));
  lab::RunControl rc;
  rc.out_dir = a.out;
  rc.progress = lab::progress_printer();
  rc.resume = a.resume;
  lab::ParameterSet params;
  if (a.scale > 0) params.set("heap.scale", a.scale);
  if (a.max_time > 0) params.set("heap.max_time", a.max_time);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = lab::run_lab(lab::load_lab_config(a.config, "heap"), params, rc);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool settled = r.value("settled", false);
  // A resumed run reports all of its steps' wall time, the earlier pieces' too.
  const double wall = a.resume ? r["run"]["wall_seconds"].get<double>() : sec;
  fmt::print("heap {}{}: {} particles, {} spheres, {:.3f} s of process in {:.0f} s wall ({:.2f} h{}) on {} threads, "
             "{:.3g} sphere-steps/s; angle of repose {:.1f}° (fit {:.1f}°), bulk density {:.0f} kg/m³{}\n",
             a.config, a.scale > 0 ? fmt::format(" at scale {}", a.scale) : "", r["run"]["particles"].get<long>(),
             r["run"]["spheres"].get<long>(), r["run"]["time"].get<double>(), wall, wall / 3600,
             a.resume ? fmt::format("; {:.0f} s since this resume", sec) : "",
             r["run"]["threads"].get<int>(), r["run"]["sphere_steps_per_s"].get<double>(),
             r["angle_of_repose_deg"].get<double>(), r["angle_of_repose_fit_deg"].get<double>(),
             r["bulk_density"].get<double>(), settled ? "" : " (PARTIAL: stopped before the heap settled)");
  if (!a.json.empty()) {
    nlohmann::json j = {{"config", a.config}, {"wall_seconds", wall}, {"settled", settled}, {"result", r},
                        {"units", {{"wall_seconds", "s"}}}};
    write_file_atomic(a.json, j.dump(2) + "\n");
  }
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

  auto p = std::make_shared<PourArgs>();
  auto* pour = bench->add_subcommand("pour", "DEM throughput (sphere-steps/s) on a settled bed in a 30x16x60 mm box, or (--whole) over the pour from insertion; --busy N adds competing load");
  pour->add_option("--spheres", p->spheres, "Number of d = 1 mm spheres")->capture_default_str();
  pour->add_option("--clumps", p->clumps, "Use this many 5-sphere clumps instead of spheres")->capture_default_str();
  pour->add_option("--settle", p->settle, "Simulated settling time before timing [s]")->capture_default_str();
  pour->add_option("--steps", p->steps, "Timed steps")->capture_default_str();
  pour->add_option("--threads", p->threads, "Thread counts to time, comma separated")->delimiter(',')->capture_default_str();
  pour->add_option("--repeat", p->repeat, "Timed blocks of --steps per thread count; the fastest is reported "
                                          "(the slowest too: shared machines vary)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  pour->add_option("--bed", p->bed, "Checkpoint of the settled bed: loaded if it exists (skips the settling), "
                                    "else written after settling");
  pour->add_option("--busy", p->busy, "Start this many busy-looping processes for the whole benchmark (a shared "
                                      "machine: 1 on a 2-core machine is 'another process holds a core')")
      ->check(CLI::Range(0, 256))->capture_default_str();
  pour->add_flag("--whole", p->whole, "Time the pour from insertion (a factory rains the bodies in) for --steps steps, "
                                      "once per thread count, instead of blocks on a settled bed (35000 steps: to rest)");
  pour->add_option("--surface-energy", p->surface_energy, "JKR surface energy [J/m2]: each thread count times the "
                                                          "non-cohesive bed (or, with --whole, pour), then the same with JKR contacts")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  pour->add_option("--normal-integration", p->normal, "Normal contacts: substeps (the default: the normal motion "
                   "sub-stepped over each step) or verlet (one force evaluation per step)")
      ->check(CLI::IsMember({"substeps", "verlet"}))
      ->capture_default_str();
  pour->add_option("--json", p->json, "Write the rows as JSON");
  struct RenderArgs {
    long spheres = 1000000;
    int width = 1920, height = 1080, analyse = 4000;
    std::string json;
  };
  auto r = std::make_shared<RenderArgs>();
  auto* render = bench->add_subcommand("render", "Time off-screen rendering (id and shaded) and the pixel-bin analysis");
  render->add_option("--spheres", r->spheres, "Random spheres in a 191x16x200 mm box")->capture_default_str();
  render->add_option("--width", r->width, "Render width [px]")->check(CLI::Range(1, 16384))->capture_default_str();
  render->add_option("--height", r->height, "Render height [px]")->check(CLI::Range(1, 16384))->capture_default_str();
  render->add_option("--analyse-size", r->analyse, "Side of the square image analysed [px]")
      ->check(CLI::Range(16, 16384))->capture_default_str();
  render->add_option("--json", r->json, "Write the rows as JSON");
  render->callback([&action, r] { action = [r] { return bench_render(r->spheres, r->width, r->height, r->analyse, r->json); }; });

  auto h = std::make_shared<HeapArgs>();
  auto* heap = bench->add_subcommand("heap", "Time a whole heap test: by default the study's fastest case, 6,000 five-sphere "
                                             "TAED clumps at size scale 2 in the full 191 x 16 x 200 mm box (Table 6.1)");
  heap->add_option("--config", h->config, "Heap config")->capture_default_str();
  heap->add_option("-o,--out", h->out, "Output folder")->capture_default_str();
  heap->add_option("--scale", h->scale, "Size scale of the particles (overrides heap.scale; the feed mass stays: "
                                       "--scale 1 is the study's full-size case, 8x the clumps of scale 2)")
      ->check(CLI::PositiveNumber);
  heap->add_option("--max-time", h->max_time, "Stop after this much process time [s] (overrides heap.max_time): a "
                                              "partial run, reported as such with its rate")
      ->check(CLI::PositiveNumber);
  heap->add_flag("--resume", h->resume, "Continue the run in the output folder from its checkpoint (written every "
                                       "0.05 s of process), bit for bit; the wall time reported is the whole run's");
  heap->add_option("--json", h->json, "Write the timing and the result as JSON");
  heap->callback([&action, h] { action = [h] { return bench_heap(*h); }; });

  pour->callback([&action, p] {
    action = [p] {
      return bench_pour(*p);
    };
  });
}

}  // namespace pb::app
