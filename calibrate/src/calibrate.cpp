// The calibration loop: history (and resume), parallel evaluation, the direct and surrogate
// strategies, and the analysis at the best point.
#include <fmt/format.h>
#include <nlopt.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <thread>

#include "pb/calibrate/calibration.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/core/log.hpp"
#include "pb/core/plot.hpp"
#include "pb/core/statistics.hpp"
#include "pb/lab/parameter_set.hpp"

namespace pb::calibrate {
namespace {

using Clock = std::chrono::steady_clock;

struct Loop {
  const CalibrationConfig& c;
  const Evaluator& evaluate;
  const CalibrationOptions& o;
  std::vector<Target> targets;          // flattened over the experiments
  std::map<int, Evaluation> recorded;   // from the history on --resume
  std::vector<Evaluation> history;
  Clock::time_point start = Clock::now();
  double best = std::numeric_limits<double>::infinity();
  int d = 0;

  Loop(const CalibrationConfig& cfg, const Evaluator& ev, const CalibrationOptions& opt) : c(cfg), evaluate(ev), o(opt) {
    for (const auto& e : c.experiments) targets.insert(targets.end(), e.targets.begin(), e.targets.end());
    d = static_cast<int>(c.parameters.size());
    if (o.resume && o.out_dir) read_history();
  }

  std::filesystem::path history_file() const { return *o.out_dir / "history.jsonl"; }

  void read_history() {
    std::ifstream in(history_file());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      try {
        Evaluation e = evaluation_from_json(nlohmann::json::parse(line), c);
        recorded[e.index] = e;
      } catch (const std::exception& err) {
        throw Error(fmt::format("{}: line {}: not a history record of this calibration ({})", history_file().string(), n, err.what()));
      }
    }
    if (!recorded.empty()) log::info("calibrate: resuming with {} evaluations from {}", recorded.size(), history_file().string());
  }

  std::vector<double> to_x(const Eigen::VectorXd& u) const {
    std::vector<double> x(d);
    for (int k = 0; k < d; ++k) x[k] = c.parameters[k].lower + std::clamp(u[k], 0.0, 1.0) * (c.parameters[k].upper - c.parameters[k].lower);
    return x;
  }
  Eigen::VectorXd to_u(const std::vector<double>& x) const {
    Eigen::VectorXd u(d);
    for (int k = 0; k < d; ++k) u[k] = (x[k] - c.parameters[k].lower) / (c.parameters[k].upper - c.parameters[k].lower);
    return u;
  }

  /// Σ ((value − target)/σ)² over the targets, for measured or predicted values.
  double misfit(const std::vector<double>& values) const {
    double m = 0;
    for (std::size_t t = 0; t < targets.size(); ++t) m += std::pow((values[t] - targets[t].value) / targets[t].sigma, 2);
    return m;
  }
  /// Every value within the stop band (within_sigma σ of its target).
  bool in_band(const std::vector<double>& values) const {
    for (std::size_t t = 0; t < targets.size(); ++t)
      if (std::abs(values[t] - targets[t].value) > c.within_sigma * targets[t].sigma) return false;
    return true;
  }
  bool meets_stop(const Evaluation& e) const { return e.ok && in_band(e.mean); }
  bool converged() const {
    for (const auto& e : history)
      if (meets_stop(e)) return true;
    return false;
  }

  /// One point, from the history or by the evaluator.
  Evaluation run_point(const std::vector<double>& x, int index) const {
    if (const auto it = recorded.find(index); it != recorded.end()) {
      for (int k = 0; k < d; ++k)
        if (std::abs(it->second.x[k] - x[k]) > 1e-9 * (std::abs(x[k]) + 1e-300))
          throw Error(fmt::format("{}: evaluation {} was at other parameters (has the config changed?)", history_file().string(), index));
      return it->second;
    }
    Evaluation e;
    e.index = index;
    e.x = x;
    e.seeds = evaluation_seeds(c, index);
    if (o.out_dir) e.run_folder = (*o.out_dir / "runs" / fmt::format("eval_{:03d}", index)).string();
    const auto t0 = Clock::now();
    const Measurement m = evaluate(x, index, e.seeds);
    e.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!m.failure.empty()) {
      e.ok = false;
      e.reason = m.failure;
      return e;
    }
    if (m.values.size() != targets.size()) throw Error("calibrate: the evaluator returned the wrong number of quantities");
    for (const auto& v : m.values) {
      const MeanSd s = mean_sd(v);
      e.values.push_back(v);
      e.mean.push_back(s.mean);
      e.spread.push_back(s.sd);
    }
    e.objective = misfit(e.mean);
    return e;
  }

  void record(const Evaluation& e) {
    history.push_back(e);
    if (e.ok) best = std::min(best, e.objective);
    if (o.out_dir) {
      std::string text;
      for (const auto& h : history) text += to_json(h, c).dump() + "\n";
      write_file_atomic(history_file(), text);
    }
    if (o.progress) {
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      const int n = static_cast<int>(history.size());
      log::info("calibrate: evaluation {} of {}: {}, best so far {:.4g}, ETA ≤ {:.0f} s", n, c.method.max_evaluations,
                e.ok ? fmt::format("objective {:.4g}", e.objective) : "failed (" + e.reason + ")", best,
                wall / n * (c.method.max_evaluations - n));
    }
  }

  /// Evaluates points with consecutive indices, `jobs` DEM runs at a time (points already in
  /// a resumed history take no slot); records them in order.
  void run_batch(const std::vector<std::vector<double>>& xs) {
    const int first = static_cast<int>(history.size());
    std::vector<Evaluation> out(xs.size());
    std::vector<std::exception_ptr> errors(xs.size());
    const int jobs = std::max(1, o.jobs);
    for (std::size_t lo = 0, hi = 0; lo < xs.size(); lo = hi) {
      for (int runs = 0; hi < xs.size() && runs < jobs; ++hi) runs += !recorded.count(first + static_cast<int>(hi));
      while (hi < xs.size() && recorded.count(first + static_cast<int>(hi))) ++hi;
      std::vector<std::thread> pool;
      for (std::size_t i = lo; i < hi; ++i)
        pool.emplace_back([&, i] {
          try {
            out[i] = run_point(xs[i], first + static_cast<int>(i));
          } catch (...) {
            errors[i] = std::current_exception();
          }
        });
      for (auto& t : pool) t.join();
      for (std::size_t i = lo; i < hi; ++i) {
        if (errors[i]) std::rethrow_exception(errors[i]);
        record(out[i]);
      }
    }
  }

  Evaluation run_one(const std::vector<double>& x) {
    run_batch({x});
    return history.back();
  }

  Eigen::VectorXd start_u() const {
    Eigen::VectorXd u(d);
    for (int k = 0; k < d; ++k) {
      const auto& p = c.parameters[k];
      u[k] = p.start ? (*p.start - p.lower) / (p.upper - p.lower) : 0.5;
    }
    return u;
  }

  // ---- direct: an NLopt algorithm on the replicate-mean objective ---------------------
  void direct() {
    nlopt::srand(c.seed);
    nlopt::opt opt(c.method.algorithm.c_str(), d);
    if (c.method.algorithm == "G_MLSL_LDS") {
      nlopt::opt local(c.method.local_algorithm.c_str(), d);
      local.set_xtol_rel(1e-3);
      opt.set_local_optimizer(local);
    }
    opt.set_lower_bounds(std::vector<double>(d, 0.0));
    opt.set_upper_bounds(std::vector<double>(d, 1.0));
    opt.set_maxeval(c.method.max_evaluations);
    opt.set_xtol_rel(1e-4);
    opt.set_initial_step(std::vector<double>(d, 0.25));
    struct Ctx {
      Loop* self;
      nlopt::opt* opt;
    } ctx{this, &opt};
    opt.set_min_objective(
        [](const std::vector<double>& u, std::vector<double>&, void* data) {
          auto* cx = static_cast<Ctx*>(data);
          Loop& L = *cx->self;
          if (static_cast<int>(L.history.size()) >= L.c.method.max_evaluations) {
            cx->opt->force_stop();
            return L.best;
          }
          const Evaluation e = L.run_one(L.to_x(Eigen::Map<const Eigen::VectorXd>(u.data(), u.size())));
          if (L.meets_stop(e)) cx->opt->force_stop();
          // A failed point: worse than anything seen, so the optimiser moves away from it.
          return e.ok ? e.objective : 10 * std::max(1.0, std::isfinite(L.best) ? L.best : 1.0) + 1e3;
        },
        &ctx);
    const Eigen::VectorXd u0 = start_u();
    std::vector<double> u(u0.data(), u0.data() + d);
    double f = 0;
    try {
      opt.optimize(u, f);
    } catch (const nlopt::forced_stop&) {
    } catch (const nlopt::roundoff_limited&) {
    }
  }

  // ---- surrogate ------------------------------------------------------------------------
  std::vector<GaussianProcess> gps;

  void fit_surrogates() {
    std::vector<const Evaluation*> ok;
    for (const auto& e : history)
      if (e.ok) ok.push_back(&e);
    gps.clear();
    gps.resize(targets.size());  // default-made (a copy of one would read its unset LLT)
    if (ok.size() < 2) return;
    Eigen::MatrixXd X(ok.size(), d);
    for (std::size_t i = 0; i < ok.size(); ++i) X.row(i) = to_u(ok[i]->x).transpose();
    for (std::size_t t = 0; t < targets.size(); ++t) {
      Eigen::VectorXd y(ok.size()), noise(ok.size());
      for (std::size_t i = 0; i < ok.size(); ++i) {
        y[i] = ok[i]->mean[t];
        // The replicate mean's variance (s²/K); with one replicate the GP's own noise term.
        noise[i] = ok[i]->spread[t] * ok[i]->spread[t] / std::max<std::size_t>(1, ok[i]->values[t].size());
      }
      gps[t].fit(X, y, noise, c.seed + t);
    }
  }

  /// The surrogate's optimistic misfit: each target's predicted distance less κ standard
  /// deviations (never below zero), and a small reward for uncertainty to break ties.
  double acquisition(const Eigen::VectorXd& u) const {
    double a = 0, unc = 0;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const Prediction p = gps[t].predict(u);
      const double gap = std::max(0.0, std::abs(p.mean - targets[t].value) - c.method.exploration * p.sd);
      a += gap * gap / (targets[t].sigma * targets[t].sigma);
      unc += p.sd * p.sd / (targets[t].sigma * targets[t].sigma);
    }
    return a - 1e-3 * unc;
  }

  /// The surrogates' mean prediction of every target at u.
  std::vector<double> predicted(const Eigen::VectorXd& u) const {
    std::vector<double> v;
    for (const auto& gp : gps) v.push_back(gp.predict(u).mean);
    return v;
  }

  Eigen::VectorXd propose(int index) {
    std::vector<Eigen::VectorXd> starts;
    std::vector<const Evaluation*> ok;
    for (const auto& e : history)
      if (e.ok) ok.push_back(&e);
    std::sort(ok.begin(), ok.end(), [](auto* a, auto* b) { return a->objective < b->objective; });
    for (std::size_t i = 0; i < std::min<std::size_t>(3, ok.size()); ++i) starts.push_back(to_u(ok[i]->x));
    for (const auto& p : latin_hypercube(6, d, c.seed * 7919 + index)) starts.push_back(p);
    Eigen::VectorXd best_u = starts.front();
    double best_a = std::numeric_limits<double>::infinity();
    for (auto s : starts) {
      nlopt::opt opt(nlopt::LN_BOBYQA, d);
      opt.set_lower_bounds(std::vector<double>(d, 0.0));
      opt.set_upper_bounds(std::vector<double>(d, 1.0));
      opt.set_maxeval(400);
      opt.set_xtol_abs(1e-5);
      opt.set_initial_step(std::vector<double>(d, 0.1));
      opt.set_min_objective(
          [](const std::vector<double>& u, std::vector<double>&, void* self) {
            return static_cast<const Loop*>(self)->acquisition(Eigen::Map<const Eigen::VectorXd>(u.data(), u.size()));
          },
          this);
      std::vector<double> u(s.data(), s.data() + d);
      double f = 0;
      try {
        opt.optimize(u, f);
      } catch (const std::exception&) {
        f = acquisition(Eigen::Map<const Eigen::VectorXd>(u.data(), d));
      }
      if (f < best_a) best_a = f, best_u = Eigen::Map<const Eigen::VectorXd>(u.data(), d);
    }
    // A point already evaluated teaches nothing new: take the most uncertain of random candidates.
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& e : history) nearest = std::min(nearest, (to_u(e.x) - best_u).norm());
    if (nearest < 1e-3) {
      double most = -1;
      for (const auto& p : latin_hypercube(200, d, c.seed * 104729 + index)) {
        double unc = 0;
        for (std::size_t t = 0; t < targets.size(); ++t) unc += std::pow(gps[t].predict(p).sd / targets[t].sigma, 2);
        if (unc > most) most = unc, best_u = p;
      }
    }
    return best_u;
  }

  void surrogate() {
    const int n0 = std::min(c.method.max_evaluations, c.method.initial_design > 0 ? c.method.initial_design : 2 * d + 2);
    std::vector<std::vector<double>> design;
    bool any_start = false;
    for (const auto& p : c.parameters) any_start = any_start || p.start.has_value();
    if (any_start) design.push_back(to_x(start_u()));
    for (const auto& u : latin_hypercube(n0 - static_cast<int>(design.size()), d, c.seed)) design.push_back(to_x(u));
    run_batch(design);
    while (static_cast<int>(history.size()) < c.method.max_evaluations && !converged()) {
      fit_surrogates();
      int ok = 0;
      for (const auto& e : history) ok += e.ok;
      const int index = static_cast<int>(history.size());
      const Eigen::VectorXd u = ok >= 2 ? propose(index) : latin_hypercube(1, d, c.seed * 31 + index).front();
      run_one(to_x(u));
    }
  }
};

/// Per parameter, the span of the region where every target's predicted value is within
/// the stop band (the projection of that region, sampled densely; the best point included),
/// so parameters that trade off against each other show their whole trade-off.
std::vector<ParameterRange> parameter_ranges(const Loop& L, const Eigen::VectorXd& best) {
  std::vector<ParameterRange> r;
  const std::vector<double> x0 = L.to_x(best);
  for (int k = 0; k < L.d; ++k) r.push_back({x0[k], x0[k]});
  for (const auto& v : latin_hypercube(4000, L.d, L.c.seed * 15485863 + 1)) {
    if (!L.in_band(L.predicted(v))) continue;
    const std::vector<double> x = L.to_x(v);
    for (int k = 0; k < L.d; ++k) r[k].lower = std::min(r[k].lower, x[k]), r[k].upper = std::max(r[k].upper, x[k]);
  }
  return r;
}

/// objective.png; <quantity>_vs_<k>.png per target and parameter (the evaluations with their
/// replicate spread, the target band, the surrogate through the best point); misfit_map.png
/// for two parameters (the surrogate's predicted misfit, log10, with the evaluated points).
void write_plots(const Loop& L, const CalibrationResult& r, const std::filesystem::path& dir) {
  plot::Figure obj;
  obj.title = "calibration: objective per evaluation";
  obj.x_label = "evaluation";
  obj.y_label = "objective sum((sim - target)/sigma)^2";
  obj.log_y = true;
  plot::Series pts, best;
  pts.label = "evaluations (failed ones left out)";
  best.style = plot::Series::Style::line;
  best.colour = 3;
  best.label = "best so far";
  double b = std::numeric_limits<double>::infinity();
  for (const auto& e : r.history) {
    if (e.ok) pts.x.push_back(e.index), pts.y.push_back(std::max(e.objective, 1e-6)), b = std::min(b, e.objective);
    if (std::isfinite(b)) best.x.push_back(e.index), best.y.push_back(std::max(b, 1e-6));
  }
  obj.series = {pts, best};
  plot::write_png(dir / "objective.png", obj);
  if (r.best < 0 || L.gps.empty() || !L.gps[0].fitted()) return;
  const Eigen::VectorXd ub = L.to_u(r.history[r.best].x);
  for (std::size_t t = 0; t < L.targets.size(); ++t)
    for (int k = 0; k < L.d; ++k) {
      const auto& p = L.c.parameters[k];
      plot::Figure f;
      f.title = fmt::format("{} vs {}", L.targets[t].quantity, p.path);
      f.x_label = p.path;
      f.y_label = L.targets[t].quantity;
      f.bands = {{L.targets[t].value - L.targets[t].sigma, L.targets[t].value + L.targets[t].sigma, "target +/- sigma"}};
      plot::Series ev, gp, lo, hi;
      ev.label = "DEM (mean, replicate spread)";
      for (const auto& e : r.history) {
        if (!e.ok) continue;
        ev.x.push_back(e.x[k]);
        ev.y.push_back(e.mean[t]);
        ev.y_low.push_back(e.mean[t] - e.spread[t]);
        ev.y_high.push_back(e.mean[t] + e.spread[t]);
      }
      gp.style = plot::Series::Style::line;
      gp.colour = 3;
      gp.label = "surrogate through the best point";
      lo.style = hi.style = plot::Series::Style::dashed;
      lo.colour = hi.colour = 7;
      lo.label = "surrogate +/- sd";
      for (int s = 0; s <= 100; ++s) {
        Eigen::VectorXd u = ub;
        u[k] = s / 100.0;
        const Prediction pr = L.gps[t].predict(u);
        const double x = p.lower + u[k] * (p.upper - p.lower);
        gp.x.push_back(x), gp.y.push_back(pr.mean);
        lo.x.push_back(x), lo.y.push_back(pr.mean - pr.sd);
        hi.x.push_back(x), hi.y.push_back(pr.mean + pr.sd);
      }
      f.series = {ev, gp, lo, hi};
      plot::write_png(dir / fmt::format("{}{}_vs_parameter{}.png", L.targets[t].quantity, t, k), f);
    }
  if (L.d != 2) return;
  plot::Map m;
  m.title = "surrogate misfit (log10), evaluated points";
  m.x_label = L.c.parameters[0].path;
  m.y_label = L.c.parameters[1].path;
  m.value_label = "log10 predicted misfit";
  m.x0 = L.c.parameters[0].lower, m.x1 = L.c.parameters[0].upper;
  m.y0 = L.c.parameters[1].lower, m.y1 = L.c.parameters[1].upper;
  constexpr int kGrid = 60;
  m.z.assign(kGrid, std::vector<double>(kGrid));
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j)
      m.z[i][j] = std::log10(std::max(1e-6, L.misfit(L.predicted(Eigen::Vector2d((i + 0.5) / kGrid, (j + 0.5) / kGrid)))));
  for (const auto& e : r.history) m.px.push_back(e.x[0]), m.py.push_back(e.x[1]);
  plot::write_png(dir / "misfit_map.png", m);
}

}  // namespace

CalibrationResult calibrate(const CalibrationConfig& c, const Evaluator& evaluate, const CalibrationOptions& o) {
  if (o.out_dir) {
    std::error_code ec;
    std::filesystem::create_directories(*o.out_dir, ec);
    if (ec) throw Error(fmt::format("calibrate: cannot create output folder '{}': {}", o.out_dir->string(), ec.message()));
  }
  Loop L(c, evaluate, o);
  if (c.method.strategy == "direct") L.direct();
  else L.surrogate();

  CalibrationResult r;
  r.history = L.history;
  for (std::size_t i = 0; i < r.history.size(); ++i)
    if (r.history[i].ok && (r.best < 0 || r.history[i].objective < r.history[r.best].objective)) r.best = static_cast<int>(i);
  if (r.best < 0) {
    r.warnings.push_back("no evaluation succeeded: see the reasons in history.jsonl");
  } else {
    r.converged = L.meets_stop(r.history[r.best]);
    int ok = 0;
    for (const auto& e : r.history) ok += e.ok;
    if (ok >= 3) {
      L.fit_surrogates();
      const Eigen::VectorXd u = L.to_u(r.history[r.best].x);
      r.sensitivity.resize(L.targets.size(), L.d);
      for (std::size_t t = 0; t < L.targets.size(); ++t) {
        r.prediction.push_back(L.gps[t].predict(u));
        const Eigen::VectorXd g = L.gps[t].gradient(u);
        for (int k = 0; k < L.d; ++k) r.sensitivity(t, k) = g[k] / (c.parameters[k].upper - c.parameters[k].lower);
      }
      r.range = parameter_ranges(L, u);
      // Identifiability: the targets' sensitivity to each parameter over its range, in σ.
      Eigen::MatrixXd J(L.targets.size(), L.d);
      for (std::size_t t = 0; t < L.targets.size(); ++t)
        for (int k = 0; k < L.d; ++k)
          J(t, k) = r.sensitivity(t, k) * (c.parameters[k].upper - c.parameters[k].lower) / L.targets[t].sigma;
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
      const auto sv = svd.singularValues();
      const bool few = static_cast<int>(L.targets.size()) < L.d;
      if (few || sv.size() == 0 || sv[sv.size() - 1] < 0.05 * sv[0]) {
        const Eigen::VectorXd v = svd.matrixV().col(L.d - 1);
        std::string names;
        int named = 0;
        for (int k = 0; k < L.d; ++k)
          if (std::abs(v[k]) > 0.3) names += (names.empty() ? "" : ", ") + c.parameters[k].path, ++named;
        if (named == 1 && !few)
          r.warnings.push_back(fmt::format("not identifiable from these targets: {} barely changes them over its bounds; "
                                           "fix it, or add a target that responds to it", names));
        else
          r.warnings.push_back(fmt::format("not identifiable from these targets: {} can trade off against each other "
                                           "({}); add a target that responds differently (e.g. a packing density)",
                                           names.empty() ? "the parameters" : names,
                                           few ? "fewer targets than parameters" : "their sensitivities are nearly parallel"));
      }
      // A target the surrogate never brings into its band anywhere within the bounds.
      std::vector<double> lo(L.targets.size(), HUGE_VAL), hi(L.targets.size(), -HUGE_VAL);
      for (const auto& v : latin_hypercube(2000, L.d, c.seed * 7919 + 3)) {
        const std::vector<double> q = L.predicted(v);
        for (std::size_t t = 0; t < q.size(); ++t) lo[t] = std::min(lo[t], q[t]), hi[t] = std::max(hi[t], q[t]);
      }
      for (std::size_t t = 0; t < L.targets.size(); ++t) {
        const Target& tg = L.targets[t];
        const double band = c.within_sigma * tg.sigma;
        if (tg.value + band < lo[t] || tg.value - band > hi[t])
          r.warnings.push_back(fmt::format("{} = {:.4g} ± {:.3g} is out of reach within the bounds: the surrogate predicts "
                                           "{:.4g} … {:.4g} there; widen the bounds or calibrate another parameter",
                                           tg.quantity, tg.value, band, lo[t], hi[t]));
      }
    }
  }
  if (o.out_dir) {
    write_file_atomic(*o.out_dir / "calibration.json", to_json(r, c).dump(2) + "\n");
    write_plots(L, r, *o.out_dir);
  }
  return r;
}

nlohmann::json to_json(const CalibrationResult& r, const CalibrationConfig& c) {
  nlohmann::json j = {{"config", c.file.string()},
                      {"strategy", c.method.strategy},
                      {"algorithm", c.method.algorithm},
                      {"evaluations", r.history.size()},
                      {"converged", r.converged},
                      {"warnings", r.warnings}};
  for (std::size_t x = 0; x < c.experiments.size(); ++x)
    if (!c.experiments[x].measured_youngs.empty())  // its surface energies are measured-scale (eq. 5.1)
      j["measured_youngs_modulus_Pa"][std::to_string(x)] = c.experiments[x].measured_youngs;
  if (r.best < 0) return j;
  const Evaluation& b = r.history[r.best];
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < c.parameters.size(); ++k) {
    nlohmann::json p = {{"value", b.x[k]}, {"bounds", {c.parameters[k].lower, c.parameters[k].upper}},
                        {"unit", lab::parameter_unit(c.parameters[k].path)}};
    if (k < r.range.size()) p["uncertainty_range"] = {r.range[k].lower, r.range[k].upper};
    params[c.parameters[k].path] = p;
  }
  nlohmann::json targets = nlohmann::json::array();
  std::size_t t = 0;
  for (std::size_t x = 0; x < c.experiments.size(); ++x)
    for (const auto& tg : c.experiments[x].targets) {
      nlohmann::json row = {{"experiment", x},
                            {"test", c.experiments[x].test},
                            {"quantity", tg.quantity},
                            {"target", tg.value},
                            {"sigma", tg.sigma},
                            {"verified", b.mean[t]},
                            {"spread", b.spread[t]},
                            {"within_sigma", std::abs(b.mean[t] - tg.value) / tg.sigma}};
      if (const QuantityInfo* q = quantity_info(c.experiments[x].test, tg.quantity)) row["unit"] = q->unit;
      if (t < r.prediction.size()) {
        row["predicted"] = r.prediction[t].mean;
        row["predicted_sd"] = r.prediction[t].sd;
        nlohmann::json s = nlohmann::json::object();
        for (std::size_t k = 0; k < c.parameters.size(); ++k) s[c.parameters[k].path] = r.sensitivity(t, k);
        row["sensitivity"] = s;
      }
      targets.push_back(row);
      ++t;
    }
  j["best_evaluation"] = b.index;
  j["objective"] = b.objective;
  j["parameters"] = params;
  j["targets"] = targets;
  j["units"] = {{"parameters", "each parameter's unit"}, {"targets", "each target's unit"}, {"objective", "1"}};
  return j;
}

}  // namespace pb::calibrate
