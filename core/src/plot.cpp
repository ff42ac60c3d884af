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
    for (double x : s.x)
      if (std::isfinite(x)) x0 = std::min(x0, x), x1 = std::max(x1, x);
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
    if (s.style == Series::Style::points) ps->poin(n, s.x.data(), y.data(), 17);
    else {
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
  ps.finish();
}

void write_png(const std::filesystem::path& path, const Map& m) {
  const int nx = static_cast<int>(m.z.size()), ny = nx > 0 ? static_cast<int>(m.z[0].size()) : 0;
  if (nx < 2 || ny < 2) throw Error(fmt::format("{}: a map needs at least 2 × 2 values", path.string()));
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (const auto& row : m.z)
    for (double v : row)
      if (std::isfinite(v)) zmin = std::min(zmin, v), zmax = std::max(zmax, v);
  if (!(zmax > zmin)) zmax = zmin + 1;
  PngStream ps(path, m.width, m.height);
  // Viridis-like colour map: dark blue (low) → green → yellow (high).
  const double pos[3] = {0.0, 0.5, 1.0}, r[3] = {0.27, 0.13, 0.99}, g[3] = {0.0, 0.57, 0.91}, b[3] = {0.33, 0.55, 0.14};
  ps->scmap1l(true, 3, pos, r, g, b, nullptr);
  ps->adv(0);
  ps->vpor(0.1, 0.8, 0.12, 0.9);
  ps->wind(m.x0, m.x1, m.y0, m.y1);
  std::vector<const double*> rows(nx);
  for (int i = 0; i < nx; ++i) rows[i] = m.z[i].data();
  ps->image(rows.data(), nx, ny, m.x0, m.x1, m.y0, m.y1, zmin, zmax, m.x0, m.x1, m.y0, m.y1);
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
  ps->image(bar_rows.data(), 2, 64, 0, 1, zmin, zmax, zmin, zmax, 0, 1, zmin, zmax);
  ps->col0(1);
  ps->box("bc", 0, 0, "bcmstv", 0, 0);
  ps->mtex("r", 4.0, 0.5, 0.5, m.value_label.c_str());
  ps.finish();
}

}  // namespace pb::plot
