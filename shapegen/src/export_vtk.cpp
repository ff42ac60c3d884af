// VTK translation unit: ParaView-readable sphere centres with radius arrays.
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"
#include "pb/shapegen/clump_io.hpp"

namespace pb::shapegen {

void write_spheres_vtp(const std::filesystem::path& path, const std::vector<Sphere>& spheres) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> radius, diameter;
  radius->SetName("radius");
  diameter->SetName("diameter");
  for (const auto& s : spheres) {
    points->InsertNextPoint(s.centre.x(), s.centre.y(), s.centre.z());
    radius->InsertNextValue(s.radius);
    diameter->InsertNextValue(2 * s.radius);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(diameter);
  poly->GetPointData()->SetActiveScalars("radius");
  write_file_atomic_via(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw binary: far faster than base64
    if (writer->Write() != 1) throw Error(fmt::format("cannot write '{}'", path.string()));
  });
}

}  // namespace pb::shapegen
