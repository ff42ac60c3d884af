#include "pb/core/point_cloud_vtp.hpp"
#include "pb/shapegen/clump_io.hpp"

namespace pb::shapegen {

void write_spheres_vtp(const std::filesystem::path& path, const std::vector<Sphere>& spheres) {
  PointCloud cloud;
  std::vector<double> radius, diameter;
  for (const auto& s : spheres) {
    cloud.points.push_back(s.centre);
    radius.push_back(s.radius);
    diameter.push_back(2 * s.radius);
  }
  cloud.scalars = {{"radius", radius}, {"diameter", diameter}};
  cloud.active_scalars = "radius";
  write_point_cloud_vtp(path, cloud);
}

}  // namespace pb::shapegen
