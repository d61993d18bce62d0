#pragma once
// The numbers of a figure, as a digest a baseline can hold (tests/baselines/README.md, "The
// figures' data"): the picture check sees layout and large changes of the curves; this one sees a
// curve 1 % off, or two curves' labels swapped, in the CSV fracviz writes beside each figure.
//
// A figure's CSV has key columns (panel, x_title, y_title, series; or variant, id) and value
// columns (x, y; or time, x, y, z). Each group of rows with the same keys gets, per value column:
// the count, the first, last, smallest and largest value, the mean, the mean magnitude, and the
// values at 1/4, 1/2 and 3/4 of the rows.
#include <filesystem>
#include <string>
#include <vector>

namespace fracviz_test {

struct DigestLine {
  std::string group;   // the key cells, joined by " | "
  std::string column;  // the value column's name
  std::vector<double> numbers;  // count, first, last, min, max, mean, mean |v|, quartile samples
};

// The cells of one row of a figure's CSV: quoted cells may hold commas, "" inside quotes is a quote.
std::vector<std::string> csvCells(const std::string& row);

// Throws std::runtime_error naming the file and line of a row it cannot read.
std::vector<DigestLine> digestOfCsv(const std::filesystem::path& csv);
std::vector<DigestLine> digestOfText(const std::string& csv, const std::string& name);

// The digest as text (one line per group and column, numbers at full precision), and back.
std::string formatDigest(const std::vector<DigestLine>& digest);
std::vector<DigestLine> parseDigest(const std::string& text, const std::string& name);

// The first difference beyond `tolerance`, relative to the column's largest magnitude in its
// group, or "" if none: a group or column missing or added, another count, or a number off.
std::string digestDifference(const std::vector<DigestLine>& baseline, const std::vector<DigestLine>& fresh,
                             double tolerance);

}  // namespace fracviz_test
