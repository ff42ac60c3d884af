#include "pb/shapegen/sweep_report.hpp"

#include <fmt/format.h>

#include "pb/core/atomic_file.hpp"
#include "pb/core/plot.hpp"

namespace pb::shapegen {

void write_sweep_report(const std::filesystem::path& clump_json, const std::vector<Clump>& clumps) {
  auto stem = clump_json;
  stem.replace_extension();  // x.clump.json → x.clump
  std::string csv =
      "n_spheres,iou [1],volume_ratio [1],centroid_offset [d_v],surface_distance_mean [d_v],surface_distance_max [d_v],"
      "inertia_error [1],seconds [s]\n";
  plot::Series iou, volume, inertia;
  for (const auto& c : clumps) {
    const auto& q = c.quality;
    const double n = static_cast<double>(c.spheres.size());
    csv += fmt::format("{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g}\n", c.spheres.size(), q.iou, q.volume_ratio,
                       q.centroid_offset, q.surface_distance_mean, q.surface_distance_max, q.inertia_error, c.seconds);
    iou.x.push_back(n), iou.y.push_back(q.iou);
    volume.x.push_back(n), volume.y.push_back(q.volume_ratio);
    inertia.x.push_back(n), inertia.y.push_back(q.inertia_error);
  }
  write_file_atomic(stem.string() + "_sweep.csv", csv);
  plot::Figure f;
  f.title = fmt::format("{}: clump quality vs number of spheres", clump_json.filename().string());
  f.x_label = "spheres N";
  f.y_label = "[-]";
  iou.label = "IoU with the mesh";
  volume.label = "volume ratio (clump / mesh)";
  inertia.label = "inertia error (largest relative, principal moments)";
  iou.style = volume.style = inertia.style = plot::Series::Style::line;
  iou.colour = 2, volume.colour = 3, inertia.colour = 4;
  f.series = {iou, volume, inertia};
  f.bands = {{1.0, 1.0, "1 (a perfect match for IoU and volume ratio)"}};
  plot::write_png(stem.string() + "_sweep.png", f);
}

}  // namespace pb::shapegen
