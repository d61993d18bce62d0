#include "render/ResultTable.hpp"

#include <vtkAbstractArray.h>
#include <vtkDelimitedTextReader.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace fracviz::render {

ResultTable ResultTable::read(const std::filesystem::path& file) {
  if (!std::ifstream(file)) throw std::runtime_error("cannot read " + file.string());
  auto reader = vtkSmartPointer<vtkDelimitedTextReader>::New();
  reader->SetFileName(file.string().c_str());
  reader->SetFieldDelimiterCharacters(",");
  reader->SetHaveHeaders(true);
  reader->SetDetectNumericColumns(false);  // numbers are converted below, where `nan` is allowed
  reader->Update();
  vtkTable* table = reader->GetOutput();
  if (!table || table->GetNumberOfColumns() == 0)
    throw std::runtime_error(file.string() + ": no header row");
  ResultTable result;
  result.file_ = file;
  result.rows_ = static_cast<std::size_t>(table->GetNumberOfRows());
  for (vtkIdType c = 0; c < table->GetNumberOfColumns(); ++c) {
    vtkAbstractArray* column = table->GetColumn(c);
    std::vector<std::string> values(result.rows_);
    for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
      values[static_cast<std::size_t>(r)] = column->GetVariantValue(r).ToString();
    result.text_[column->GetName() ? column->GetName() : ""] = std::move(values);
  }
  return result;
}

const std::vector<std::string>& ResultTable::text(const std::string& column) const {
  const auto found = text_.find(column);
  if (found == text_.end()) throw std::runtime_error(file_.string() + ": no column '" + column + "'");
  return found->second;
}

std::vector<double> ResultTable::numbers(const std::string& column) const {
  const auto& values = text(column);
  std::vector<double> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const char* begin = values[i].c_str();
    char* end = nullptr;
    errno = 0;
    out[i] = std::strtod(begin, &end);
    if (end == begin || *end != '\0')
      throw std::runtime_error(file_.string() + ": column '" + column + "', row " + std::to_string(i + 1) +
                               ": '" + values[i] + "' is not a number");
  }
  return out;
}

}  // namespace fracviz::render
