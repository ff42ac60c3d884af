// The calibration config (`calibrate:` section) and the quantities each test reports.
#include <fmt/format.h>
#include <nlopt.hpp>

#include "pb/calibrate/calibration.hpp"
#include "pb/core/config_node.hpp"
#include "pb/core/error.hpp"
#include "pb/lab/lab_config.hpp"
#include "pb/lab/lab_tests.hpp"

namespace pb::calibrate {

const std::vector<QuantityInfo>& quantities_of(const std::string& test) {
  static const std::map<std::string, std::vector<QuantityInfo>> table = {
      {"heap",
       {{"angle_of_repose", "/angle_of_repose_deg", "deg"},
        {"angle_of_repose_fit", "/angle_of_repose_fit_deg", "deg"},
        {"bulk_density", "/bulk_density", "kg/m^3"},
        {"heap_height", "/heap_height", "m"},
        {"discharge_time", "/discharge/discharge_time", "s"}}},
      {"pack",
       {{"bulk_density", "/bulk_density_core", "kg/m^3"},
        {"solid_fraction", "/solid_fraction_core", "1"},
        {"bulk_density_total", "/bulk_density_total", "kg/m^3"}}},
      {"drop", {{"restitution", "/restitution", "1"}, {"rebound_height", "/rebound_height", "m"}}},
      {"discharge",
       {{"mass_flow_rate", "/mass_flow_rate", "kg/s"}, {"discharge_time", "/discharge_time", "s"}}},
      {"drum", {{"dynamic_angle", "/dynamic_angle_deg", "deg"}}},
  };
  static const std::vector<QuantityInfo> none;
  const auto it = table.find(test);
  return it == table.end() ? none : it->second;
}

const QuantityInfo* quantity_info(const std::string& test, const std::string& name) {
  for (const auto& q : quantities_of(test))
    if (q.name == name) return &q;
  return nullptr;
}

namespace {

bool known_algorithm(const std::string& name) {
  return nlopt_algorithm_from_string(name.c_str()) >= 0;
}

const std::vector<std::string> kDirect = {"LN_BOBYQA", "LN_COBYLA", "LN_SBPLX", "LN_NELDERMEAD",
                                          "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "G_MLSL_LDS"};

}  // namespace

CalibrationConfig read_calibration_config(const std::filesystem::path& path) {
  const ConfigNode root(read_config_file(path), path.string(), "", path.parent_path());
  root.allow({"calibrate"});
  const ConfigNode c = root.need("calibrate");
  c.allow({"experiments", "parameters", "method", "replicates", "stop", "seed"});
  CalibrationConfig cfg;
  cfg.file = path;
  const auto experiments = c.list("experiments");
  if (experiments.empty()) c.fail("experiments", "give at least one {test, config, targets}");
  for (const auto& e : experiments) {
    e.allow({"test", "config", "targets", "measured_youngs_modulus"});
    Experiment x;
    x.test = e.text("test");
    if (quantities_of(x.test).empty()) e.fail("test", fmt::format("'{}' has no quantities to calibrate against (heap, pack, drop, discharge)", x.test));
    x.config = e.file_path("config");
    const auto targets = e.list("targets");
    if (targets.empty()) e.fail("targets", "give at least one {quantity, value, sigma}");
    for (const auto& t : targets) {
      t.allow({"quantity", "value", "sigma"});
      Target tg{t.text("quantity"), t.number("value"), t.number("sigma")};
      if (!quantity_info(x.test, tg.quantity)) {
        std::string list;
        for (const auto& q : quantities_of(x.test)) list += (list.empty() ? "" : ", ") + q.name;
        t.fail("quantity", fmt::format("the {} test has no quantity '{}' ({})", x.test, tg.quantity, list));
      }
      if (!(tg.sigma > 0)) t.fail("sigma", fmt::format("must be > 0 (got {})", tg.sigma));
      x.targets.push_back(tg);
    }
    for (const auto& [name, v] : e.sub("measured_youngs_modulus").entries()) {
      const double E = v.as_number();
      if (!(E > 0)) e.fail("measured_youngs_modulus." + name, "must be > 0 Pa");
      x.measured_youngs[name] = E;
    }
    cfg.experiments.push_back(x);
  }
  const auto params = c.list("parameters");
  if (params.empty()) c.fail("parameters", "give at least one {path, bounds: [lo, hi]}");
  for (const auto& p : params) {
    p.allow({"path", "bounds", "start"});
    ParameterSpec s;
    s.path = p.text("path");
    try {
      lab::ParameterSet().set(s.path, 1.0);  // the syntax; values are checked per point
    } catch (const Error& e) {
      p.fail("path", e.what());
    }
    const auto b = p.numbers("bounds");
    if (b.size() != 2) p.fail("bounds", "must be [lower, upper]");
    s.lower = b[0], s.upper = b[1];
    if (!(s.lower < s.upper)) p.fail("bounds", fmt::format("lower {} must be below upper {}", s.lower, s.upper));
    if (p.has("start")) {
      s.start = p.number("start");
      if (*s.start < s.lower || *s.start > s.upper) p.fail("start", fmt::format("{} is outside the bounds [{}, {}]", *s.start, s.lower, s.upper));
    }
    for (const auto& other : cfg.parameters)
      if (other.path == s.path) p.fail("path", "is given twice");
    cfg.parameters.push_back(s);
  }
  const ConfigNode m = c.sub("method");
  m.allow({"strategy", "algorithm", "local_algorithm", "initial_design", "max_evaluations", "exploration"});
  cfg.method.strategy = m.text("strategy", cfg.method.strategy);
  if (cfg.method.strategy != "surrogate" && cfg.method.strategy != "direct")
    m.fail("strategy", fmt::format("'{}' is not a strategy (surrogate, direct)", cfg.method.strategy));
  cfg.method.algorithm = m.text("algorithm", cfg.method.algorithm);
  cfg.method.local_algorithm = m.text("local_algorithm", cfg.method.local_algorithm);
  for (const char* k : {"algorithm", "local_algorithm"}) {
    const std::string a = k[0] == 'a' ? cfg.method.algorithm : cfg.method.local_algorithm;
    bool listed = false;
    for (const auto& d : kDirect) listed = listed || d == a;
    if (!known_algorithm(a) || !listed)
      m.fail(k, fmt::format("unknown algorithm '{}' (LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD, GN_DIRECT_L, "
                            "GN_CRS2_LM, GN_ISRES, G_MLSL_LDS)", a));
  }
  cfg.method.initial_design = static_cast<int>(m.integer("initial_design", 0));
  cfg.method.max_evaluations = static_cast<int>(m.integer("max_evaluations", cfg.method.max_evaluations));
  cfg.method.exploration = m.number("exploration", cfg.method.exploration);
  if (cfg.method.initial_design < 0) m.fail("initial_design", "must be >= 0");
  if (cfg.method.max_evaluations < 1 || cfg.method.max_evaluations > 100000) m.fail("max_evaluations", "must be in 1 … 100000");
  if (cfg.method.exploration < 0) m.fail("exploration", "must be >= 0");
  cfg.replicates = static_cast<int>(c.integer("replicates", 1));
  if (cfg.replicates < 1 || cfg.replicates > 100) c.fail("replicates", "must be in 1 … 100");
  const ConfigNode stop = c.sub("stop");
  stop.allow({"within_sigma"});
  cfg.within_sigma = stop.positive("within_sigma", 1.0);
  const long seed = c.integer("seed", 1);
  if (seed < 0) c.fail("seed", "must be >= 0");
  cfg.seed = static_cast<unsigned long>(seed);
  return cfg;
}

void check_calibration(const CalibrationConfig& c) {
  lab::ParameterSet p;
  for (const auto& s : c.parameters) p.set(s.path, s.start.value_or(0.5 * (s.lower + s.upper)));
  for (std::size_t e = 0; e < c.experiments.size(); ++e) {
    const auto& x = c.experiments[e];
    try {
      const lab::LabConfig lc = lab::load_lab_config(x.config, x.test);
      check_measured_moduli(x, lc.scenario);
      lab::check_parameters(lc, simulation_parameters(x, lc.scenario, p));
    } catch (const Error& err) {
      throw Error(fmt::format("{}: calibrate.experiments[{}]: {}", c.file.string(), e, err.what()));
    }
  }
}

}  // namespace pb::calibrate
