#include "lab_plots.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>

#include "pb/core/plot.hpp"

namespace pb::lab {

const std::vector<Headline>& headline_quantities() {
  static const std::vector<Headline> h = {
      {"angle_of_repose_deg", "deg", "angle of repose, study method"},
      {"angle_of_repose_fit_deg", "deg", "angle of repose, line fit"},
      {"bulk_density", "kg/m^3", "bulk density"},
      {"bulk_density_core", "kg/m^3", "bulk density (core)"},
      {"solid_fraction_core", "1", "solid fraction (core)"},
      {"restitution", "1", "restitution coefficient"},
      {"discharge_time", "s", "discharge time"},
      {"mass_flow_rate", "kg/s", "mass flow rate"},
      {"dynamic_angle_deg", "deg", "dynamic angle of repose (drum)"}};
  return h;
}

namespace {

plot::Series line(std::vector<double> x, std::vector<double> y, int colour, std::string label,
                  plot::Series::Style style = plot::Series::Style::line) {
  plot::Series s;
  s.x = std::move(x), s.y = std::move(y), s.colour = colour, s.label = std::move(label), s.style = style;
  return s;
}

/// Study-method line (through the 10 % and 90 % points) and least-squares line of one side.
void add_side(plot::Figure& f, const SlopeMeasurement& m, const char* side, int colour) {
  if (!m.valid) return;
  const double z10 = m.z_low + 0.1 * (m.z_top - m.z_low), z90 = m.z_low + 0.9 * (m.z_top - m.z_low);
  f.series.push_back(line({m.x10 * 1e3, m.x90 * 1e3}, {z10 * 1e3, z90 * 1e3}, colour,
                          fmt::format("{}: study method {:.2f} deg (10-90 % window)", side, m.angle_deg)));
  f.series.push_back(line({m.x10 * 1e3, m.x10 * 1e3}, {0, m.z_top * 1e3}, 8, "", plot::Series::Style::dashed));
  f.series.push_back(line({m.x90 * 1e3, m.x90 * 1e3}, {0, m.z_top * 1e3}, 8, "", plot::Series::Style::dashed));
  if (std::isfinite(m.fit_a) && std::isfinite(m.fit_b))
    f.series.push_back(line({m.x10 * 1e3, m.x90 * 1e3}, {(m.fit_a + m.fit_b * m.x10) * 1e3, (m.fit_a + m.fit_b * m.x90) * 1e3},
                            colour + 1, fmt::format("{}: line fit {:.2f} deg, R2 {:.3f}", side, m.fit_angle_deg, m.r2),
                            plot::Series::Style::dashed));
}

}  // namespace

void plot_heap(const std::filesystem::path& dir, const HeapResult& r) {
  plot::Figure f;
  f.title = fmt::format("heap: angle of repose {:.2f} deg (line fit {:.2f} deg)", r.angle.angle_deg, r.angle.fit_angle_deg);
  f.x_label = "x across the box [mm]";
  f.y_label = "surface height [mm]";
  plot::Series prof;
  prof.label = fmt::format("surface (top of the highest sphere per {:.2f} mm column)", r.profile.column_width * 1e3);
  for (std::size_t i = 0; i < r.profile.height.size(); ++i)
    if (std::isfinite(r.profile.height[i])) prof.x.push_back(r.profile.x_of(i) * 1e3), prof.y.push_back(r.profile.height[i] * 1e3);
  f.series.push_back(prof);
  add_side(f, r.angle.left, "left", 2);
  add_side(f, r.angle.right, "right", 4);
  f.notes.push_back(fmt::format("height {:.1f} mm, bulk density {:.0f} kg/m3, grey: the windows", r.angle.height * 1e3,
                                r.bulk_density));
  plot::write_png(dir / "heap.png", f);

  if (r.outlet.time.empty()) return;
  plot::Figure o;
  o.title = fmt::format("mass fraction per material leaving the funnel ({:.3g} s bins)", r.outlet.bin_seconds);
  o.x_label = "time [s]";
  o.y_label = "mass fraction [-]";
  int colour = 2;
  for (const auto& [name, fraction] : r.outlet.fraction) {
    std::vector<double> t, y;
    for (std::size_t k = 0; k < fraction.size(); ++k)
      if (r.outlet.mass[k] > 0) t.push_back(r.outlet.time[k]), y.push_back(fraction[k]);
    o.series.push_back(line(t, y, colour, name));
    o.series.push_back(line(t, y, colour++, "", plot::Series::Style::points));
  }
  plot::write_png(dir / "outlet.png", o);
}

void plot_discharge(const std::filesystem::path& dir, const DischargeResult& r) {
  plot::Figure f;
  f.title = fmt::format("discharge: {:.2f} g in {:.3f} s{}", r.discharged_mass * 1e3, r.discharge_time,
                        r.jammed ? " (jammed)" : "");
  f.x_label = "time after opening [s]";
  f.y_label = "discharged mass [g]";
  std::vector<double> m_g(r.curve_mass.size());
  for (std::size_t k = 0; k < m_g.size(); ++k) m_g[k] = r.curve_mass[k] * 1e3;
  f.series.push_back(line(r.curve_time, m_g, 2, "discharged mass"));
  if (r.mass_flow_rate > 0 && r.rate_window[1] > r.rate_window[0]) {
    const double t0 = r.rate_window[0], t1 = r.rate_window[1];
    f.series.push_back(line({t0, t1}, {(r.rate_intercept + r.mass_flow_rate * t0) * 1e3, (r.rate_intercept + r.mass_flow_rate * t1) * 1e3},
                            4, fmt::format("steady rate {:.2f} g/s (line fit over 20-80 % of the mass)", r.mass_flow_rate * 1e3),
                            plot::Series::Style::dashed));
  }
  f.bands = {{0.2 * r.discharged_mass * 1e3, 0.8 * r.discharged_mass * 1e3, "20 % and 80 % of the discharged mass"}};
  plot::write_png(dir / "discharge.png", f);
}

namespace {

/// The value of a headline quantity in a run or replicate summary, with its spread.
bool headline_value(const nlohmann::json& result, const char* key, double& value, double& spread) {
  const bool summary = result.contains("mean");
  const nlohmann::json& v = summary ? result["mean"] : result;
  if (!v.contains(key) || !v[key].is_number()) return false;
  value = v[key].get<double>();
  spread = summary && result["std"].contains(key) ? result["std"][key].get<double>() : 0.0;
  return std::isfinite(value);
}

}  // namespace

void plot_sweep(const std::filesystem::path& dir, const std::string& kind, const nlohmann::json& sweep) {
  const auto& paths = sweep.at("sweep");
  const auto& runs = sweep.at("runs");
  if (runs.empty() || paths.empty()) return;
  const std::string x_path = paths[0].get<std::string>();
  bool numeric = true;
  for (const auto& run : runs) numeric = numeric && run["parameters"][x_path].is_number();
  for (const auto& h : headline_quantities()) {
    // One series per combination of the other swept values.
    std::map<std::string, plot::Series> by_rest;
    bool any = false, spread_any = false;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      double v = 0, sd = 0;
      if (!headline_value(runs[k]["result"], h.key, v, sd)) continue;
      std::string rest;
      for (std::size_t p = 1; p < paths.size(); ++p)
        rest += (rest.empty() ? "" : ", ") + paths[p].get<std::string>() + " = " + runs[k]["parameters"][paths[p].get<std::string>()].dump();
      auto& s = by_rest[rest];
      s.x.push_back(numeric ? runs[k]["parameters"][x_path].get<double>() : static_cast<double>(k));
      s.y.push_back(v), s.y_low.push_back(v - sd), s.y_high.push_back(v + sd);
      any = true;
      spread_any = spread_any || sd > 0;
    }
    if (!any) continue;
    plot::Figure f;
    f.title = fmt::format("{}: {} vs {}", kind, h.label, x_path);
    f.x_label = numeric ? x_path : x_path + " (sweep point; values in the CSV)";
    f.y_label = fmt::format("{} [{}]", h.key, h.unit);
    int colour = 2;
    for (auto& [rest, s] : by_rest) {
      s.label = rest.empty() ? (spread_any ? "mean +/- std over the replicates" : "one run per point") : rest;
      s.colour = colour;
      plot::Series joined = s;
      joined.style = plot::Series::Style::line;
      joined.label.clear();
      joined.y_low.clear(), joined.y_high.clear();
      f.series.push_back(joined);
      f.series.push_back(s);
      colour = colour % 7 + 2;
    }
    plot::write_png(dir / fmt::format("{}_sweep_{}.png", kind, h.key), f);
  }
}

void plot_replicates(const std::filesystem::path& dir, const std::string& kind, const nlohmann::json& summary) {
  const auto& runs = summary.at("runs");
  plot::Figure f;
  f.title = fmt::format("{}: {} replicates, each value over its mean", kind, runs.size());
  f.x_label = "seed";
  f.y_label = "value / mean [-]";
  int colour = 2;
  for (const auto& h : headline_quantities()) {
    double mean = 0, sd = 0;
    if (!headline_value(summary, h.key, mean, sd) || mean == 0) continue;
    plot::Series s;
    for (const auto& run : runs) {
      double v = 0, unused = 0;
      if (headline_value(run, h.key, v, unused)) s.x.push_back(run.value("seed", 0.0)), s.y.push_back(v / mean);
    }
    s.label = fmt::format("{}: {:.4g} +/- {:.2g} {}", h.key, mean, sd, h.unit);
    s.colour = colour;
    colour = colour % 7 + 2;
    f.series.push_back(s);
  }
  if (f.series.empty()) return;
  plot::write_png(dir / fmt::format("{}_replicates.png", kind), f);
}

void plot_segregation_vs_time(const std::filesystem::path& dir, const nlohmann::json& series) {
  const auto& times = series.at("time");
  const auto& states = series.at("states");
  if (states.empty()) return;
  plot::Figure f;
  f.title = "Segregation during vibration: CoV per material";
  f.x_label = "time [s]";
  f.y_label = "CoV [-]";
  // (part, how to reach a material's CoV in a state, line style)
  struct Part {
    const char* label;
    plot::Series::Style style;
    std::function<const nlohmann::json*(const nlohmann::json&, const std::string&)> cov;
  };
  auto at = [](const nlohmann::json& j, std::initializer_list<const char*> path) -> const nlohmann::json* {
    const nlohmann::json* p = &j;
    for (const char* k : path) {
      if (!p->is_object() || !p->contains(k)) return nullptr;
      p = &(*p)[k];
    }
    return p->is_number() ? p : nullptr;
  };
  const std::vector<Part> parts = {
      {"front view", plot::Series::Style::line,
       [&](const nlohmann::json& s, const std::string& m) {
         return s.contains("front_view") ? at(s["front_view"]["materials"], {m.c_str(), "cov"}) : nullptr;
       }},
      {"front layer", plot::Series::Style::dashed,
       [&](const nlohmann::json& s, const std::string& m) { return at(s["front_layer"]["materials"], {m.c_str(), "number", "cov"}); }},
      {"whole heap", plot::Series::Style::points,
       [&](const nlohmann::json& s, const std::string& m) { return at(s["whole"]["materials"], {m.c_str(), "number", "cov"}); }}};
  int colour = 2;
  for (const auto& [name, unused] : states.front().at("whole").at("materials").items()) {
    for (const auto& part : parts) {
      plot::Series line;
      line.style = part.style;
      line.colour = colour;
      line.label = fmt::format("{} {}", name, part.label);
      for (std::size_t k = 0; k < states.size(); ++k)
        if (const auto* v = part.cov(states[k], name)) line.x.push_back(times[k].get<double>()), line.y.push_back(v->get<double>());
      if (!line.x.empty()) f.series.push_back(line);
    }
    colour = colour % 7 + 2;
  }
  if (!f.series.empty()) plot::write_png(dir / "cov_vs_time.png", f);
}

}  // namespace pb::lab
