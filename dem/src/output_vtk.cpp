// VTK translation unit: element spheres as ParaView-readable PolyData.
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkCellArray.h>

#include <fmt/format.h>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/dem/run.hpp"

namespace pb::dem {

void write_spheres_vtp(const std::filesystem::path& path, const Simulation& sim) {
  const auto& b = sim.bodies();
  const auto& e = sim.elements();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(e.size()));
  vtkNew<vtkDoubleArray> radius, velocity;
  radius->SetName("radius");
  radius->SetNumberOfTuples(static_cast<vtkIdType>(e.size()));
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  velocity->SetNumberOfTuples(static_cast<vtkIdType>(e.size()));
  vtkNew<vtkIntArray> particle, material;
  particle->SetName("particle");
  particle->SetNumberOfTuples(static_cast<vtkIdType>(e.size()));
  material->SetName("material");
  material->SetNumberOfTuples(static_cast<vtkIdType>(e.size()));
  vtkNew<vtkCellArray> verts;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const int i = e.body[k];
    const auto id = static_cast<vtkIdType>(k);
    points->SetPoint(id, e.x[k].data());
    radius->SetValue(id, e.r[k]);
    velocity->SetTuple(id, b.v[i].data());
    particle->SetValue(id, static_cast<int>(b.id[i]));
    material->SetValue(id, b.material[i]);
    verts->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(velocity);
  poly->GetPointData()->AddArray(particle);
  poly->GetPointData()->AddArray(material);
  poly->GetPointData()->SetActiveScalars("radius");
  write_file_atomic_via(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw binary, ~50x faster than base64
    if (writer->Write() != 1) throw Error(fmt::format("dem: cannot write '{}'", path.string()));
  });
}

}  // namespace pb::dem
