// powderbench grain KIND — write one of the project's synthetic test grains as STL (mm).
#include <fmt/format.h>

#include "commands.hpp"
#include "pb/core/log.hpp"
#include "pb/core/mass_properties.hpp"
#include "pb/shapegen/mass_properties.hpp"
#include "pb/shapegen/mesh_io.hpp"
#include "pb/shapegen/synthetic_grains.hpp"

namespace pb::app {

void add_grain_command(CLI::App& app, Action& action) {
  struct Args {
    std::string kind, output;
    int triangles = 60000;
    double dv_mm = 0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("grain", "Write a synthetic test grain as binary STL in mm "
                                          "(ellipsoid, bumpy, peanut, agglomerate, sphere, box, capsule, tetrahedron)");
  cmd->add_option("kind", a->kind, "Grain kind")->required();
  cmd->add_option("-o,--output", a->output, "Output STL")->required();
  cmd->add_option("--triangles", a->triangles, "Approximate triangle count")->check(CLI::Range(20, 5000000))->capture_default_str();
  cmd->add_option("--dv-mm", a->dv_mm, "Scale the grain to this volume-equivalent diameter [mm] (default: as generated)")
      ->check(CLI::PositiveNumber);
  cmd->callback([&action, a] {
    action = [a] {
      const auto mesh = shapegen::make_test_grain(a->kind, a->triangles);
      shapegen::TriMesh m = mesh;
      shapegen::scale_mesh(m, 1e-3);
      if (a->dv_mm > 0) shapegen::scale_mesh(m, a->dv_mm * 1e-3 / equivalent_diameter(shapegen::mesh_mass_properties(m).volume));
      shapegen::write_stl_binary(a->output, m, 1e-3);
      log::info("grain: wrote {} ({} triangles, mm)", a->output, mesh.faces.size());
      return 0;
    };
  });
}

}  // namespace pb::app
