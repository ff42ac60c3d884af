#include "pb/imaging/bins3d.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "pb/core/error.hpp"
#include "pb/imaging/mixing_indices.hpp"
#include "pb/core/atomic_file.hpp"
#include "pb/core/plot.hpp"
#include "report_json.hpp"

namespace pb::imaging {
namespace {

using detail::number_or_null;

/// Statistics of one material over a set of bins, by number or by mass.
nlohmann::json fraction_stats(const std::vector<int>& bins, const std::vector<std::vector<double>>& amount,
                              const std::vector<double>& count, int material, const std::vector<int>& bin_of,
                              const std::vector<int>& material_of, const std::vector<double>& weight, int nbins,
                              int draws, std::mt19937_64& rng, bool with_bins) {
  std::vector<double> c, n;
  double member = 0, total = 0;
  for (int k : bins) {
    double all = 0;
    for (const auto& a : amount) all += a[k];
    c.push_back(amount[material][k] / all);
    n.push_back(count[k]);
    member += amount[material][k];
    total += all;
  }
  const Spread s = spread(c);
  const double p = member / total;
  const double mean_n = std::accumulate(n.begin(), n.end(), 0.0) / n.size();
  const double cov_r = random_mixture_cov(p, n, draws, rng);
  // Permutation over the particles in these bins only (particles of unused bins would bias it).
  std::vector<int> restricted(bin_of.size(), -1);
  std::vector<bool> chosen(nbins, false);
  for (int k : bins) chosen[k] = true;
  for (std::size_t i = 0; i < bin_of.size(); ++i)
    if (bin_of[i] >= 0 && chosen[bin_of[i]]) restricted[i] = bin_of[i];
  const double cov_perm = permutation_cov(restricted, material_of, weight, nbins, material, draws, rng);
  const MixingIndices mi = mixing_indices(s.std * s.std, p, mean_n);
  nlohmann::json j = {{"P", p},
                      {"mean", s.mean},
                      {"std", s.std},
                      {"cov", number_or_null(s.cov)},
                      {"cov_r", number_or_null(cov_r)},
                      {"s_n", number_or_null(s.cov / cov_r)},
                      {"cov_r_permutation", number_or_null(cov_perm)},
                      {"s_n_permutation", number_or_null(s.cov / cov_perm)},
                      {"lacey", number_or_null(mi.lacey)},
                      {"ashton", number_or_null(mi.ashton)},
                      {"poole", number_or_null(mi.poole)}};
  if (with_bins) j["bins"] = c;
  return j;
}

}  // namespace

std::array<int, 3> parse_bins3(const std::string& text, const std::string& what) {
  int a = 0, b = 0, c = 0;
  char x1 = 0, x2 = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c%d%c", &a, &x1, &b, &x2, &c, &extra) != 5 || x1 != 'x' || x2 != 'x' || a < 1 ||
      b < 1 || c < 1)
    throw Error(fmt::format("{}: '{}' is not NXxNYxNZ with positive counts (e.g. 10x4x10)", what, text));
  return {a, b, c};
}

nlohmann::json analyse_bins3d(const ParticleSet& set, const Bins3dOptions& o) {
  require(!set.particles.empty(), "bins3d: no particles");
  require(o.draws >= 1, "--draws: must be at least 1");
  Eigen::AlignedBox3d box;
  if (o.region) box = *o.region;
  else
    for (const auto& p : set.particles) box.extend(p.position);
  const Eigen::Vector3d size = box.sizes();
  const auto [nx, ny, nz] = o.bins;
  const int nbins = nx * ny * nz;
  const int nmat = static_cast<int>(set.materials.size());
  std::vector<int> bin_of(set.particles.size(), -1), material_of(set.particles.size());
  std::vector<double> mass_of(set.particles.size()), ones(set.particles.size(), 1.0);
  std::vector<double> count(nbins, 0.0);
  std::vector<std::vector<double>> number(nmat, std::vector<double>(nbins, 0.0)), mass(nmat, std::vector<double>(nbins, 0.0));
  auto cell = [](double t, double lo, double len, int n) {
    if (len <= 0) return 0;
    return std::clamp(static_cast<int>(std::floor((t - lo) / len * n)), 0, n - 1);
  };
  long outside = 0;
  for (std::size_t i = 0; i < set.particles.size(); ++i) {
    const auto& p = set.particles[i];
    material_of[i] = p.material;
    mass_of[i] = p.mass;
    if (o.region && !box.contains(p.position)) {
      ++outside;
      continue;
    }
    const int ix = cell(p.position.x(), box.min().x(), size.x(), nx), iy = cell(p.position.y(), box.min().y(), size.y(), ny),
              iz = cell(p.position.z(), box.min().z(), size.z(), nz);
    const int b = (iy * nz + iz) * nx + ix;  // layer-major: layer iy holds nz rows of nx bins
    bin_of[i] = b;
    count[b] += 1;
    number[p.material][b] += 1;
    mass[p.material][b] += p.mass;
  }
  std::vector<int> used;
  std::vector<std::vector<int>> used_in_layer(ny);
  for (int b = 0; b < nbins; ++b)
    if (count[b] >= o.min_particles) used.push_back(b), used_in_layer[b / (nx * nz)].push_back(b);
  if (used.empty())
    throw Error(fmt::format("bins3d: no bin holds --min-particles {} particles; use fewer bins", o.min_particles));

  std::mt19937_64 rng(o.seed);
  std::vector<Eigen::Vector3d> positions;
  for (const auto& p : set.particles) positions.push_back(p.position);
  nlohmann::json materials = nlohmann::json::object();
  for (int m = 0; m < nmat; ++m) {
    std::vector<bool> member(set.particles.size());
    for (std::size_t i = 0; i < member.size(); ++i) member[i] = material_of[i] == m;
    const auto g = gmmi(positions, member, box.min());
    nlohmann::json e;
    e["number"] = fraction_stats(used, number, count, m, bin_of, material_of, ones, nbins, o.draws, rng, true);
    e["mass"] = fraction_stats(used, mass, count, m, bin_of, material_of, mass_of, nbins, o.draws, rng, true);
    e["gmmi"] = {{"x", number_or_null(g[0])}, {"y", number_or_null(g[1])}, {"z", number_or_null(g[2])},
                 {"mean", number_or_null(g[3])}};
    e["particles"] = std::count(material_of.begin(), material_of.end(), m);
    materials[set.materials[m]] = e;
  }
  nlohmann::json layers = nlohmann::json::array();
  for (int l = 0; l < ny; ++l) {
    nlohmann::json layer = {{"layer", l},
                            {"y_min", box.min().y() + size.y() * l / ny},
                            {"y_max", box.min().y() + size.y() * (l + 1) / ny},
                            {"bins_used", used_in_layer[l].size()}};
    nlohmann::json lm = nlohmann::json::object();
    if (!used_in_layer[l].empty())
      for (int m = 0; m < nmat; ++m)
        lm[set.materials[m]] = {
            {"number", fraction_stats(used_in_layer[l], number, count, m, bin_of, material_of, ones, nbins, o.draws, rng, false)},
            {"mass", fraction_stats(used_in_layer[l], mass, count, m, bin_of, material_of, mass_of, nbins, o.draws, rng, false)}};
    layer["materials"] = lm;
    layers.push_back(layer);
  }
  nlohmann::json bins = nlohmann::json::array();
  for (int b : used) {
    nlohmann::json nb = nlohmann::json::object(), mb = nlohmann::json::object();
    for (int m = 0; m < nmat; ++m) nb[set.materials[m]] = number[m][b], mb[set.materials[m]] = mass[m][b];
    bins.push_back({{"bin", b}, {"ix", b % nx}, {"iz", (b / nx) % nz}, {"iy", b / (nx * nz)}, {"particles", count[b]},
                    {"number", nb}, {"mass", mb}});
  }
  return {{"region", {{"min", {box.min().x(), box.min().y(), box.min().z()}}, {"max", {box.max().x(), box.max().y(), box.max().z()}}}},
          {"bins", {{"nx", nx}, {"ny", ny}, {"nz", nz}}},
          {"bins_total", nbins},
          {"bins_used", used.size()},
          {"bins_dropped", nbins - static_cast<int>(used.size())},
          {"dropped_reason", fmt::format("fewer than --min-particles {} particles", o.min_particles)},
          {"particles", set.particles.size()},
          {"particles_outside_region", outside},
          {"mass_basis", set.mass_basis},
          {"cov_r_source", "particle count per bin (exact)"},
          {"random_draws", o.draws},
          {"seed", o.seed},
          {"materials", materials},
          {"layers", layers},
          {"bin_counts", bins},
          {"units", {{"lengths", "m"}, {"mass", "kg"}, {"fractions", "1"}}}};
}

void write_bins3d(const std::filesystem::path& json_path, const nlohmann::json& report) {
  write_file_atomic(json_path, report.dump(2) + "\n");
  plot::Figure f;
  f.title = "CoV per depth layer and material, by number";
  f.x_label = "depth layer (0: the front, at y_min)";
  f.y_label = "CoV [-]";
  const auto& layers = report.at("layers");
  const auto& materials = report.at("materials");
  const double n = std::max<std::size_t>(1, materials.size()), w = 0.8 / n;
  int k = 0;
  for (const auto& [name, unused] : materials.items()) {
    plot::Series bars, random;
    bars.style = plot::Series::Style::bars;
    bars.bar_width = 0.9 * w;
    bars.colour = 2 + k % 7;
    random.colour = 1;
    bars.label = name;
    if (k == 0) random.label = "CoV_r, random mixture of the same counts";
    for (const auto& layer : layers) {
      const auto& lm = layer.at("materials");
      if (!lm.contains(name) || !lm[name]["number"]["cov"].is_number()) continue;
      const double x = layer["layer"].get<double>() - 0.4 + (k + 0.5) * w;
      bars.x.push_back(x), bars.y.push_back(lm[name]["number"]["cov"].get<double>());
      if (lm[name]["number"]["cov_r"].is_number()) random.x.push_back(x), random.y.push_back(lm[name]["number"]["cov_r"].get<double>());
    }
    f.series.push_back(bars);
    f.series.push_back(random);
    ++k;
  }
  auto png = json_path;
  png.replace_extension(".png");
  plot::write_png(png, f);
}

}  // namespace pb::imaging
