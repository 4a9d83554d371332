// VTK XML output of particle sets: one vertex cell per particle, every field a point array,
// appended raw binary data compressed with zlib. Tensors are written in VTK's symmetric-tensor
// component order (xx, yy, zz, xy, yz, xz) so that ParaView recognises them; ParticleSet keeps
// (xx, yy, zz, xy, xz, yz). Field data carries TimeValue (ParaView's time) and the body and
// material names by id.
#include "geometry/vtu_writer.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "core/atomic_file.hpp"

namespace sphield::geometry {
using core::IoError;
using core::write_file_atomically;

namespace {

void add_scalar(vtkPointData* data, const std::string& name, const std::vector<double>& values) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name.c_str());
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
  data->AddArray(a);
}

void add_ids(vtkPointData* data, const char* name, const std::vector<std::int32_t>& values) {
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
  data->AddArray(a);
}

void add_names(vtkFieldData* data, const char* name, const std::vector<std::string>& names) {
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), names[i]);
  data->AddArray(a);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

void write_vtu(const std::filesystem::path& file, const ParticleSet& p) {
  p.check_consistent();
  const std::size_t n = p.size();
  const auto count = static_cast<vtkIdType>(n);

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(count);
  for (std::size_t i = 0; i < n; ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), p.position[i].data());
  }

  // One VTK_VERTEX per particle: offsets 0..n, connectivity 0..n-1.
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfValues(count + 1);
  connectivity->SetNumberOfValues(count);
  for (vtkIdType i = 0; i < count; ++i) {
    offsets->SetValue(i, i);
    connectivity->SetValue(i, i);
  }
  offsets->SetValue(count, count);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_VERTEX, cells);

  vtkPointData* data = grid->GetPointData();
  {
    vtkNew<vtkDoubleArray> v;
    v->SetName("velocity");
    v->SetNumberOfComponents(3);
    v->SetNumberOfTuples(count);
    for (std::size_t i = 0; i < n; ++i)
      v->SetTuple(static_cast<vtkIdType>(i), p.velocity[i].data());
    data->AddArray(v);
    data->SetActiveVectors("velocity");
  }
  add_scalar(data, "mass", p.mass);
  add_scalar(data, "volume", p.volume);
  add_scalar(data, "smoothing_length", p.smoothing_length);
  add_scalar(data, "density", p.density);
  add_scalar(data, "pressure", p.pressure);
  add_ids(data, "material", p.material);
  add_ids(data, "body", p.body);
  for (const auto& [name, values] : p.scalars) add_scalar(data, name, values);
  for (const auto& [name, values] : p.tensors) {
    vtkNew<vtkDoubleArray> t;
    t->SetName(name.c_str());
    t->SetNumberOfComponents(6);
    static const char* const component[6] = {"xx", "yy", "zz", "xy", "yz", "xz"};
    for (int c = 0; c < 6; ++c) t->SetComponentName(c, component[c]);
    t->SetNumberOfTuples(count);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& s = values[i];  // xx yy zz xy xz yz -> VTK xx yy zz xy yz xz
      const double vtk_order[6] = {s[0], s[1], s[2], s[3], s[5], s[4]};
      t->SetTuple(static_cast<vtkIdType>(i), vtk_order);
    }
    data->AddArray(t);
  }

  vtkFieldData* field = grid->GetFieldData();
  {
    vtkNew<vtkDoubleArray> time;
    time->SetName("TimeValue");
    time->SetNumberOfTuples(1);
    time->SetValue(0, p.time_s);
    field->AddArray(time);
  }
  add_names(field, "body_names", p.body_names);
  add_names(field, "material_names", p.material_names);
  add_names(field, "dimension", {to_string(p.dimension)});

  // Written to memory, then to the disk by write_file_atomically (fsync, rename): a full disk
  // leaves any earlier file intact and is one IoError.
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->WriteToOutputStringOn();
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64();
  if (writer->Write() != 1) throw IoError(file.string() + ": cannot encode the VTK file");
  write_file_atomically(file, writer->GetOutputString());
}

void write_pvd(const std::filesystem::path& file,
               const std::vector<std::pair<double, std::filesystem::path>>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& [time, path] : entries) {
    out += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", time,
                       xml_escape(path.generic_string()));
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(file, out);
}

}  // namespace sphield::geometry
