#include "results/Hdf5RunWriter.hpp"

#include "results/AtomicFile.hpp"
#include "results/BuildInfo.hpp"
#include "results/Hdf5Objects.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace fracviz {

namespace {

constexpr int formatVersion = 1;
constexpr const char* units = "SI: m, s, kg, N, N m, J, rad/s";
constexpr unsigned deflateLevel = 4;
constexpr hsize_t chunkBytes = 64 * 1024;        // frames per chunk: about this many bytes
constexpr hsize_t largeChunkBytes = 1024 * 1024;  // a frame larger than chunkBytes: split the particle axis

using hdf5::Failure;
using hdf5::Id;

// One column of the collision log; the struct is the table's memory layout.
struct CollisionRow {
  int id, first, second, withWall;
  double beginTime, endTime, collisionalTime;
  char endCriterion[24];
  char outcome[16];
  int deformed;
  double peakForce, minForce, peakOverlap, residualOverlap, referenceOverlap, normalVelocityBegin,
      normalVelocityEnd, restitution;
};

void copyText(char* to, std::size_t size, std::string_view text) {
  std::memset(to, 0, size);
  std::memcpy(to, text.data(), std::min(size - 1, text.size()));
}

}  // namespace

struct Hdf5RunWriter::Impl {
  // A dataset extended by one frame at a time: dims = (frames, inner...), rank 1 or 3.
  struct Series {
    Id dataset;
    int rank = 1;
    std::array<hsize_t, 3> dims{0, 0, 0};
    Id memory;  // the dataspace of one frame in memory
    hid_t memType = H5I_INVALID_HID;
  };

  std::filesystem::path target;
  Failure fail;
  Id file, frames, particles, walls;
  Series time, position, velocity, omega, force, torque, energyTranslation, energyRotation;
  std::vector<Series*> all;
  hsize_t count = 0;
  int flushEvery = 100;
  bool closed = false;

  void setText(hid_t object, const char* name, const std::string& value) const { hdf5::setText(fail, object, name, value); }
  void setDouble(hid_t object, const char* name, double value) const { hdf5::setDouble(fail, object, name, value); }
  void setInt(hid_t object, const char* name, int value) const { hdf5::setInt(fail, object, name, value); }

  Id group(const char* name) const {
    return fail.check(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, name);
  }

  // A fixed-size dataset written at once (`data` may be null when it has no elements).
  void fixed(hid_t parent, const char* name, std::vector<hsize_t> dims, hid_t fileType, hid_t memType,
             const void* data, const char* unit) const {
    Id space = fail.check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose, name);
    Id d = fail.check(H5Dcreate2(parent, name, fileType, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, name);
    hsize_t elements = 1;
    for (hsize_t n : dims) elements *= n;
    if (elements > 0) fail.check(H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
    if (unit) setText(d, "units", unit);
  }

  // A dataset with an unlimited first axis, chunked and compressed.
  Id extendible(hid_t parent, const char* name, std::vector<hsize_t> inner, hid_t fileType, std::size_t elementBytes,
                const char* unit, hsize_t rowsHint) const {
    std::vector<hsize_t> dims{0}, maxDims{H5S_UNLIMITED}, chunk;
    hsize_t frameBytes = elementBytes;
    for (hsize_t n : inner) {
      dims.push_back(n);
      maxDims.push_back(n);
      frameBytes *= n;
    }
    chunk = dims;
    if (frameBytes <= chunkBytes) {
      chunk[0] = std::clamp<hsize_t>(std::min(rowsHint, chunkBytes / std::max<hsize_t>(frameBytes, 1)), 1, 4096);
    } else {
      chunk[0] = 1;  // split the particle axis instead
      const hsize_t rest = frameBytes / inner[0];
      chunk[1] = std::clamp<hsize_t>(largeChunkBytes / rest, 1, inner[0]);
    }
    for (hsize_t& c : chunk) c = std::max<hsize_t>(c, 1);
    Id space = fail.check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxDims.data()), H5Sclose, name);
    Id plist = fail.check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, name);
    fail.check(H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data()), name);
    fail.check(H5Pset_shuffle(plist), name);
    fail.check(H5Pset_deflate(plist, deflateLevel), name);
    Id d = fail.check(H5Dcreate2(parent, name, fileType, space, H5P_DEFAULT, plist, H5P_DEFAULT), H5Dclose, name);
    if (unit) setText(d, "units", unit);
    return d;
  }

  // A frame dataset: created, or with `resumeAt`, opened and cut back to its first *resumeAt frames.
  void series(Series& s, const char* name, std::vector<hsize_t> inner, const char* unit,
              const hsize_t* resumeAt = nullptr) {
    if (resumeAt) {
      s.dataset = fail.check(H5Dopen2(frames, name, H5P_DEFAULT), H5Dclose, name);
      Id space = fail.check(H5Dget_space(s.dataset), H5Sclose, name);
      std::array<hsize_t, 3> dims{0, 0, 0};
      const int rank = H5Sget_simple_extent_ndims(space);
      if (rank != 1 + static_cast<int>(inner.size()) || H5Sget_simple_extent_dims(space, dims.data(), nullptr) < 0 ||
          !std::equal(inner.begin(), inner.end(), dims.begin() + 1))
        fail(std::string("/frames/") + name + " does not have the checkpoint's shape");
      if (dims[0] < *resumeAt)
        fail(std::string("/frames/") + name + " has " + std::to_string(dims[0]) + " frames, fewer than the " +
             std::to_string(*resumeAt) + " of the checkpoint");
      dims[0] = *resumeAt;
      fail.check(H5Dset_extent(s.dataset, dims.data()), name);
    } else {
      s.dataset = extendible(frames, name, inner, H5T_IEEE_F64LE, sizeof(double), unit, 1024);
    }
    hsize_t elements = 1;
    for (hsize_t n : inner) elements *= n;
    s.memory = fail.check(H5Screate_simple(1, &elements, nullptr), H5Sclose, name);
    s.memType = H5T_NATIVE_DOUBLE;
    s.rank = 1 + static_cast<int>(inner.size());
    std::copy(inner.begin(), inner.end(), s.dims.begin() + 1);
    all.push_back(&s);
  }

  // Frame `count` of `s` (no allocation: a frame is appended at every output frame).
  void append(Series& s, const void* data) const {
    s.dims[0] = count + 1;
    const std::array<hsize_t, 3> start{count, 0, 0};
    std::array<hsize_t, 3> rows = s.dims;
    rows[0] = 1;
    fail.check(H5Dset_extent(s.dataset, s.dims.data()), "extend a frame dataset");
    Id space = fail.check(H5Dget_space(s.dataset), H5Sclose, "frame dataspace");
    fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, rows.data(), nullptr), "select a frame");
    fail.check(H5Dwrite(s.dataset, s.memType, s.memory, space, H5P_DEFAULT, data), "write a frame");
  }

  void writeCollisions(const std::vector<CollisionRecord>& unsorted) const {
    std::vector<CollisionRecord> log = unsorted;
    std::sort(log.begin(), log.end(), [](const CollisionRecord& a, const CollisionRecord& b) { return a.id < b.id; });
    std::vector<CollisionRow> rows(log.size());
    for (std::size_t k = 0; k < log.size(); ++k) {
      const CollisionRecord& r = log[k];
      CollisionRow& row = rows[k];
      row.id = r.id;
      row.first = r.first;
      row.second = r.second;
      row.withWall = r.withWall ? 1 : 0;
      row.beginTime = r.beginTime;
      row.endTime = r.endTime;
      row.collisionalTime = r.collisionalTime();
      copyText(row.endCriterion, sizeof row.endCriterion, toString(r.end));
      copyText(row.outcome, sizeof row.outcome, toString(r.outcome));
      row.deformed = r.deformed ? 1 : 0;
      row.peakForce = r.peakForce;
      row.minForce = r.minForce;
      row.peakOverlap = r.peakOverlap;
      row.residualOverlap = r.residualOverlap;
      row.referenceOverlap = r.referenceOverlap;
      row.normalVelocityBegin = r.normalVelocityBegin;
      row.normalVelocityEnd = r.normalVelocityEnd;
      row.restitution = r.end == EndCriterion::Unfinished ? CollisionRecord::nan : r.restitution();
    }

    Id memType = fail.check(H5Tcreate(H5T_COMPOUND, sizeof(CollisionRow)), H5Tclose, "collision type");
    Id criterionType = fail.check(H5Tcopy(H5T_C_S1), H5Tclose, "collision type");
    fail.check(H5Tset_size(criterionType, sizeof(CollisionRow::endCriterion)), "collision type");
    Id outcomeType = fail.check(H5Tcopy(H5T_C_S1), H5Tclose, "collision type");
    fail.check(H5Tset_size(outcomeType, sizeof(CollisionRow::outcome)), "collision type");
    struct Column {
      const char* name;
      std::size_t offset;
      hid_t type;
    };
    const Column columns[] = {
        {"id", HOFFSET(CollisionRow, id), H5T_NATIVE_INT},
        {"first", HOFFSET(CollisionRow, first), H5T_NATIVE_INT},
        {"second", HOFFSET(CollisionRow, second), H5T_NATIVE_INT},
        {"with_wall", HOFFSET(CollisionRow, withWall), H5T_NATIVE_INT},
        {"t_begin", HOFFSET(CollisionRow, beginTime), H5T_NATIVE_DOUBLE},
        {"t_end", HOFFSET(CollisionRow, endTime), H5T_NATIVE_DOUBLE},
        {"collisional_time", HOFFSET(CollisionRow, collisionalTime), H5T_NATIVE_DOUBLE},
        {"end_criterion", HOFFSET(CollisionRow, endCriterion), criterionType},
        {"outcome", HOFFSET(CollisionRow, outcome), outcomeType},
        {"deformed", HOFFSET(CollisionRow, deformed), H5T_NATIVE_INT},
        {"peak_force", HOFFSET(CollisionRow, peakForce), H5T_NATIVE_DOUBLE},
        {"min_force", HOFFSET(CollisionRow, minForce), H5T_NATIVE_DOUBLE},
        {"peak_overlap", HOFFSET(CollisionRow, peakOverlap), H5T_NATIVE_DOUBLE},
        {"residual_overlap", HOFFSET(CollisionRow, residualOverlap), H5T_NATIVE_DOUBLE},
        {"reference_overlap", HOFFSET(CollisionRow, referenceOverlap), H5T_NATIVE_DOUBLE},
        {"u_normal_begin", HOFFSET(CollisionRow, normalVelocityBegin), H5T_NATIVE_DOUBLE},
        {"u_normal_end", HOFFSET(CollisionRow, normalVelocityEnd), H5T_NATIVE_DOUBLE},
        {"restitution", HOFFSET(CollisionRow, restitution), H5T_NATIVE_DOUBLE},
    };
    for (const Column& c : columns) fail.check(H5Tinsert(memType, c.name, c.offset, c.type), "collision type");
    Id fileType = fail.check(H5Tcopy(memType), H5Tclose, "collision type");
    fail.check(H5Tpack(fileType), "collision type");

    Id d = extendible(file, "collisions", {}, fileType, sizeof(CollisionRow), nullptr, 1024);
    if (rows.empty()) return;
    const hsize_t n = rows.size();
    fail.check(H5Dset_extent(d, &n), "/collisions");
    fail.check(H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), "/collisions");
  }

  void allSeries(hsize_t n, const hsize_t* resumeAt) {
    series(time, "time", {}, "s", resumeAt);
    series(position, "position", {n, 3}, "m", resumeAt);
    series(velocity, "velocity", {n, 3}, "m/s", resumeAt);
    series(omega, "omega", {n, 3}, "rad/s", resumeAt);
    series(force, "force", {n, 3}, "N", resumeAt);
    series(torque, "torque", {n, 3}, "N m", resumeAt);
    series(energyTranslation, "kinetic_energy_translational", {}, "J", resumeAt);
    series(energyRotation, "kinetic_energy_rotational", {}, "J", resumeAt);
  }

  void removeTemporary() {
    std::error_code ignored;
    std::filesystem::remove(temporaryPath(target), ignored);
  }

  // Closes every object, then the file. Returns false if HDF5 reports an error.
  bool closeAll() {
    bool ok = true;
    for (Series* s : all) {
      ok = s->dataset.reset() && ok;
      ok = s->memory.reset() && ok;
    }
    ok = frames.reset() && ok;
    ok = particles.reset() && ok;
    ok = walls.reset() && ok;
    return file.reset() && ok;
  }
};

Hdf5RunWriter::Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, const Simulation& world,
                             const std::string& version)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target = file;
  const std::filesystem::path temporary = temporaryPath(file);
  m.fail.file = temporary.string();
  m.flushEvery = std::max(1, run.flushEvery);
  hdf5::quietErrors();  // errors become exceptions with HDF5's reason

  m.file = m.fail.check(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
  try {
    m.setText(m.file, "program", "fracviz");
    m.setText(m.file, "version", version);
    m.setText(m.file, "build", buildDescription());
    m.setInt(m.file, "format_version", formatVersion);
    m.setText(m.file, "units", units);
    m.setText(m.file, "scene_name", run.resolved.value("name", std::string()));
    m.setText(m.file, "variant", run.name);
    m.setText(m.file, "description", run.description);
    m.setText(m.file, "scene", run.resolved.dump());
    m.setInt(m.file, "complete", 0);
    m.setDouble(m.file, "time_reached", world.time());

    const std::vector<Sphere>& spheres = world.spheres();
    const auto n = static_cast<hsize_t>(spheres.size());
    m.particles = m.group("particles");
    std::vector<int> ids;
    std::vector<double> radius, mass, inertia;
    for (const Sphere& s : spheres) {
      ids.push_back(s.id);
      radius.push_back(s.radius);
      mass.push_back(s.mass);
      inertia.push_back(s.inertia);
    }
    m.fixed(m.particles, "id", {n}, H5T_STD_I32LE, H5T_NATIVE_INT, ids.data(), nullptr);
    m.fixed(m.particles, "radius", {n}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, radius.data(), "m");
    m.fixed(m.particles, "mass", {n}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, mass.data(), "kg");
    m.fixed(m.particles, "inertia", {n}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, inertia.data(), "kg m^2");

    const std::vector<Wall>& walls = world.walls();
    const auto w = static_cast<hsize_t>(walls.size());
    m.walls = m.group("walls");
    std::vector<int> wallIds;
    std::vector<double> points, normals;
    for (const Wall& wall : walls) {
      wallIds.push_back(wall.id);
      points.insert(points.end(), wall.point.data(), wall.point.data() + 3);
      normals.insert(normals.end(), wall.normal.data(), wall.normal.data() + 3);
    }
    m.fixed(m.walls, "id", {w}, H5T_STD_I32LE, H5T_NATIVE_INT, wallIds.data(), nullptr);
    m.fixed(m.walls, "point", {w, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, points.data(), "m");
    m.fixed(m.walls, "normal", {w, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, normals.data(), nullptr);

    m.frames = m.group("frames");
    m.allSeries(n, nullptr);
    m.fail.check(H5Fflush(m.file, H5F_SCOPE_LOCAL), "flush");
  } catch (...) {
    m.closeAll();
    m.removeTemporary();
    throw;
  }
}

Hdf5RunWriter::Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, StateReader& resume)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target = file;
  m.count = resume.getCount();
  m.fail.verb = "cannot continue";
  m.fail.file = temporaryPath(file).string();
  m.flushEvery = std::max(1, run.flushEvery);
  hdf5::quietErrors();
  const std::filesystem::path temporary = reopenTemporary(file);
  m.file = m.fail.check(H5Fopen(temporary.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "reopen");
  try {
    m.particles = m.fail.check(H5Gopen2(m.file, "particles", H5P_DEFAULT), H5Gclose, "/particles");
    m.walls = m.fail.check(H5Gopen2(m.file, "walls", H5P_DEFAULT), H5Gclose, "/walls");
    m.frames = m.fail.check(H5Gopen2(m.file, "frames", H5P_DEFAULT), H5Gclose, "/frames");
    m.allSeries(static_cast<hsize_t>(run.spheres.size()), &m.count);
    if (H5Lexists(m.file, "collisions", H5P_DEFAULT) > 0)  // a stopped run's log: close() writes it again
      m.fail.check(H5Ldelete(m.file, "collisions", H5P_DEFAULT), "remove the stopped run's /collisions");
    m.setInt(m.file, "complete", 0);
    m.fail.check(H5Fflush(m.file, H5F_SCOPE_LOCAL), "flush");
    m.fail.verb = "cannot write";
  } catch (...) {
    m.closeAll();  // the file stays as it was found, under its .partial name
    throw;
  }
}

void Hdf5RunWriter::save(StateWriter& out) {
  Impl& m = *impl_;
  m.fail.check(H5Fflush(m.file, H5F_SCOPE_LOCAL), "flush");
  out.putCount(m.count);
}

Hdf5RunWriter::~Hdf5RunWriter() {
  if (impl_->closed) return;
  impl_->closeAll();
  impl_->removeTemporary();
}

std::size_t Hdf5RunWriter::frames() const { return static_cast<std::size_t>(impl_->count); }

void Hdf5RunWriter::writeFrame(const Simulation& world, const ParticleLoads& loads) {
  Impl& m = *impl_;
  const MotionState& s = world.state();
  double translational = 0, rotational = 0;
  for (std::size_t k = 0; k < world.spheres().size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    translational += 0.5 * world.spheres()[k].mass * s.velocity.col(i).squaredNorm();
    rotational += 0.5 * world.spheres()[k].inertia * s.omega.col(i).squaredNorm();
  }
  m.append(m.time, &s.t);
  m.append(m.position, s.position.data());
  m.append(m.velocity, s.velocity.data());
  m.append(m.omega, s.omega.data());
  m.append(m.force, loads.force.data());
  m.append(m.torque, loads.torque.data());
  m.append(m.energyTranslation, &translational);
  m.append(m.energyRotation, &rotational);
  ++m.count;
  if (m.count % static_cast<hsize_t>(m.flushEvery) == 0) {
    m.setDouble(m.file, "time_reached", s.t);
    m.fail.check(H5Fflush(m.file, H5F_SCOPE_LOCAL), "flush");
  }
}

void Hdf5RunWriter::close(const Simulation& world, bool complete) {
  Impl& m = *impl_;
  if (m.closed) return;
  m.writeCollisions(world.log());
  m.setInt(m.file, "complete", complete ? 1 : 0);
  m.setDouble(m.file, "time_reached", world.time());
  if (!m.closeAll()) m.fail("close");
  commitTemporary(m.target);
  m.closed = true;
}

}  // namespace fracviz
