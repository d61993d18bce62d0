#pragma once
// Reading the VTK frames back in a test: a polydata file, its points, tuples and named arrays,
// each a failed REQUIRE when it is not there.
#include "engine/core/Body.hpp"

#include <catch2/catch.hpp>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>

namespace fracviz_test {

inline vtkSmartPointer<vtkPolyData> readPolyData(const std::filesystem::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  INFO(file.string());
  REQUIRE(reader->GetErrorCode() == 0);
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  REQUIRE(out != nullptr);
  return out;
}

inline fracviz::Vec3 pointOf(vtkPolyData* data, vtkIdType k) {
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
