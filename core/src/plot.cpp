// PLplot is confined to this file.
#include "pb/core/plot.hpp"

#include <fmt/format.h>
#include <plstream.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "pb/core/error.hpp"

namespace pb::plot {
namespace {

// Okabe–Ito colours (colour-blind safe), after white (0) and black (1 is remapped).
constexpr int kPalette[9][3] = {{255, 255, 255}, {0, 0, 0},     {0, 114, 178},  {213, 94, 0},  {0, 158, 115},
                                {204, 121, 167}, {230, 159, 0}, {86, 180, 233}, {120, 120, 120}};

/// A PNG stream on a temporary file beside `path`, renamed over it when closed.
class PngStream {
 public:
  PngStream(const std::filesystem::path& path, int w, int h)
      : path_(path), tmp_(path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid())) {
    s_ = std::make_unique<plstream>();
    s_->sdev("pngcairo");
    s_->sfnam(tmp_.string().c_str());
    s_->spage(0, 0, w, h, 0, 0);
    for (int i = 0; i < 9; ++i) s_->scol0(i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
    s_->init();
    s_->schr(0, 0.9);
  }
  plstream& operator*() { return *s_; }
  plstream* operator->() { return s_.get(); }
  void finish() {
    s_.reset();  // closes the file
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) {
      std::filesystem::remove(tmp_, ec);
      throw Error(fmt::format("{}: cannot write the plot", path_.string()));
    }
  }
  ~PngStream() {
    if (s_) {
      s_.reset();
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }

 private:
  std::filesystem::path path_, tmp_;
  std::unique_ptr<plstream> s_;
};

double bar_width(const Series& s) {
  if (s.bar_width > 0) return s.bar_width;
  std::vector<double> x(s.x);
  std::sort(x.begin(), x.end());
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i] > x[i - 1]) gap = std::min(gap, x[i] - x[i - 1]);
  return std::isfinite(gap) ? 0.8 * gap : 0.8;
}

void padded(double& lo, double& hi) {
  if (!(hi > lo)) {
    const double c = std::isfinite(lo) ? lo : 0.0, d = std::max(1e-12, std::abs(c) * 0.05 + 1e-12);
    lo = c - d, hi = c + d;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad, hi += pad;
}

}  // namespace

void write_png(const std::filesystem::path& path, const Figure& f) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto take_y = [&](double y) {
    if (std::isfinite(y) && (!f.log_y || y > 0)) y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& s : f.series) {
    const double half_bar = s.style == Series::Style::bars ? 0.5 * bar_width(s) : 0.0;
    for (double x : s.x)
      if (std::isfinite(x)) x0 = std::min(x0, x - half_bar), x1 = std::max(x1, x + half_bar);
    if (s.style == Series::Style::bars && !f.log_y) take_y(0.0);
    for (double y : s.y) take_y(y);
    for (double y : s.y_low) take_y(y);
    for (double y : s.y_high) take_y(y);
  }
  for (const auto& b : f.bands) take_y(b.low), take_y(b.high);
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = f.log_y ? 1 : 0, y1 = f.log_y ? 10 : 1;
  auto ty = [&](double y) { return f.log_y ? std::log10(std::max(y, 1e-300)) : y; };
  double ly0 = ty(y0), ly1 = ty(y1);
  padded(x0, x1);
  padded(ly0, ly1);
  // Head room for the legend rows, so they do not cover the data.
  int rows = static_cast<int>(f.notes.size());
  for (const auto& s : f.series) rows += s.label.empty() ? 0 : 1;
  for (const auto& b : f.bands) rows += b.label.empty() ? 0 : 1;
  const double per_row = 23.0 / (0.775 * f.height);  // one legend row (about 23 px) over the plot box height
  const double free = std::max(0.3, 1.0 - per_row * (rows + 1));
  ly1 = ly0 + (ly1 - ly0) / free;
  PngStream ps(path, f.width, f.height);
  ps->col0(1);
  ps->env(x0, x1, ly0, ly1, 0, f.log_y ? 20 : 0);
  ps->lab(f.x_label.c_str(), f.y_label.c_str(), f.title.c_str());
  int legend_row = 0;
  auto legend = [&](const std::string& text, int colour) {
    if (text.empty()) return;
    ps->col0(colour);
    ps->mtex("t", -1.5 - 1.3 * legend_row++, 0.03, 0.0, text.c_str());
  };
  for (const auto& b : f.bands) {
    const double bx[4] = {x0, x1, x1, x0}, by[4] = {ty(b.low), ty(b.low), ty(b.high), ty(b.high)};
    ps->col0(8);
    ps->lsty(2);
    ps->line(2, bx, by);
    ps->line(2, bx + 2, by + 2);
    ps->lsty(1);
    legend(b.label, 8);
  }
  for (const auto& s : f.series) {
    std::vector<double> y(s.y.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = ty(s.y[i]);
    ps->col0(s.colour);
    const int n = static_cast<int>(std::min(s.x.size(), y.size()));
    if (s.style == Series::Style::points) {
      ps->poin(n, s.x.data(), y.data(), 17);
    } else if (s.style == Series::Style::bars) {
      const double w = bar_width(s), base = f.log_y ? ly0 : 0.0;
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(y[i])) continue;
        const double bx[4] = {s.x[i] - 0.5 * w, s.x[i] + 0.5 * w, s.x[i] + 0.5 * w, s.x[i] - 0.5 * w};
        const double by[4] = {base, base, y[i], y[i]};
        ps->fill(4, bx, by);
      }
    } else {
      ps->lsty(s.style == Series::Style::dashed ? 2 : 1);
      ps->width(2);
      ps->line(n, s.x.data(), y.data());
      ps->width(1);
      ps->lsty(1);
    }
    if (s.y_low.size() == s.x.size() && s.y_high.size() == s.x.size()) {
      std::vector<double> lo(n), hi(n);
      for (int i = 0; i < n; ++i) lo[i] = ty(s.y_low[i]), hi[i] = ty(s.y_high[i]);
      ps->erry(n, s.x.data(), lo.data(), hi.data());
    }
    legend(s.label, s.colour);
  }
  for (const auto& note : f.notes) legend(note, 1);
  ps.finish();
}

void write_png(const std::filesystem::path& path, const Map& m) {
  const int nx = static_cast<int>(m.z.size()), ny = nx > 0 ? static_cast<int>(m.z[0].size()) : 0;
  if (nx < 1 || ny < 1) throw Error(fmt::format("{}: a map needs at least one value", path.string()));
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (const auto& row : m.z)
    for (double v : row)
      if (std::isfinite(v)) zmin = std::min(zmin, v), zmax = std::max(zmax, v);
  if (m.z_max > m.z_min) zmin = m.z_min, zmax = m.z_max;
  if (!std::isfinite(zmin)) zmin = 0;
  if (!(zmax > zmin)) zmax = zmin + 1;
  // NaN cells (no data) below the plotted range: imagefr leaves them out, over a grey ground.
  const double no_data = zmin - 1e3 * (zmax - zmin) - 1;
  // imagefr places cell (i, j) at [xmin + i dx, xmin + (i + 1) dx] with dx = (xmax − xmin)/(nx − 1):
  // one more (repeated) column and row puts the nx × ny cells exactly on the map's range.
  std::vector<std::vector<double>> z(nx + 1, std::vector<double>(ny + 1));
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) {
      const double v = m.z[std::min(i, nx - 1)][std::min(j, ny - 1)];
      z[i][j] = std::isfinite(v) ? std::clamp(v, zmin, zmax) : no_data;
    }
  PngStream ps(path, m.width, m.height);
  // Viridis at five stops: dark violet (low) → blue → teal → green → yellow (high).
  const double pos[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const double r[5] = {68 / 255., 59 / 255., 33 / 255., 94 / 255., 253 / 255.};
  const double g[5] = {1 / 255., 82 / 255., 145 / 255., 201 / 255., 231 / 255.};
  const double b[5] = {84 / 255., 139 / 255., 140 / 255., 98 / 255., 37 / 255.};
  ps->scmap1l(true, 5, pos, r, g, b, nullptr);
  ps->adv(0);
  ps->vpor(0.1, 0.8, 0.12, 0.9);
  ps->wind(m.x0, m.x1, m.y0, m.y1);
  const double gx[4] = {m.x0, m.x1, m.x1, m.x0}, gy[4] = {m.y0, m.y0, m.y1, m.y1};
  ps->col0(8);
  ps->fill(4, gx, gy);
  std::vector<const double*> rows(nx + 1);
  for (int i = 0; i <= nx; ++i) rows[i] = z[i].data();
  ps->imagefr(rows.data(), nx + 1, ny + 1, m.x0, m.x1, m.y0, m.y1, zmin, zmax, zmin, zmax, nullptr, nullptr);
  ps->col0(1);
  ps->box("bcnst", 0, 0, "bcnstv", 0, 0);
  ps->lab(m.x_label.c_str(), m.y_label.c_str(), m.title.c_str());
  if (!m.px.empty()) {
    ps->col0(0);
    ps->poin(static_cast<int>(std::min(m.px.size(), m.py.size())), m.px.data(), m.py.data(), 17);
  }
  // The colour bar, with the value scale.
  ps->vpor(0.86, 0.9, 0.12, 0.9);
  ps->wind(0, 1, zmin, zmax);
  std::vector<double> bar(64);
  for (int k = 0; k < 64; ++k) bar[k] = zmin + (zmax - zmin) * k / 63.0;
  std::vector<const double*> bar_rows = {bar.data(), bar.data()};
  ps->imagefr(bar_rows.data(), 2, 64, 0, 1, zmin, zmax, zmin, zmax, zmin, zmax, nullptr, nullptr);
  ps->col0(1);
  ps->box("bc", 0, 0, "bcmstv", 0, 0);
  ps->mtex("r", 4.0, 0.5, 0.5, m.value_label.c_str());
  ps.finish();
}

}  // namespace pb::plot
