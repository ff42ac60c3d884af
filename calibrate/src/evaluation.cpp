// One evaluated point: seeds, the lab runs behind it, and its history record.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "pb/calibrate/calibration.hpp"
#include "pb/core/error.hpp"
#include "pb/lab/lab_config.hpp"
#include "pb/lab/lab_tests.hpp"

namespace pb::calibrate {

namespace {

/// A target's key in the history: "heap[0].angle_of_repose".
std::string target_key(const CalibrationConfig& c, std::size_t experiment, const Target& tg) {
  return fmt::format("{}[{}].{}", c.experiments[experiment].test, experiment, tg.quantity);
}

}  // namespace

std::vector<unsigned long> evaluation_seeds(const CalibrationConfig& c, int index) {
  std::vector<unsigned long> s;
  for (int r = 0; r < c.replicates; ++r) s.push_back(c.seed + 1000ul * static_cast<unsigned long>(index) + r);
  return s;
}

nlohmann::json to_json(const Evaluation& e, const CalibrationConfig& c) {
  nlohmann::json params = nlohmann::json::object(), quantities = nlohmann::json::object();
  for (std::size_t k = 0; k < c.parameters.size(); ++k) params[c.parameters[k].path] = e.x[k];
  std::size_t t = 0;
  for (std::size_t x = 0; x < c.experiments.size(); ++x)
    for (const auto& tg : c.experiments[x].targets) {
      const std::string key = target_key(c, x, tg);
      if (e.ok) quantities[key] = {{"mean", e.mean[t]}, {"spread", e.spread[t]}, {"replicates", e.values[t]}};
      ++t;
    }
  return {{"evaluation", e.index},
          {"parameters", params},
          {"seeds", e.seeds},
          {"quantities", quantities},
          {"objective", e.ok ? nlohmann::json(e.objective) : nlohmann::json(nullptr)},
          {"status", e.ok ? "ok" : "failed"},
          {"reason", e.reason},
          {"wall_seconds", e.wall_seconds},
          {"run_folder", e.run_folder}};
}

Evaluation evaluation_from_json(const nlohmann::json& j, const CalibrationConfig& c) {
  Evaluation e;
  e.index = j.at("evaluation").get<int>();
  for (const auto& p : c.parameters) e.x.push_back(j.at("parameters").at(p.path).get<double>());
  e.seeds = j.at("seeds").get<std::vector<unsigned long>>();
  e.ok = j.at("status").get<std::string>() == "ok";
  e.reason = j.value("reason", "");
  e.wall_seconds = j.value("wall_seconds", 0.0);
  e.run_folder = j.value("run_folder", "");
  if (e.ok) {
    e.objective = j.at("objective").get<double>();
    for (std::size_t x = 0; x < c.experiments.size(); ++x)
      for (const auto& tg : c.experiments[x].targets) {
        const auto& q = j.at("quantities").at(target_key(c, x, tg));
        e.values.push_back(q.at("replicates").get<std::vector<double>>());
        e.mean.push_back(q.at("mean").get<double>());
        e.spread.push_back(q.at("spread").get<double>());
      }
  }
  return e;
}

Evaluator lab_evaluator(const CalibrationConfig& c, std::optional<std::filesystem::path> runs_dir, int threads) {
  auto configs = std::make_shared<std::vector<lab::LabConfig>>();
  for (const auto& x : c.experiments) {
    for (const auto& tg : x.targets)
      if (!quantity_info(x.test, tg.quantity)) throw Error(fmt::format("calibrate: the {} test has no quantity '{}'", x.test, tg.quantity));
    configs->push_back(lab::load_lab_config(x.config, x.test));
    check_measured_moduli(x, configs->back().scenario);
  }
  return [c, configs, runs_dir, threads](const std::vector<double>& x, int index, const std::vector<unsigned long>& seeds) {
    Measurement m;
    std::size_t targets = 0;
    for (const auto& e : c.experiments) targets += e.targets.size();
    m.values.assign(targets, {});
    for (std::size_t r = 0; r < seeds.size(); ++r) {
      lab::ParameterSet p;
      for (std::size_t k = 0; k < c.parameters.size(); ++k) p.set(c.parameters[k].path, x[k]);
      p.set("seed", static_cast<double>(seeds[r]));
      std::size_t t = 0;
      for (std::size_t e = 0; e < c.experiments.size(); ++e) {
        const auto& ex = c.experiments[e];
        lab::RunControl rc;
        rc.threads = threads;
        if (runs_dir) {
          rc.out_dir = *runs_dir / fmt::format("eval_{:03d}", index) / fmt::format("{}{}_rep{}", ex.test, e, r);
          rc.resume = std::filesystem::exists(*rc.out_dir / "checkpoint.bin") &&
                      std::filesystem::exists(*rc.out_dir / (ex.test + "_state.json"));
        }
        nlohmann::json rep;
        try {
          try {
            rep = lab::run_lab((*configs)[e], simulation_parameters(ex, (*configs)[e].scenario, p), rc);
          } catch (const lab::Cancelled&) {
            throw;
          } catch (const std::exception&) {
            // A kill between writing checkpoint.bin and its state leaves the two at different
            // times: run the point again from its start (the same seed gives the same run).
            if (!rc.resume) throw;
            rc.resume = false;
            rep = lab::run_lab((*configs)[e], simulation_parameters(ex, (*configs)[e].scenario, p), rc);
          }
        } catch (const lab::Cancelled&) {
          throw;
        } catch (const std::exception& err) {
          m.failure = fmt::format("{}[{}] seed {}: {}", ex.test, e, seeds[r], err.what());
          return m;
        }
        if (ex.test == "heap" && rep["left"].is_null() && rep["right"].is_null()) {
          m.failure = fmt::format("heap[{}] seed {}: formed no heap (no slope on either side)", e, seeds[r]);
          return m;
        }
        if (ex.test == "heap" && !rep.value("settled", false)) {
          m.failure = fmt::format("heap[{}] seed {}: not settled by max_time (jammed, or still flowing)", e, seeds[r]);
          return m;
        }
        for (const auto& tg : ex.targets) {
          const auto ptr = nlohmann::json::json_pointer(quantity_info(ex.test, tg.quantity)->pointer);
          if (!rep.contains(ptr) || !rep[ptr].is_number() || !std::isfinite(rep[ptr].get<double>())) {
            m.failure = fmt::format("{}[{}] seed {}: no {} measured (no heap formed?)", ex.test, e, seeds[r], tg.quantity);
            return m;
          }
          m.values[t++].push_back(rep[ptr].get<double>());
        }
      }
    }
    return m;
  };
}

}  // namespace pb::calibrate
