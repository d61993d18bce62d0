#include "tests/FigureData.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fracviz_test {

namespace {

const std::set<std::string> keyColumns{"panel", "x_title", "y_title", "series", "variant", "id"};
constexpr const char* statNames[] = {"count", "first", "last", "min", "max", "mean", "mean|v|", "q1", "q2", "q3"};

}  // namespace

std::vector<std::string> csvCells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (std::size_t k = 0; k < row.size(); ++k) {
    const char ch = row[k];
    if (quoted) {
      if (ch == '"' && k + 1 < row.size() && row[k + 1] == '"') {
        cell += '"';
        ++k;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cell += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += ch;
    }
  }
  out.push_back(cell);
  return out;
}

namespace {

std::string full(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

std::vector<DigestLine> digestOfText(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(name + ": empty");
  const std::vector<std::string> header = csvCells(line);
  std::vector<std::size_t> keys, values;
  for (std::size_t c = 0; c < header.size(); ++c) (keyColumns.count(header[c]) ? keys : values).push_back(c);
  if (values.empty()) throw std::runtime_error(name + ": no value columns in " + line);
  // Groups in the order they first appear; each column's values in the rows' order.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::vector<double>>> columns;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::vector<std::string> row = csvCells(line);
    if (row.size() != header.size())
      throw std::runtime_error(name + ":" + std::to_string(number) + ": " + std::to_string(row.size()) + " cells, " +
                               std::to_string(header.size()) + " expected");
    std::string group;
    for (std::size_t c : keys) group += (group.empty() ? "" : " | ") + row[c];
    auto [it, inserted] = columns.try_emplace(group, values.size());
    if (inserted) order.push_back(group);
    for (std::size_t v = 0; v < values.size(); ++v) {
      std::size_t used = 0;
      double value = 0;
      try {
        value = std::stod(row[values[v]], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 && row[values[v]] != "nan")
        throw std::runtime_error(name + ":" + std::to_string(number) + ": '" + row[values[v]] + "' is not a number");
      it->second[v].push_back(used == 0 ? std::nan("") : value);
    }
  }
  std::vector<DigestLine> out;
  for (const std::string& group : order)
    for (std::size_t v = 0; v < values.size(); ++v) {
      const std::vector<double>& x = columns.at(group)[v];
      const std::size_t n = x.size();
      double sum = 0, magnitude = 0;
      for (double e : x) {
        sum += e;
        magnitude += std::abs(e);
      }
      out.push_back(DigestLine{group, header[values[v]],
                               {static_cast<double>(n), x.front(), x.back(), *std::min_element(x.begin(), x.end()),
                                *std::max_element(x.begin(), x.end()), sum / static_cast<double>(n),
                                magnitude / static_cast<double>(n), x[n / 4], x[n / 2], x[3 * n / 4]}});
    }
  return out;
}

std::vector<DigestLine> digestOfCsv(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error(csv.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return digestOfText(text.str(), csv.string());
}

std::string formatDigest(const std::vector<DigestLine>& digest) {
  std::string out;
  for (const DigestLine& d : digest) {
    out += d.group + "\t" + d.column;
    for (double v : d.numbers) {
      out += '\t';
      out += full(v);
    }
    out += "\n";
  }
  return out;
}

std::vector<DigestLine> parseDigest(const std::string& text, const std::string& name) {
  std::vector<DigestLine> out;
  std::istringstream in(text);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::vector<std::string> parts;
    std::string part;
    for (std::istringstream fields(line); std::getline(fields, part, '\t');) parts.push_back(part);
    constexpr std::size_t stats = std::size(statNames);
    if (parts.size() != 2 + stats) throw std::runtime_error(name + ":" + std::to_string(number) + ": not a digest line");
    DigestLine d{parts[0], parts[1], {}};
    for (std::size_t k = 2; k < parts.size(); ++k) d.numbers.push_back(std::stod(parts[k]));
    out.push_back(std::move(d));
  }
  return out;
}

std::string digestDifference(const std::vector<DigestLine>& baseline, const std::vector<DigestLine>& fresh,
                             double tolerance) {
  for (std::size_t k = 0; k < std::max(baseline.size(), fresh.size()); ++k) {
    if (k >= fresh.size()) return "missing: " + baseline[k].group + ", " + baseline[k].column;
    if (k >= baseline.size()) return "not in the baseline: " + fresh[k].group + ", " + fresh[k].column;
    const DigestLine& b = baseline[k];
    const DigestLine& f = fresh[k];
    if (b.group != f.group || b.column != f.column)
      return "the baseline has " + b.group + ", " + b.column + " where the new figure has " + f.group + ", " + f.column;
    if (b.numbers[0] != f.numbers[0])
      return b.group + ", " + b.column + ": " + full(f.numbers[0]) + " values, the baseline " + full(b.numbers[0]);
    const double scale = std::max({std::abs(b.numbers[3]), std::abs(b.numbers[4]), std::abs(f.numbers[3]),
                                   std::abs(f.numbers[4]), 1e-300});
    for (std::size_t s = 1; s < b.numbers.size(); ++s) {
      const double x = b.numbers[s], y = f.numbers[s];
      if (std::isnan(x) && std::isnan(y)) continue;
      if (!(std::abs(x - y) <= tolerance * scale))
        return b.group + ", " + b.column + ": " + statNames[s] + " " + full(y) + ", the baseline " + full(x) + " (" +
               full(std::abs(x - y) / scale) + " of the column's largest magnitude)";
    }
  }
  return "";
}

}  // namespace fracviz_test
