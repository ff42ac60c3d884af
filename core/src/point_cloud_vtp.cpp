// VTK translation unit: point clouds as XML PolyData.
#include "pb/core/point_cloud_vtp.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataSetAttributes.h>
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
namespace {

void add_field_strings(vtkPolyData* poly, const std::vector<std::pair<std::string, std::vector<std::string>>>& fields) {
  for (const auto& [name, values] : fields) {
    vtkNew<vtkStringArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
    poly->GetFieldData()->AddArray(a);
  }
}

/// Named integer arrays of `count` values each, added to point or cell data.
void add_int_arrays(vtkDataSetAttributes* data, const std::vector<std::pair<std::string, std::vector<int>>>& arrays,
                    std::size_t count) {
  for (const auto& [name, values] : arrays) {
    vtkNew<vtkIntArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfTuples(static_cast<vtkIdType>(count));
    for (std::size_t i = 0; i < count; ++i) a->SetValue(static_cast<vtkIdType>(i), values.at(i));
    data->AddArray(a);
  }
}

void write_poly_data(const std::filesystem::path& path, vtkPolyData* poly) {
  write_file_atomic_via(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    if (writer->Write() != 1) throw Error(fmt::format("cannot write '{}'", path.string()));
  });
}

}  // namespace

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
  add_int_arrays(poly->GetPointData(), cloud.integers, cloud.points.size());
  for (const auto& [name, values] : cloud.vectors) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) a->SetTuple(i, values[i].data());
    poly->GetPointData()->AddArray(a);
  }
  if (!cloud.active_scalars.empty()) poly->GetPointData()->SetActiveScalars(cloud.active_scalars.c_str());
  add_field_strings(poly, cloud.field_strings);
  write_poly_data(path, poly);
}

void write_surface_vtp(const std::filesystem::path& path, const Surface& surface) {
  const auto& m = surface.mesh;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(m.vertices.size()));
  for (std::size_t i = 0; i < m.vertices.size(); ++i) points->SetPoint(static_cast<vtkIdType>(i), m.vertices[i].data());
  vtkNew<vtkCellArray> triangles;
  for (const auto& f : m.faces) {
    const vtkIdType ids[3] = {f[0], f[1], f[2]};
    triangles->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(triangles);
  add_int_arrays(poly->GetCellData(), surface.cell_integers, m.faces.size());
  add_field_strings(poly, surface.field_strings);
  write_poly_data(path, poly);
}

}  // namespace pb
