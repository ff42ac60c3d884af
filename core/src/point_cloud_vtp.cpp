// VTK translation unit: point clouds as XML PolyData.
#include "pb/core/point_cloud_vtp.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include "pb/core/atomic_file.hpp"
#include "pb/core/error.hpp"

namespace pb {

void write_point_cloud_vtp(const std::filesystem::path& path, const PointCloud& cloud) {
  const auto n = static_cast<vtkIdType>(cloud.points.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < n; ++i) {
    points->SetPoint(i, cloud.points[i].data());
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  for (const auto& [name, values] : cloud.scalars) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, values[i]);
    poly->GetPointData()->AddArray(a);
  }
  for (const auto& [name, values] : cloud.integers) {
    vtkNew<vtkIntArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) a->SetValue(i, values[i]);
    poly->GetPointData()->AddArray(a);
  }
  for (const auto& [name, values] : cloud.vectors) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) a->SetTuple(i, values[i].data());
    poly->GetPointData()->AddArray(a);
  }
  if (!cloud.active_scalars.empty()) poly->GetPointData()->SetActiveScalars(cloud.active_scalars.c_str());
  for (const auto& [name, values] : cloud.field_strings) {
    vtkNew<vtkStringArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
    poly->GetFieldData()->AddArray(a);
  }
  write_file_atomic_via(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    if (writer->Write() != 1) throw Error(fmt::format("cannot write '{}'", path.string()));
  });
}

}  // namespace pb
