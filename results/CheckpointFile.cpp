#include "results/CheckpointFile.hpp"

#include "results/AtomicFile.hpp"
#include "results/Hdf5Objects.hpp"
#include "results/OwnFile.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace fracviz {

namespace {
// 2: the fast fractional memory holds 6 window points and the trapezoidal kernel (format 1: 16 and
// 116 exponentials), so a format-1 engine state would not restore. 3: the kernel is the balanced
// truncation of the trapezoidal one (fewer exponentials, other rates), so neither would a format 2.
// 4: it names the run it belongs to and the lengths of the files it continues. 5: every collision
// record says whether its overlap passed a radius, and the summary counts them.
constexpr int formatVersion = 5;
constexpr const char* kind = "checkpoint";

// A 1-D dataset of bytes, chunked so that HDF5 checksums it (Fletcher-32) and finds damage.
void writeBytes(const hdf5::Failure& fail, hid_t file, const char* name, const void* data, std::size_t size) {
  const hsize_t n = size;
  hdf5::Id space = fail.check(H5Screate_simple(1, &n, nullptr), H5Sclose, name);
  hdf5::Id plist = fail.check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, name);
  if (n > 0) {
    const hsize_t chunk = std::min<hsize_t>(n, 1 << 20);
    fail.check(H5Pset_chunk(plist, 1, &chunk), name);
    fail.check(H5Pset_fletcher32(plist), name);
  }
  hdf5::Id d = fail.check(H5Dcreate2(file, name, H5T_STD_U8LE, space, H5P_DEFAULT, plist, H5P_DEFAULT), H5Dclose, name);
  if (n > 0) fail.check(H5Dwrite(d, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
}

std::vector<unsigned char> readBytes(const hdf5::Failure& fail, hid_t file, const char* name) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) fail.refuse(std::string("no dataset ") + name);
  hdf5::Id d = fail.check(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, name);
  hdf5::Id space = fail.check(H5Dget_space(d), H5Sclose, name);
  hsize_t n = 0;
  if (H5Sget_simple_extent_ndims(space) != 1 || H5Sget_simple_extent_dims(space, &n, nullptr) < 0)
    fail.refuse(std::string(name) + " is not a list of bytes");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(n));
  if (n > 0) fail.check(H5Dread(d, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), name);
  return bytes;
}

std::string readText(const hdf5::Failure& fail, hid_t file, const char* name) {
  const std::vector<unsigned char> bytes = readBytes(fail, file, name);
  return std::string(bytes.begin(), bytes.end());
}
}  // namespace

void writeCheckpoint(const std::filesystem::path& file, const Checkpoint& c) {
  const std::filesystem::path temporary = temporaryPath(file);
  hdf5::quietErrors();
  hdf5::Failure fail{"cannot write", temporary.string()};
  {
    hdf5::Id f = hdf5::createFile(fail, temporary);
    try {
      hdf5::setText(fail, f, "program", "fracviz");
      hdf5::setText(fail, f, "kind", kind);
      hdf5::setInt(fail, f, "format_version", formatVersion);
      hdf5::setText(fail, f, "version", c.version);
      hdf5::setText(fail, f, "build", c.build);
      hdf5::setText(fail, f, "scene_source", c.sceneSource);
      hdf5::setText(fail, f, "variant", c.variant);
      hdf5::setInt(fail, f, "variant_index", static_cast<int>(c.variantIndex));
      hdf5::setDouble(fail, f, "time", c.time);
      hdf5::setDouble(fail, f, "checkpoint_every", c.checkpointEvery);
      hdf5::setText(fail, f, "run_id", c.runId);
      const std::string selection = nlohmann::json(c.selection).dump();
      nlohmann::json files = nlohmann::json::array();
      for (const RecordedFile& recorded : c.files) files.push_back({{"path", recorded.path}, {"length", recorded.length}});
      const std::string fileList = files.dump();
      writeBytes(fail, f, "scene", c.sceneText.data(), c.sceneText.size());
      writeBytes(fail, f, "selection", selection.data(), selection.size());
      writeBytes(fail, f, "files", fileList.data(), fileList.size());
      writeBytes(fail, f, "summary", c.summary.data(), c.summary.size());
      writeBytes(fail, f, "engine", c.engine.data(), c.engine.size());
      writeBytes(fail, f, "outputs", c.outputs.data(), c.outputs.size());
      if (!f.reset()) fail("close");
    } catch (...) {
      f.reset();
      removeOwnFile(temporary);
      throw;
    }
  }
  commitTemporary(file);
}

Checkpoint readCheckpoint(const std::filesystem::path& file) {
  hdf5::quietErrors();
  hdf5::Failure fail{"cannot restart from", file.string()};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw std::runtime_error("cannot restart from " + file.string() + ": no such file");
  if (H5Fis_hdf5(file.c_str()) <= 0)
    throw std::runtime_error("cannot restart from " + file.string() + ": not an HDF5 file (a fracviz checkpoint.h5 is)");
  hdf5::Id f = fail.check(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  if (H5Aexists(f, "kind") <= 0 || hdf5::getText(fail, f, "kind") != kind)
    throw std::runtime_error("cannot restart from " + file.string() + ": an HDF5 file, but not a fracviz checkpoint");
  const int format = hdf5::getInt(fail, f, "format_version");
  if (format != formatVersion)
    throw std::runtime_error("cannot restart from " + file.string() + ": checkpoint format " + std::to_string(format) +
                             ", this fracviz reads format " + std::to_string(formatVersion));
  Checkpoint c;
  c.version = hdf5::getText(fail, f, "version");
  c.build = hdf5::getText(fail, f, "build");
  c.sceneSource = hdf5::getText(fail, f, "scene_source");
  c.variant = hdf5::getText(fail, f, "variant");
  const int index = hdf5::getInt(fail, f, "variant_index");
  if (index < 0) fail.refuse("variant_index is negative");
  c.variantIndex = static_cast<std::size_t>(index);
  c.time = hdf5::getDouble(fail, f, "time");
  c.checkpointEvery = hdf5::getDouble(fail, f, "checkpoint_every");
  c.runId = hdf5::getText(fail, f, "run_id");
  c.sceneText = readText(fail, f, "scene");
  try {
    c.selection = nlohmann::json::parse(readText(fail, f, "selection")).get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception&) {
    fail.refuse("selection is not a list of variant names");
  }
  try {
    for (const nlohmann::json& recorded : nlohmann::json::parse(readText(fail, f, "files")))
      c.files.push_back({recorded.at("path").get<std::string>(), recorded.at("length").get<std::uintmax_t>()});
  } catch (const nlohmann::json::exception&) {
    fail.refuse("files is not a list of paths and lengths");
  }
  c.summary = readText(fail, f, "summary");
  c.engine = readBytes(fail, f, "engine");
  c.outputs = readBytes(fail, f, "outputs");
  return c;
}

}  // namespace fracviz
