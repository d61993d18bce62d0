#pragma once
// The names a run writes in its output folder (docs/output-format.md), and nothing else: what
// --force may remove. A path is relative to the output folder; `variants` are the folders of the
// runs that the folder's marker lists (RunFolder).
#include <filesystem>
#include <string>
#include <vector>

namespace fracviz {

// The output folder's marker (RunFolder), part of every run's layout.
inline constexpr const char* runMarkerName = ".fracviz-run";

// True if `relative` is a file (isDirectory false) or folder that fracviz writes there.
bool inRunLayout(const std::filesystem::path& relative, bool isDirectory, const std::vector<std::string>& variants);

}  // namespace fracviz
