#include "results/RunLayout.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace fracviz {

namespace {

// `name` without a trailing ".partial" (the name a file has while it is written).
std::string_view written(std::string_view name) {
  constexpr std::string_view partial = ".partial";
  if (name.size() > partial.size() && name.ends_with(partial)) name.remove_suffix(partial.size());
  return name;
}

bool digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

// `prefix` + digits + `suffix`, as the numbered frame files.
bool numbered(std::string_view name, std::string_view prefix, std::string_view suffix) {
  return name.size() > prefix.size() + suffix.size() && name.starts_with(prefix) && name.ends_with(suffix) &&
         digits(name.substr(prefix.size(), name.size() - prefix.size() - suffix.size()));
}

bool oneOf(std::string_view name, std::initializer_list<std::string_view> names) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The HDF5 record while it is built: run.h5, its pieces run.h5.<first frame>, run.h5.merged and
// the collisions spilled beside it (all with .partial while written).
bool hdf5Record(std::string_view name) {
  if (name == "run.h5" || name == "run.h5.merged" || name == "run.h5.collisions") return true;
  return name.starts_with("run.h5.") && digits(name.substr(7));
}

bool variantFile(std::string_view name) {
  return oneOf(name, {"timeseries.csv", "collisions.csv", "scene.json", "particles.csv", "local_frame.csv", "movie.ogv"}) ||
         hdf5Record(name);
}

bool frameFile(std::string_view name) {
  return oneOf(name, {"walls.vtp", "walls.vtu", "particles.pvd", "contacts.pvd"}) ||
         numbered(name, "particles_", ".vtp") || numbered(name, "contacts_", ".vtp") ||
         numbered(name, "particles_", ".vtu") || numbered(name, "contacts_", ".vtu") || numbered(name, "frame_", ".png");
}

bool figureFile(std::string_view name) {
  if (!(name.ends_with(".png") || name.ends_with(".csv")) || name.size() <= 4) return false;
  const std::string_view stem = name.substr(0, name.size() - 4);
  return std::all_of(stem.begin(), stem.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_' || c == '-' || c == '.' || c == '=' || c == '+';
  });
}

}  // namespace

bool inRunLayout(const std::filesystem::path& relative, bool isDirectory, const std::vector<std::string>& variants) {
  std::vector<std::string> parts;
  for (const auto& part : relative) parts.push_back(part.string());
  if (parts.empty() || parts.size() > 3) return false;
  const std::string_view top = parts[0];
  const bool isVariant = std::find(variants.begin(), variants.end(), parts[0]) != variants.end();
  if (parts.size() == 1) {
    if (isDirectory) return top == "figures" || isVariant;
    return top == runMarkerName ||
           oneOf(written(top), {"summary.json", "checkpoint.h5", "energy_lost.csv", "calibration.csv"});
  }
  if (top == "figures") return parts.size() == 2 && !isDirectory && figureFile(written(parts[1]));
  if (!isVariant) return false;
  if (parts.size() == 2) return isDirectory ? parts[1] == "frames" : variantFile(written(parts[1]));
  return parts[1] == "frames" && !isDirectory && frameFile(written(parts[2]));
}

}  // namespace fracviz
