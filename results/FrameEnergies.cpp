#include "results/FrameEnergies.hpp"

#include "results/Hdf5Objects.hpp"

#include <array>
#include <string>

namespace fracviz {

namespace {

using hdf5::Id;

// A dataset's extent along each axis.
std::vector<hsize_t> extentOf(const hdf5::Failure& fail, hid_t dataset, const char* name) {
  Id space = fail.check(H5Dget_space(dataset), H5Sclose, name);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 1) fail(name);
  std::vector<hsize_t> extent(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, extent.data(), nullptr);
  return extent;
}

// A one-axis float64 dataset, whole.
std::vector<double> readColumn(const hdf5::Failure& fail, hid_t file, const char* name) {
  Id d = fail.check(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, name);
  const auto extent = extentOf(fail, d, name);
  if (extent.size() != 1) fail.refuse(std::string(name) + ": expected one axis");
  std::vector<double> values(extent[0]);
  if (!values.empty()) fail.check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
  return values;
}

}  // namespace

FrameEnergies readFrameEnergies(const std::filesystem::path& runH5, const Vec3& gravity) {
  hdf5::quietErrors();
  const hdf5::Failure fail{"cannot read", runH5.string()};
  Id file = fail.check(H5Fopen(runH5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  FrameEnergies out;
  out.time = readColumn(fail, file, "/frames/time");
  out.translational = readColumn(fail, file, "/frames/kinetic_energy_translational");
  out.rotational = readColumn(fail, file, "/frames/kinetic_energy_rotational");
  const std::size_t frames = out.time.size();
  if (out.translational.size() != frames || out.rotational.size() != frames)
    fail.refuse("/frames: the energies and the times have different lengths");
  out.potential.assign(frames, 0.0);
  if (gravity.isZero() || frames == 0) return out;

  // Frame by frame, so that a large run is never read whole: sum m g . x, then against frame 0.
  const std::vector<double> mass = readColumn(fail, file, "/particles/mass");
  Id position = fail.check(H5Dopen2(file, "/frames/position", H5P_DEFAULT), H5Dclose, "/frames/position");
  const auto extent = extentOf(fail, position, "/frames/position");
  if (extent.size() != 3 || extent[0] != frames || extent[1] != mass.size() || extent[2] != 3)
    fail.refuse("/frames/position: expected (frames, spheres, 3)");
  Id space = fail.check(H5Dget_space(position), H5Sclose, "/frames/position");
  const std::array<hsize_t, 3> count{1, mass.size(), 3};
  Id memory = fail.check(H5Screate_simple(3, count.data(), nullptr), H5Sclose, "/frames/position");
  std::vector<double> x(3 * mass.size());
  double start = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    const std::array<hsize_t, 3> offset{k, 0, 0};
    fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, offset.data(), nullptr, count.data(), nullptr),
               "/frames/position");
    fail.check(H5Dread(position, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, x.data()), "/frames/position");
    double work = 0;  // sum m g . x: the work gravity would do bringing the spheres from the origin
    for (std::size_t i = 0; i < mass.size(); ++i)
      work += mass[i] * (gravity.x() * x[3 * i] + gravity.y() * x[3 * i + 1] + gravity.z() * x[3 * i + 2]);
    if (k == 0) start = work;
    out.potential[k] = -(work - start);
  }
  return out;
}

}  // namespace fracviz
