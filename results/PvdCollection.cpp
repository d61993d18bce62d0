#include "results/PvdCollection.hpp"

#include "results/AtomicFile.hpp"
#include "results/CsvNumber.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace fracviz {

std::string frameFileName(std::string_view stem, std::size_t index, std::string_view extension) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "_%06zu", index);
  return std::string(stem) + digits + std::string(extension);
}

void writePvd(const std::filesystem::path& file, std::string_view stem, const std::vector<double>& times,
              std::string_view extension) {
  AtomicFile out(file);
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  double listed = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    // ParaView shows one frame per distinct time: frames at the same time (events at one instant)
    // are listed one double apart, in their order; each frame's own field data keeps the time.
    listed = k > 0 && times[k] == times[k - 1] ? std::nextafter(listed, std::numeric_limits<double>::infinity()) : times[k];
    text += "    <DataSet timestep=\"";
    appendNumber(text, listed);
    text += "\" part=\"0\" file=\"";
    text += frameFileName(stem, k, extension);
    text += "\"/>\n";
  }
  text += "  </Collection>\n</VTKFile>\n";
  out.stream() << text;
  out.commit();
}

}  // namespace fracviz
