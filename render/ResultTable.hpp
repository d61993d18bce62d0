#pragma once
// A result CSV of a run (docs/scenes.md: timeseries.csv, particles.csv, collisions.csv,
// energy_lost.csv, ...) read back by column: the numbers a figure shows come from these files.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fracviz::render {

class ResultTable {
 public:
  // Reads a CSV with a header row (VTK's delimited text reader). Throws std::runtime_error naming
  // the file when it is missing, unreadable or has no header.
  static ResultTable read(const std::filesystem::path& file);

  std::size_t rows() const { return rows_; }
  bool has(const std::string& column) const { return text_.count(column) != 0; }
  // A column as text / as numbers (`nan` reads as NaN). Throw std::runtime_error naming the file
  // and the column when it is absent or (numbers) holds a value that is not a number.
  const std::vector<std::string>& text(const std::string& column) const;
  std::vector<double> numbers(const std::string& column) const;

 private:
  std::filesystem::path file_;
  std::size_t rows_ = 0;
  std::map<std::string, std::vector<std::string>> text_;
};

}  // namespace fracviz::render
