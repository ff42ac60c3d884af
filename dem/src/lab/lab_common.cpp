#include "lab_common.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "pb/core/atomic_file.hpp"
#include "pb/core/csv.hpp"
#include "pb/core/error.hpp"
#include "pb/core/json_file.hpp"
#include "pb/core/log.hpp"
#include "pb/core/parse_numbers.hpp"
#include "pb/dem/run.hpp"

namespace pb::dem::lab {

// ---- config reader ----------------------------------------------------------------------
void Cfg::fail(const std::string& sub, const std::string& msg) const {
  throw Error(fmt::format("{}: {}: {}", file_, sub.empty() ? key_ : path(sub), msg));
}

void Cfg::allow(std::initializer_list<const char*> keys) const {
  if (!j_.is_object()) fail("", "must be a mapping");
  for (const auto& [k, v] : j_.items()) {
    bool ok = false;
    for (const char* a : keys) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : keys) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(k, fmt::format("unknown key (allowed here: {})", list));
    }
  }
}

double Cfg::number(const char* k) const {
  if (!has(k)) fail(k, "is required");
  if (!j_[k].is_number()) fail(k, fmt::format("must be a number (got {})", j_[k].dump()));
  const double v = j_[k].get<double>();
  if (!std::isfinite(v)) fail(k, "must be finite");
  return v;
}

double Cfg::positive(const char* k, double def) const {
  const double v = number(k, def);
  if (!(v > 0)) fail(k, fmt::format("must be > 0 (got {})", v));
  return v;
}

long Cfg::integer(const char* k, long def) const {
  const double v = number(k, static_cast<double>(def));
  if (v != std::floor(v)) fail(k, "must be an integer");
  return static_cast<long>(v);
}

std::string Cfg::text(const char* k) const {
  if (!has(k)) fail(k, "is required");
  if (!j_[k].is_string()) fail(k, "must be a string");
  return j_[k].get<std::string>();
}

Eigen::Vector3d Cfg::vec3(const char* k, const Eigen::Vector3d& def) const {
  if (!has(k)) return def;
  const auto& a = j_[k];
  if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
    fail(k, "must be a list of 3 numbers [x, y, z]");
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

std::vector<double> Cfg::numbers(const char* k) const {
  if (!has(k)) return {};
  const auto& a = j_[k];
  std::vector<double> v;
  if (a.is_number()) return {a.get<double>()};
  if (!a.is_array()) fail(k, "must be a number or a list of numbers");
  for (const auto& e : a) {
    if (!e.is_number()) fail(k, "must be a list of numbers");
    v.push_back(e.get<double>());
  }
  return v;
}

Cfg Cfg::sub(const char* k) const {
  if (!has(k)) return Cfg(nlohmann::json::object(), file_, path(k));
  if (!j_[k].is_object()) fail(k, "must be a mapping");
  return Cfg(j_[k], file_, path(k));
}

std::vector<Cfg> Cfg::list(const char* k) const {
  std::vector<Cfg> out;
  if (!has(k)) return out;
  if (!j_[k].is_array()) fail(k, "must be a list");
  for (std::size_t i = 0; i < j_[k].size(); ++i) out.emplace_back(j_[k][i], file_, fmt::format("{}[{}]", path(k), i));
  return out;
}

// ---- scenario helpers -------------------------------------------------------------------
LabConfig load_lab_config(const std::filesystem::path& path, const std::string& kind, const LabOptions& o) {
  std::string json;
  Scenario s = load_scenario(path, kind, &json);
  s.seed += static_cast<unsigned long>(o.seed_offset);
  if (o.rolling_friction) s.materials.set_rolling_friction_all(*o.rolling_friction);
  for (const auto& [name, file] : o.shape_files) {
    bool found = false;
    for (auto& sh : s.shapes)
      if (sh.name == name) sh = clump_shape(name, load_clump_file(file)), found = true;
    if (!found) throw Error(fmt::format("--sweep: the config has no shape '{}'", name));
  }
  auto j = nlohmann::json::parse(json);
  if (o.scale) j["scale"] = *o.scale;
  if (j.empty() && !j.is_object()) j = nlohmann::json::object();
  return {std::move(s), Cfg(j, path.string(), kind)};
}

int shape_index(const Scenario& s, const std::string& name, const Cfg& where, const std::string& key) {
  for (std::size_t i = 0; i < s.shapes.size(); ++i)
    if (s.shapes[i].name == name) return static_cast<int>(i);
  where.fail(key, fmt::format("unknown shape '{}' (define it under shapes:)", name));
}

int material_index(const Scenario& s, const std::string& name, const Cfg& where, const std::string& key) {
  for (std::size_t i = 0; i < s.materials.size(); ++i)
    if (s.materials.material(static_cast<int>(i)).name == name) return static_cast<int>(i);
  where.fail(key, fmt::format("unknown material '{}' (define it under materials:)", name));
}

void scale_shapes(Scenario& s, double scale) {
  if (scale == 1.0) return;
  for (auto& sh : s.shapes) {
    std::vector<Sphere> scaled = sh.spheres;
    for (auto& e : scaled) e.centre *= scale, e.radius *= scale;
    sh = scaled.size() == 1 && scaled[0].centre.isZero() ? sphere_shape(sh.name, scaled[0].radius)
                                                          : clump_shape(sh.name, scaled);
  }
}

void add_feed(Scenario& s, const Cfg& section, const char* key, const Eigen::AlignedBox3d& region,
              const Eigen::Vector3d& velocity) {
  const auto feed = section.list(key);
  if (feed.empty()) section.fail(key, "give at least one {shape, material, mass_rate, total_mass} (or count)");
  for (const auto& f : feed) {
    f.allow({"shape", "material", "mass_rate", "total_mass", "count", "start"});
    Factory fa;
    fa.shape = shape_index(s, f.text("shape"), f, "shape");
    fa.material = material_index(s, f.text("material"), f, "material");
    if (f.has("count")) {
      if (f.has("mass_rate") || f.has("total_mass")) f.fail("count", "give count, or mass_rate with total_mass, not both");
      fa.count = f.integer("count", 0);
      if (fa.count <= 0) f.fail("count", "must be > 0");
    } else {
      fa.mass_rate = f.positive("mass_rate", 0);
      fa.total_mass = f.positive("total_mass", 0);
    }
    fa.start = f.number("start", 0.0);
    fa.region_min = region.min();
    fa.region_max = region.max();
    fa.velocity = velocity;
    s.factories.push_back(fa);
  }
}

double largest_element_diameter(const Scenario& s) {
  double d = 0;
  for (const auto& sh : s.shapes) d = std::max(d, 2 * sh.max_radius());
  return d;
}

ElementData element_data(const Simulation& sim) {
  const auto& sc = sim.scenario();
  const auto& b = sim.bodies();
  const auto& e = sim.elements();
  std::vector<double> r3_sum(sc.shapes.size(), 0.0);
  for (std::size_t k = 0; k < sc.shapes.size(); ++k)
    for (const auto& sp : sc.shapes[k].spheres) r3_sum[k] += sp.radius * sp.radius * sp.radius;
  ElementData d;
  d.spheres.reserve(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    const int body = e.body[k];
    const int shape = b.shape[body];
    const double share = e.r[k] * e.r[k] * e.r[k] / r3_sum[shape];
    d.spheres.push_back({e.x[k], e.r[k]});
    d.mass.push_back(b.mass[body] * share);
    d.volume.push_back(sc.shapes[shape].volume * share);
  }
  return d;
}

std::vector<Particle> particles_of(const Simulation& sim) {
  const auto& b = sim.bodies();
  std::vector<Particle> out(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    out[i].shape = b.shape[i];
    out[i].material = b.material[i];
    out[i].position = b.x[i];
    out[i].velocity = b.v[i];
    out[i].angular_velocity = b.omega[i];
    out[i].orientation = b.q[i];
  }
  return out;
}

std::vector<Particle> read_particles_csv(const std::filesystem::path& path, const Scenario& s) {
  const CsvTable t = CsvTable::read(path);
  const char* cols[] = {"shape", "material", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::vector<int> c;
  for (const char* name : cols) c.push_back(t.column(name));
  auto find = [&](const std::string& name, bool shape, std::size_t row) {
    if (shape) {
      for (std::size_t i = 0; i < s.shapes.size(); ++i)
        if (s.shapes[i].name == name) return static_cast<int>(i);
    } else {
      for (std::size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials.material(static_cast<int>(i)).name == name) return static_cast<int>(i);
    }
    throw Error(fmt::format("{}: row {}: {} '{}' is not defined in the config", path.string(), row + 2,
                            shape ? "shape" : "material", name));
  };
  std::vector<Particle> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    auto& p = out[r];
    p.shape = find(t.text(r, c[0]), true, r);
    p.material = find(t.text(r, c[1]), false, r);
    p.position = {t.number(r, c[2]), t.number(r, c[3]), t.number(r, c[4])};
    p.orientation = Eigen::Quaterniond(t.number(r, c[5]), t.number(r, c[6]), t.number(r, c[7]), t.number(r, c[8])).normalized();
    p.velocity = {t.number(r, c[9]), t.number(r, c[10]), t.number(r, c[11])};
    p.angular_velocity = {t.number(r, c[12]), t.number(r, c[13]), t.number(r, c[14])};
  }
  if (out.empty()) throw Error(fmt::format("{}: no particles", path.string()));
  return out;
}

double rms_speed(const Simulation& sim) {
  const auto& b = sim.bodies();
  if (b.size() == 0) return 0.0;
  double s = 0;
  for (const auto& v : b.v) s += v.squaredNorm();
  return std::sqrt(s / b.size());
}

bool SettleTracker::update(double t, double rms, bool ready) {
  if (!ready || rms >= speed) {
    since = -1;
    return false;
  }
  if (since < 0) since = t;
  return t - since >= time;
}

SettleTracker settle_tracker(const Cfg& section) {
  const Cfg c = section.sub("settle");
  c.allow({"speed", "time"});
  SettleTracker s;
  s.speed = c.positive("speed", 0.01);
  s.time = c.positive("time", 0.1);
  return s;
}

Checkpointing lab_checkpoints(Simulation& sim, const LabOptions& o, const std::string& kind,
                              std::function<nlohmann::json()> state) {
  return {o.checkpoint_every, [&sim, dir = o.out_dir, kind, state = std::move(state)] {
            nlohmann::json st = state();
            st["time"] = sim.time();
            sim.save_checkpoint(dir / "checkpoint.bin");
            write_file_atomic(dir / (kind + "_state.json"), st.dump() + "\n");
          }};
}

nlohmann::json resume_lab_run(Simulation& sim, const LabOptions& o, const std::string& kind) {
  const auto ck = o.out_dir / "checkpoint.bin", state = o.out_dir / (kind + "_state.json");
  if (!std::filesystem::exists(ck) || !std::filesystem::exists(state))
    throw Error(fmt::format("{}: --resume: no checkpoint.bin and {}_state.json in {}", kind, kind, o.out_dir.string()));
  sim.load_checkpoint(ck);
  nlohmann::json st = read_json_file(state);
  if (!st.contains("time") || !st["time"].is_number() || st["time"].get<double>() != sim.time())
    throw Error(fmt::format("{}: --resume: {} and checkpoint.bin are from different times (interrupted while saving?)",
                            kind, state.string()));
  log::info("{}: resumed at t = {:.4f} s", kind, sim.time());
  return st;
}

bool run_checked(Simulation& sim, double check_dt, double max_time, bool progress, const std::string& label,
                 const std::function<bool()>& check, const Checkpointing& ck) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  const long steps0 = sim.stats().steps;
  // Checks and checkpoints on fixed grids of simulated time, so a resumed run checks at the
  // same steps as an uninterrupted one.
  auto next_on_grid = [&](double every) { return (std::floor(sim.time() / every + 0.5) + 1) * every; };
  double next_check = next_on_grid(check_dt);
  double next_ck = ck.every > 0 ? next_on_grid(ck.every) : std::numeric_limits<double>::infinity();
  while (sim.time() < max_time - 0.5 * sim.dt()) {
    sim.step();
    if (sim.time() < next_check - 0.5 * sim.dt()) continue;
    next_check = next_on_grid(check_dt);
    const bool done = check();
    if (sim.time() >= next_ck - 0.5 * sim.dt()) {
      ck.save();
      next_ck = next_on_grid(ck.every);
    }
    if (done) return true;
    if (progress) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last).count() >= 2.0) {
        last = now;
        const double wall = std::chrono::duration<double>(now - start).count();
        const double rate = (sim.stats().steps - steps0) / wall;
        log::info("{}: t = {:.3f} s (max {:.3g}), {} particles, rms speed {:.3g} m/s, {:.3g} sphere-steps/s", label,
                  sim.time(), max_time, sim.bodies().size(), rms_speed(sim), rate * sim.elements().size());
      }
    }
  }
  return false;
}

void write_final_state(const std::filesystem::path& dir, const Simulation& sim, const std::string& stem) {
  write_particles_csv(dir / ("particles_" + stem + ".csv"), sim);
  write_spheres_csv(dir / ("spheres_" + stem + ".csv"), sim);
  write_spheres_vtp(dir / ("spheres_" + stem + ".vtp"), sim);
}

nlohmann::json run_json(const Simulation& sim) {
  const auto& st = sim.stats();
  return {{"time", sim.time()},
          {"steps", st.steps},
          {"dt", sim.dt()},
          {"wall_seconds", st.wall_seconds},
          {"sphere_steps_per_s", st.wall_seconds > 0 ? sim.elements().size() * double(st.steps) / st.wall_seconds : 0.0},
          {"particles", sim.bodies().size()},
          {"spheres", sim.elements().size()},
          {"inserted", st.inserted},
          {"lost", st.lost},
          {"threads", omp_get_max_threads()}};
}

nlohmann::json slope_json(const SlopeMeasurement& s) {
  if (!s.valid) return nullptr;
  return {{"angle_deg", s.angle_deg}, {"fit_angle_deg", s.fit_angle_deg},
          {"r2", std::isfinite(s.r2) ? nlohmann::json(s.r2) : nlohmann::json(nullptr)},
          {"x10", s.x10}, {"x90", s.x90}, {"z_low", s.z_low}, {"z_top", s.z_top}, {"points", s.points}};
}

void write_report(const std::filesystem::path& dir, const std::string& kind, const nlohmann::json& report) {
  write_file_atomic(dir / (kind + ".json"), report.dump(2) + "\n");
}

// ---- dispatch and replicates ------------------------------------------------------------
const std::vector<std::string>& lab_test_names() {
  static const std::vector<std::string> names = {"heap", "pack", "drop", "discharge", "vibrate"};
  return names;
}

namespace {

void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, std::vector<double>>& out) {
  if (j.is_number() && !j.is_boolean()) {
    out[prefix].push_back(j.get<double>());
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  }
}

nlohmann::json run_one(const std::string& kind, const std::filesystem::path& config, const LabOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create output folder '{}': {}", kind, o.out_dir.string(), ec.message()));
  if (kind == "heap") return run_heap(config, o);
  if (kind == "pack") return run_pack(config, o);
  if (kind == "drop") return run_drop(config, o);
  if (kind == "discharge") return run_discharge(config, o);
  if (kind == "vibrate") return run_vibrate(config, o);
  throw Error(fmt::format("unknown lab test '{}' (heap, pack, drop, discharge, vibrate)", kind));
}

}  // namespace

nlohmann::json summarise_replicates(const std::vector<nlohmann::json>& runs) {
  std::map<std::string, std::vector<double>> values;
  for (const auto& r : runs) flatten(r, "", values);
  nlohmann::json mean = nlohmann::json::object(), stdev = nlohmann::json::object();
  for (const auto& [k, v] : values) {
    if (v.size() != runs.size()) continue;  // present in every run only
    double m = 0;
    for (double x : v) m += x;
    m /= v.size();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    mean[k] = m;
    stdev[k] = std::sqrt(s / v.size());
  }
  return {{"replicates", runs.size()}, {"mean", mean}, {"std", stdev}};
}

nlohmann::json run_lab_test(const std::string& kind, const std::filesystem::path& config, const LabOptions& o) {
  if (o.replicates < 1) throw Error("--replicates: must be at least 1");
  if (o.replicates == 1) return run_one(kind, config, o);
  std::vector<nlohmann::json> runs;
  for (int k = 0; k < o.replicates; ++k) {
    LabOptions ok = o;
    ok.replicates = 1;
    ok.seed_offset = o.seed_offset + k;
    ok.out_dir = o.out_dir / fmt::format("rep_{}", k);
    log::info("{}: replicate {}/{} (seed offset {})", kind, k + 1, o.replicates, ok.seed_offset);
    runs.push_back(run_one(kind, config, ok));
  }
  nlohmann::json summary = summarise_replicates(runs);
  summary["test"] = kind;
  summary["config"] = config.string();
  summary["runs"] = runs;
  write_file_atomic(o.out_dir / (kind + "_replicates.json"), summary.dump(2) + "\n");
  return summary;
}

nlohmann::json run_lab_sweep(const std::string& kind, const std::filesystem::path& config, const LabOptions& o,
                             const std::string& sweep) {
  const auto eq = sweep.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == sweep.size())
    throw Error(fmt::format("--sweep: '{}' is not KEY=v1,v2,… (rolling_friction, scale or shape:NAME)", sweep));
  const std::string key = sweep.substr(0, eq);
  std::vector<std::string> values;
  for (std::size_t start = eq + 1;;) {
    const auto comma = sweep.find(',', start);
    values.push_back(sweep.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  const bool is_shape = key.starts_with("shape:");
  if (!is_shape && key != "rolling_friction" && key != "scale")
    throw Error(fmt::format("--sweep: unknown key '{}' (rolling_friction, scale or shape:NAME)", key));
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < values.size(); ++k) {
    LabOptions ok = o;
    ok.out_dir = o.out_dir / fmt::format("sweep_{}", k);
    if (is_shape) {
      std::filesystem::path f(values[k]);
      ok.shape_files.emplace_back(key.substr(6), f);
    } else {
      const auto parsed = parse_finite(values[k]);
      if (!parsed) throw Error(fmt::format("--sweep: '{}' is not a number", values[k]));
      const double v = *parsed;
      if (key == "scale" && !(v > 0)) throw Error("--sweep: scale values must be > 0");
      if (key == "rolling_friction" && !(v >= 0)) throw Error("--sweep: rolling friction must be >= 0");
      (key == "scale" ? ok.scale : ok.rolling_friction) = v;
    }
    log::info("{}: sweep {} = {} ({}/{})", kind, key, values[k], k + 1, values.size());
    const nlohmann::json r = run_lab_test(kind, config, ok);
    rows.push_back({{"value", values[k]}, {"result", r}, {"out", ok.out_dir.string()}});
  }
  nlohmann::json j = {{"test", kind}, {"config", config.string()}, {"sweep", key}, {"runs", rows}};
  write_file_atomic(o.out_dir / (kind + "_sweep.json"), j.dump(2) + "\n");
  return j;
}

}  // namespace pb::dem::lab
