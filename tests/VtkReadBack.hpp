#pragma once
// Reading the VTK frames back in a test: a polydata or unstructured-grid file, its points, tuples
// and named arrays, each a failed REQUIRE when it is not there.
#include "engine/core/Body.hpp"

#include <catch2/catch.hpp>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>

namespace fracviz_test {

template <class Reader, class Data>
vtkSmartPointer<Data> readVtk(const std::filesystem::path& file) {
  vtkNew<Reader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  INFO(file.string());
  REQUIRE(reader->GetErrorCode() == 0);
  vtkSmartPointer<Data> out = reader->GetOutput();
  REQUIRE(out != nullptr);
  return out;
}

inline vtkSmartPointer<vtkPolyData> readPolyData(const std::filesystem::path& file) {
  return readVtk<vtkXMLPolyDataReader, vtkPolyData>(file);
}

inline vtkSmartPointer<vtkUnstructuredGrid> readUnstructuredGrid(const std::filesystem::path& file) {
  return readVtk<vtkXMLUnstructuredGridReader, vtkUnstructuredGrid>(file);
}

inline fracviz::Vec3 pointOf(vtkDataSet* data, vtkIdType k) {
  double p[3];
  data->GetPoint(k, p);
  return fracviz::Vec3(p[0], p[1], p[2]);
}

inline fracviz::Vec3 tupleOf(vtkDataArray* a, vtkIdType k) {
  double t[3];
  a->GetTuple(k, t);
  return fracviz::Vec3(t[0], t[1], t[2]);
}

inline vtkDataArray* arrayOf(vtkFieldData* data, const char* name) {
  INFO("array " << name);
  vtkDataArray* a = data->GetArray(name);
  REQUIRE(a != nullptr);
  return a;
}

}  // namespace fracviz_test
