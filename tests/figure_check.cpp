// figure_check: compares a figure with its baseline (tests/baselines/README.md).
//
//   figure_check compare BASELINE.png NEW.png [--tolerances FILE] [--max-hash H] [--max-diff P]
//       prints both dHashes, their distance and the pixel difference; exit 0 if
//       distance <= H and difference <= P, 1 if not (or NEW is blank, or the sizes differ),
//       2 on an error (a file that cannot be read, bad arguments). With --tolerances, H and P
//       are BASELINE's line in FILE (tests/baselines/tolerances.txt: `name H P ...`); --max-hash
//       and --max-diff still override them.
//   figure_check diff OLD.png NEW.png OUT.png
//       writes OUT.png: the old picture faded to grey, red where the new one differs (the redder,
//       the larger the difference); prints the same numbers; exit 0, or 2 on an error.
//   figure_check hash FILE.png
//       prints `0x<16 hex> WxH FILE.png`, followed by ` (blank)` for a blank picture.
//   figure_check selftest DIR
//       draws a known chart twice (DIR/a.png, DIR/b.png: must compare equal), once with a changed
//       input (DIR/changed.png: one curve's amplitude 1 -> 0.9, must fail) and a single-colour
//       picture (DIR/blank.png, must fail as blank): the ctest checks of this machinery.
//   figure_check digest FIGURE.csv
//       prints the digest of the figure's data (tests/FigureData.hpp): a baseline's <name>.digest.
//   figure_check compare-data BASELINE.digest NEW.csv [--tolerance R]
//       exit 0 if every number of NEW's digest is within R (default 1e-4) of the baseline's,
//       relative to its column's largest magnitude; 1 with the first difference; 2 on an error.
//       BASELINE may be a figure's CSV too: its digest is taken.
//   figure_check scale-column RESULT.csv COLUMN FACTOR
//       multiplies every number of COLUMN of a run's result CSV (a copy: the file is rewritten) by
//       FACTOR, so that a figure drawn again from it shows one curve changed.
//   figure_check data-selftest FIGURE.csv
//       checks that compare-data passes FIGURE.csv against its own digest and fails it with one
//       group's last column 1 % larger, and with the first two series' labels swapped.
#include "render/ImageHash.hpp"
#include "tests/FigureData.hpp"
#include "render/OffscreenContext.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>

#include <algorithm>
#include <cctype>
#include <functional>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iostream>
#include <stdexcept>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using namespace fracviz::render;

namespace {

// Tolerances measured in tests/baselines/README.md (render/ImageHash.hpp).
constexpr int kDefaultMaxHash = kFigureMaxHash;
constexpr double kDefaultMaxDiff = kFigureMaxDiff;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void usage(std::ostream& out) {
  out << "usage: figure_check compare BASELINE.png NEW.png [--tolerances FILE] [--max-hash H] [--max-diff P]\n"
         "       figure_check diff OLD.png NEW.png OUT.png\n"
         "       figure_check hash FILE.png\n"
         "       figure_check selftest DIR\n"
         "       figure_check digest FIGURE.csv\n"
         "       figure_check compare-data BASELINE.digest NEW.csv [--tolerance R]\n"
         "       figure_check data-selftest FIGURE.csv\n"
         "defaults: --max-hash " << kDefaultMaxHash << " (bits of 64), --max-diff " << kDefaultMaxDiff
      << " (mean luminance difference, 0..1)\n"
         "exit: 0 within tolerance, 1 outside (or blank / other size), 2 error\n";
}

std::string hex(std::uint64_t hash) {
  char text[19];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string size(const Luminance& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

struct Numbers {
  std::uint64_t oldHash, newHash;
  int distance;
  double difference;  // NaN where the sizes differ
};

// Prints both hashes, the distance and (for pictures of the same size) the pixel difference.
Numbers printNumbers(const Luminance& a, const fs::path& aPath, const Luminance& b, const fs::path& bPath) {
  Numbers n{differenceHash(a), differenceHash(b), 0, std::nan("")};
  n.distance = hashDistance(n.oldHash, n.newHash);
  std::cout << "old    " << hex(n.oldHash) << "  " << aPath.string() << " " << size(a) << "\n"
            << "new    " << hex(n.newHash) << "  " << bPath.string() << " " << size(b) << "\n"
            << "hash distance     " << n.distance << "\n";
  if (a.width == b.width && a.height == b.height) {
    n.difference = pixelDifference(a, b);
    char difference[32];
    std::snprintf(difference, sizeof difference, "%.6f", n.difference);
    std::cout << "pixel difference  " << difference << "\n";
  }
  return n;
}

void writeRgbPng(const fs::path& file, int width, int height, const std::vector<unsigned char>& rgbTopFirst) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* data = static_cast<unsigned char*>(image->GetScalarPointer());
  const auto row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)  // VTK's row 0 is the bottom one
    std::copy_n(rgbTopFirst.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row), row,
                data + static_cast<std::size_t>(height - 1 - y) * row);
  const fs::path partial = file.string() + ".partial";
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->SetFileName(partial.string().c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !fs::exists(partial)) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw std::runtime_error("cannot write " + file.string());
  }
  fs::rename(partial, file);
}

int compare(const fs::path& baseline, const fs::path& fresh, int maxHash, double maxDiff) {
  const Luminance old = readLuminance(baseline);
  const Luminance now = readLuminance(fresh);
  const Numbers n = printNumbers(old, baseline, now, fresh);
  if (looksBlank(now)) {
    std::cout << "FAIL: blank image " << fresh.string() << " (luminance spread " << luminanceSpread(now)
              << " grey levels)\n";
    return 1;
  }
  if (looksBlank(old)) {
    std::cout << "FAIL: the baseline " << baseline.string() << " is a blank image\n";
    return 1;
  }
  if (old.width != now.width || old.height != now.height) {
    std::cout << "FAIL: size differs: " << fresh.string() << " is " << size(now) << ", the baseline "
              << size(old) << "\n";
    return 1;
  }
  const bool ok = n.distance <= maxHash && n.difference <= maxDiff;
  std::cout << (ok ? "ok: within tolerance" : "FAIL: outside tolerance") << " (max hash distance " << maxHash
            << ", max pixel difference " << maxDiff << ")\n";
  return ok ? 0 : 1;
}

int diff(const fs::path& oldPath, const fs::path& newPath, const fs::path& out) {
  const Luminance old = readLuminance(oldPath);
  const Luminance now = readLuminance(newPath);
  if (old.width != now.width || old.height != now.height)
    throw std::runtime_error("cannot draw a difference: " + newPath.string() + " is " + size(now) + ", " +
                             oldPath.string() + " " + size(old));
  printNumbers(old, oldPath, now, newPath);
  std::vector<unsigned char> rgb(old.values.size() * 3);
  std::size_t changed = 0;
  for (std::size_t k = 0; k < old.values.size(); ++k) {
    // The old picture faded towards white, so the red stands out on it.
    const double grey = 127.5 + 0.5 * old.values[k];
    const double d = std::abs(now.values[k] - old.values[k]);
    // Any difference of half a grey level or more is painted; full red from a quarter of the range.
    const double t = d < 0.5 ? 0.0 : std::min(1.0, 0.3 + 0.7 * d / 64.0);
    if (t > 0.0) ++changed;
    rgb[3 * k + 0] = static_cast<unsigned char>(std::lround((1.0 - t) * grey + t * 255.0));
    rgb[3 * k + 1] = static_cast<unsigned char>(std::lround((1.0 - t) * grey));
    rgb[3 * k + 2] = static_cast<unsigned char>(std::lround((1.0 - t) * grey));
  }
  writeRgbPng(out, old.width, old.height, rgb);
  std::cout << "pixels changed    " << changed << " of " << old.values.size() << "\n"
            << "difference image  " << out.string() << "\n";
  return 0;
}

int hash(const fs::path& file) {
  const Luminance image = readLuminance(file);
  std::cout << hex(differenceHash(image)) << " " << size(image) << " " << file.string()
            << (looksBlank(image) ? " (blank)" : "") << "\n";
  return 0;
}

// A chart with the parts the paper's figures have: two curves (solid, dashed), title, axis titles,
// a legend. `amplitude` scales the second curve: the changed input.
void drawChart(const fs::path& png, double amplitude) {
  OffscreenContext ctx(800, 500);
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(ctx.window());
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  view->GetScene()->AddItem(chart);
  auto table = vtkSmartPointer<vtkTable>::New();
  const char* names[] = {"t", "overlap", "force"};
  for (const char* name : names) {
    auto column = vtkSmartPointer<vtkDoubleArray>::New();
    column->SetName(name);
    table->AddColumn(column);
  }
  table->SetNumberOfRows(200);
  for (int i = 0; i < 200; ++i) {
    const double t = 0.05 * i;
    table->SetValue(i, 0, t);
    table->SetValue(i, 1, std::sin(t) * std::exp(-0.1 * t));
    table->SetValue(i, 2, amplitude * std::cos(t) * std::exp(-0.2 * t));
  }
  vtkPlot* first = chart->AddPlot(vtkChart::LINE);
  first->SetInputData(table, 0, 1);
  first->SetColor(228, 26, 28, 255);
  first->SetWidth(2.0);
  vtkPlot* second = chart->AddPlot(vtkChart::LINE);
  second->SetInputData(table, 0, 2);
  second->SetColor(55, 126, 184, 255);
  second->SetWidth(2.0);
  second->GetPen()->SetLineType(vtkPen::DASH_LINE);
  chart->SetTitle("figure_check self-test");
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time (s)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("value");
  chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::LEFT)->SetRange(-1.2, 1.2);  // the same axes for every amplitude
  chart->SetShowLegend(true);
  ctx.writePng(png);
}

void drawBlank(const fs::path& png) {
  OffscreenContext ctx(800, 500);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(1.0, 1.0, 1.0);
  ctx.window()->AddRenderer(renderer);
  ctx.writePng(png);
}

int selftest(const fs::path& dir) {
  fs::create_directories(dir);
  drawChart(dir / "a.png", 1.0);
  drawChart(dir / "b.png", 1.0);
  drawChart(dir / "changed.png", 0.9);
  drawBlank(dir / "blank.png");
  for (const char* name : {"a.png", "b.png", "changed.png", "blank.png"}) hash(dir / name);
  return 0;
}

int parseMaxHash(const std::string& text) {
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || value < 0 || value > 64)
    throw UsageError("--max-hash: expected a whole number of bits 0..64, got '" + text + "'");
  return value;
}

double parseMaxDiff(const std::string& text) {
  std::size_t used = 0;
  double value = -1.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || !(value >= 0.0 && value <= 1.0))
    throw UsageError("--max-diff: expected a fraction 0..1, got '" + text + "'");
  return value;
}

// The tolerances of the figure `name` in a tolerances file (tests/baselines/README.md,
// "Tolerances"): lines `name max_hash max_diff [measured noise...]`, # for comments.
std::pair<int, double> tolerancesOf(const fs::path& file, const std::string& name) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream cells(line);
    std::string figure, hash, diff;
    if (!(cells >> figure) || figure.front() == '#' || figure != name) continue;
    if (!(cells >> hash >> diff))
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": expected `name max_hash max_diff`");
    return {parseMaxHash(hash), parseMaxDiff(diff)};
  }
  throw std::runtime_error(file.string() + ": no tolerance for " + name +
                           " (scripts/figure-tolerances.sh measures them)");
}

// A hundredth of the smallest change it must see (a curve 1 % off), for another libm or CPU.
constexpr double kDefaultDataTolerance = 1e-4;

std::string slurpText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int compareData(const fs::path& baseline, const fs::path& fresh, double tolerance) {
  const auto expected = baseline.extension() == ".csv" ? fracviz_test::digestOfCsv(baseline)
                                                        : fracviz_test::parseDigest(slurpText(baseline), baseline.string());
  const std::string difference = fracviz_test::digestDifference(expected, fracviz_test::digestOfCsv(fresh), tolerance);
  if (difference.empty()) {
    std::cout << fresh.string() << ": " << expected.size() << " digest lines within " << tolerance << "\n";
    return 0;
  }
  std::cout << fresh.string() << ": " << difference << "\n";
  return 1;
}

// The CSV's rows with `edit` applied to each row's cells (the header kept), key cells re-quoted.
std::string editedCsv(const std::string& text, const std::function<void(std::vector<std::string>&)>& edit) {
  std::istringstream in(text);
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  const std::size_t values = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells = fracviz_test::csvCells(line);
    if (cells.size() != values) throw std::runtime_error("data-selftest: a row of another width than the header");
    edit(cells);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const bool number = !cells[c].empty() && (std::isdigit(static_cast<unsigned char>(cells[c][0])) ||
                                                cells[c][0] == '-' || cells[c] == "nan");
      if (c) out += ',';
      if (number) {
        out += cells[c];
      } else {
        out += '"';
        for (char ch : cells[c]) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        out += '"';
      }
    }
    out += "\n";
  }
  return out;
}

int dataSelftest(const fs::path& csv) {
  using namespace fracviz_test;
  const std::string text = slurpText(csv);
  const auto digest = digestOfText(text, csv.string());
  if (digest.size() < 2) throw std::runtime_error(csv.string() + ": data-selftest needs two groups");
  int failures = 0;
  auto expect = [&](const char* what, const std::string& edited, bool same) {
    const std::string difference = digestDifference(digest, digestOfText(edited, what), kDefaultDataTolerance);
    const bool ok = difference.empty() == same;
    std::cout << (ok ? "ok   " : "FAIL ") << what << ": " << (difference.empty() ? "no difference" : difference) << "\n";
    failures += ok ? 0 : 1;
  };
  expect("unchanged", editedCsv(text, [](std::vector<std::string>&) {}), true);
  const std::string first = digest.front().group;
  // The group's key is its cells before the values: the row belongs to it if they match.
  auto groupOf = [](const std::vector<std::string>& cells, std::size_t keys) {
    std::string g;
    for (std::size_t c = 0; c < keys; ++c) g += (g.empty() ? "" : " | ") + cells[c];
    return g;
  };
  const std::size_t keys = static_cast<std::size_t>(std::count(first.begin(), first.end(), '|')) + 1;
  expect("one group's last column 1 % larger", editedCsv(text, [&](std::vector<std::string>& cells) {
           if (groupOf(cells, keys) == first && cells.back() != "nan") {
             char scaled[32];
             std::snprintf(scaled, sizeof scaled, "%.17g", std::stod(cells.back()) * 1.01);
             cells.back() = scaled;
           }
         }), false);
  // The labels of the first two series (the last key column) exchanged.
  std::string a, b;
  for (const auto& d : digest) {
    const std::string label = d.group.substr(d.group.rfind(" | ") == std::string::npos ? 0 : d.group.rfind(" | ") + 3);
    if (a.empty()) a = label;
    else if (label != a) { b = label; break; }
  }
  if (b.empty()) throw std::runtime_error(csv.string() + ": data-selftest needs two series");
  expect("two series' labels swapped", editedCsv(text, [&](std::vector<std::string>& cells) {
           std::string& label = cells[keys - 1];
           if (label == a) label = b;
           else if (label == b) label = a;
         }), false);
  return failures == 0 ? 0 : 1;
}

int run(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError("no command");
  const std::string& command = args[0];
  if (command == "--help" || command == "-h") {
    usage(std::cout);
    return 0;
  }
  if (command == "compare") {
    std::vector<std::string> files;
    std::optional<int> maxHash;
    std::optional<double> maxDiff;
    fs::path tolerances;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--max-hash" || args[i] == "--max-diff" || args[i] == "--tolerances") {
        if (i + 1 == args.size()) throw UsageError(args[i] + " needs a value");
        if (args[i] == "--max-hash")
          maxHash = parseMaxHash(args[i + 1]);
        else if (args[i] == "--max-diff")
          maxDiff = parseMaxDiff(args[i + 1]);
        else
          tolerances = args[i + 1];
        ++i;
      } else if (args[i].rfind("--", 0) == 0) {
        throw UsageError("unknown option " + args[i]);
      } else {
        files.push_back(args[i]);
      }
    }
    if (files.size() != 2) throw UsageError("compare needs BASELINE.png and NEW.png");
    std::pair<int, double> limits{kDefaultMaxHash, kDefaultMaxDiff};
    if (!tolerances.empty()) limits = tolerancesOf(tolerances, fs::path(files[0]).stem().string());
    return compare(files[0], files[1], maxHash.value_or(limits.first), maxDiff.value_or(limits.second));
  }
  if (command == "diff") {
    if (args.size() != 4) throw UsageError("diff needs OLD.png NEW.png OUT.png");
    return diff(args[1], args[2], args[3]);
  }
  if (command == "hash") {
    if (args.size() != 2) throw UsageError("hash needs FILE.png");
    return hash(args[1]);
  }
  if (command == "selftest") {
    if (args.size() != 2) throw UsageError("selftest needs DIR");
    return selftest(args[1]);
  }
  if (command == "digest") {
    if (args.size() != 2) throw UsageError("digest needs FIGURE.csv");
    std::cout << fracviz_test::formatDigest(fracviz_test::digestOfCsv(args[1]));
    return 0;
  }
  if (command == "compare-data") {
    double tolerance = kDefaultDataTolerance;
    std::vector<std::string> files;
    for (std::size_t i = 1; i < args.size(); ++i) {
      if (args[i] == "--tolerance") {
        if (i + 1 == args.size()) throw UsageError("--tolerance needs a value");
        tolerance = std::stod(args[++i]);
      } else {
        files.push_back(args[i]);
      }
    }
    if (files.size() != 2) throw UsageError("compare-data needs BASELINE.digest and NEW.csv");
    return compareData(files[0], files[1], tolerance);
  }
  if (command == "scale-column") {
    if (args.size() != 4) throw UsageError("scale-column needs RESULT.csv COLUMN FACTOR");
    const double factor = std::stod(args[3]);
    const std::string text = slurpText(args[1]);
    const auto header = fracviz_test::csvCells(text.substr(0, text.find('\n')));
    const auto column = static_cast<std::size_t>(std::find(header.begin(), header.end(), args[2]) - header.begin());
    if (column == header.size()) throw std::runtime_error(args[1] + ": no column " + args[2]);
    const std::string scaled = editedCsv(text, [&](std::vector<std::string>& cells) {
      char number[32];
      std::snprintf(number, sizeof number, "%.17g", std::stod(cells[column]) * factor);
      cells[column] = number;
    });
    std::ofstream(args[1], std::ios::binary | std::ios::trunc) << scaled;
    return 0;
  }
  if (command == "data-selftest") {
    if (args.size() != 2) throw UsageError("data-selftest needs FIGURE.csv");
    return dataSelftest(args[1]);
  }
  throw UsageError("unknown command '" + command + "'");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::cerr << "figure_check: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "figure_check: error: " << e.what() << "\n";
    return 2;
  }
}
