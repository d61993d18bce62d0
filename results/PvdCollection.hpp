#pragma once
// ParaView collection files (.pvd): one per stream of frames, listing every frame's file with its
// physical time, so ParaView's time slider shows seconds. VTK 9.1 has no writer for this tiny XML
// format; it is written here, atomically (AtomicFile), and rewritten as the stream grows.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fracviz {

// Frame `index` of the stream `stem`: `<stem>_NNNNNN<extension>` (six digits or more).
std::string frameFileName(std::string_view stem, std::size_t index, std::string_view extension = ".vtp");

// Writes `file` listing frames 0 .. times.size()-1 of `stem` (file names relative to the .pvd's
// folder) at `times` (seconds, full precision); a frame at the same time as the one before is
// listed one double later, so that ParaView keeps it. The frames' files end in `extension`.
void writePvd(const std::filesystem::path& file, std::string_view stem, const std::vector<double>& times,
              std::string_view extension = ".vtp");

}  // namespace fracviz
