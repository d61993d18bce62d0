#include "results/Hdf5RunWriter.hpp"

#include "results/AtomicFile.hpp"
#include "results/BuildInfo.hpp"
#include "results/ContactOutput.hpp"
#include "results/Hdf5Objects.hpp"
#include "results/OwnFile.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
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
constexpr hsize_t copyBlockBytes = 16 * 1024 * 1024;  // frames copied from a piece at a time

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

// The columns of /collisions: name, place in CollisionRow, kind, the unit each one's
// `units.<name>` attribute gives ("1": a number without unit, "": an id or a name, no attribute)
// and its `description.<name>`.
enum class ColumnKind { Int, Double, Criterion, Outcome };
struct CollisionColumn {
  const char* name;
  std::size_t offset;
  ColumnKind kind;
  const char* unit;
  const char* description;
};
constexpr CollisionColumn collisionColumns[] = {
    {"id", offsetof(CollisionRow, id), ColumnKind::Int, "",
     "the collision's number (collisions.csv's id)"},
    {"first", offsetof(CollisionRow, first), ColumnKind::Int, "",
     "the first body's sphere id"},
    {"second", offsetof(CollisionRow, second), ColumnKind::Int, "",
     "the second body's sphere id, or the wall's id if with_wall"},
    {"with_wall", offsetof(CollisionRow, withWall), ColumnKind::Int, "1",
     "1 for a sphere-wall collision"},
    {"t_begin", offsetof(CollisionRow, beginTime), ColumnKind::Double, "s",
     "begin time t_b (Def. 1)"},
    {"t_end", offsetof(CollisionRow, endTime), ColumnKind::Double, "s",
     "end time t_e (Defs. 2-3), NaN if unfinished"},
    {"collisional_time", offsetof(CollisionRow, collisionalTime), ColumnKind::Double, "s",
     "t_e - t_b"},
    {"end_criterion", offsetof(CollisionRow, endCriterion), ColumnKind::Criterion, "",
     "how it ended: eq24, eq25, eq26 or unfinished"},
    {"outcome", offsetof(CollisionRow, outcome), ColumnKind::Outcome, "",
     "what it did at t_e (Defs. 4-6)"},
    {"deformed", offsetof(CollisionRow, deformed), ColumnKind::Int, "1",
     "1 if it ended with the bodies still overlapping (Def. 5)"},
    {"peak_force", offsetof(CollisionRow, peakForce), ColumnKind::Double, "N",
     "the largest normal force applied"},
    {"min_force", offsetof(CollisionRow, minForce), ColumnKind::Double, "N",
     "the most negative raw force of the law (below 0: it turned attractive)"},
    {"peak_overlap", offsetof(CollisionRow, peakOverlap), ColumnKind::Double, "m",
     "the largest overlap"},
    {"residual_overlap", offsetof(CollisionRow, residualOverlap), ColumnKind::Double, "m",
     "the overlap at t_e"},
    {"reference_overlap", offsetof(CollisionRow, referenceOverlap), ColumnKind::Double, "m",
     "the overlap it began from (re-contact rule)"},
    {"u_normal_begin", offsetof(CollisionRow, normalVelocityBegin), ColumnKind::Double, "m/s",
     "normal relative velocity at t_b, > 0 approaching"},
    {"u_normal_end", offsetof(CollisionRow, normalVelocityEnd), ColumnKind::Double, "m/s",
     "normal relative velocity at t_e"},
    {"restitution", offsetof(CollisionRow, restitution), ColumnKind::Double, "1",
     "-u_normal_end / u_normal_begin"},
};

void copyText(char* to, std::size_t size, std::string_view text) {
  std::memset(to, 0, size);
  std::memcpy(to, text.data(), std::min(size - 1, text.size()));
}

// A collision's row of /collisions.
CollisionRow rowOf(const CollisionRecord& r) {
  CollisionRow row{};  // padding zeroed too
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
  return row;
}

// The piece of `target` whose first frame is `first`: run.h5.<first>.partial beside it.
std::filesystem::path piecePath(const std::filesystem::path& target, hsize_t first) {
  return target.string() + "." + std::to_string(first) + ".partial";
}

// Where close() builds the whole file from the pieces: run.h5.merged.partial.
std::filesystem::path mergedPath(const std::filesystem::path& target) { return target.string() + ".merged.partial"; }

// The first frames of the pieces beside `target`, ascending.
std::vector<hsize_t> piecesBeside(const std::filesystem::path& target) {
  const std::string prefix = target.filename().string() + ".", suffix = ".partial";
  std::vector<hsize_t> firsts;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) || !name.ends_with(suffix)) continue;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 19 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    firsts.push_back(std::stoull(digits));
  }
  if (ec) throw std::runtime_error("cannot list " + target.parent_path().string() + ": " + ec.message());
  std::sort(firsts.begin(), firsts.end());
  return firsts;
}

// Where the rows of /collisions wait until close(): run.h5.collisions.partial beside it.
std::filesystem::path spillPath(const std::filesystem::path& target) { return target.string() + ".collisions.partial"; }

constexpr std::size_t spillBlockRows = 4096;  // rows gathered before they go to the spill file

// The numbers of a series: measured values, or ids, flags and counts (int32 as the ids of /particles
// and /collisions, which are the engine's ints).
enum class Element { Float64, Int32 };
hid_t fileTypeOf(Element e) { return e == Element::Float64 ? H5T_IEEE_F64LE : H5T_STD_I32LE; }
hid_t memoryTypeOf(Element e) { return e == Element::Float64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT32; }
std::size_t bytesOf(Element e) { return e == Element::Float64 ? sizeof(double) : sizeof(std::int32_t); }

}  // namespace

struct Hdf5RunWriter::Impl {
  // A dataset extended at every frame: along the frame axis by one row, dims = (frames in this file,
  // inner...), rank 1 or 3 (n, 3); or along the contact axis by the frame's contacts, dims =
  // (contacts of this file's frames, inner...), rank 1 or 2 (3).
  struct Series {
    const char* name = "";  // under /frames
    const char* unit = "";
    const char* description = "";
    Element element = Element::Float64;
    bool perContact = false;
    Id dataset;
    int rank = 1;
    std::array<hsize_t, 3> dims{0, 0, 0};
    Id memory;  // the dataspace of one row in memory
  };

  // A frame's contacts, gathered for the contact series (kept: a frame allocates nothing once they have grown).
  struct ContactRows {
    std::vector<std::int32_t> first, second, withWall, frictionState, collisionId;
    std::vector<double> point, normalForce, tangentialForce, overlap;
  };

  std::filesystem::path target;
  Failure fail;
  Id file, frames, particles, walls;  // of the file being written: the main file or a piece
  Series time, position, velocity, omega, force, torque, energyTranslation, energyRotation, contactCount;
  Series contactFirst, contactSecond, contactWithWall, contactPoint, contactNormalForce, contactTangentialForce,
      contactOverlap, contactFrictionState, contactId;
  ContactRows frameContacts;
  std::vector<Series*> all;
  hsize_t count = 0;        // frames of the whole record
  hsize_t spheres = 0;
  bool writingMain = true;  // false: frames go to the piece that starts at frame pieceFirst
  hsize_t pieceFirst = 0;
  std::vector<hsize_t> closedPieces;  // the first frames of the pieces before it, ascending
  int flushEvery = 100;
  bool closed = false;
  // The rows appended: the first `spilled` in the spill file, the rest gathered here.
  std::unique_ptr<DescriptorStream> spill;
  std::vector<CollisionRow> spillBlock;
  hsize_t spilled = 0;
  bool spillNeeded = false;  // by a checkpoint: it holds rows one saved
  bool spillCreated = false;  // by this writer: only then is it removed

  std::filesystem::path mainPath() const { return temporaryPath(target); }
  std::filesystem::path writingPath() const { return writingMain ? mainPath() : piecePath(target, pieceFirst); }

  void setText(hid_t object, const char* name, const std::string& value) const { hdf5::setText(fail, object, name, value); }
  void setDouble(hid_t object, const char* name, double value) const { hdf5::setDouble(fail, object, name, value); }
  void setInt(hid_t object, const char* name, int value) const { hdf5::setInt(fail, object, name, value); }

  Id group(const char* name) const {
    return fail.check(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, name);
  }

  // A fixed-size dataset written at once (`data` may be null when it has no elements).
  void fixed(hid_t parent, const char* name, std::vector<hsize_t> dims, hid_t fileType, hid_t memType,
             const void* data, const char* unit, const char* description) const {
    Id space = fail.check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose, name);
    Id d = fail.check(H5Dcreate2(parent, name, fileType, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, name);
    hsize_t elements = 1;
    for (hsize_t n : dims) elements *= n;
    if (elements > 0) fail.check(H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
    if (unit) setText(d, "units", unit);
    setText(d, "description", description);
  }

  // A dataset with an unlimited first axis, chunked and compressed.
  Id extendible(hid_t parent, const char* name, std::vector<hsize_t> inner, hid_t fileType, std::size_t elementBytes,
                const char* unit, const char* description, hsize_t rowsHint) const {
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
    setText(d, "description", description);
    return d;
  }

  std::vector<hsize_t> innerOf(const Series& s) const {
    return s.rank == 1 ? std::vector<hsize_t>{} : s.rank == 2 ? std::vector<hsize_t>{3} : std::vector<hsize_t>{spheres, 3};
  }

  // The series, not yet opened: names, units, shapes and axes. The contact series are the rows of
  // every frame's collisions in progress in turn, frame k's the contact_count[k] after those of the
  // frames before it; a unit of nullptr: an id or a flag, no `units` attribute.
  void describeSeries() {
    enum Shape { Scalar, PerSphere, Vector };
    struct Named {
      Series* series;
      const char* name;
      const char* unit;
      Shape shape;
      Element element;
      bool perContact;
      const char* description;
    };
    constexpr Element F = Element::Float64, I = Element::Int32;
    const Named named[] = {
        {&time, "time", "s", Scalar, F, false, "the frame's simulated time"},
        {&position, "position", "m", PerSphere, F, false, "centre of each sphere"},
        {&velocity, "velocity", "m/s", PerSphere, F, false, "velocity of each sphere"},
        {&omega, "omega", "rad/s", PerSphere, F, false, "angular velocity of each sphere"},
        {&force, "force", "N", PerSphere, F, false, "sum of the contact forces on each sphere"},
        {&torque, "torque", "N m", PerSphere, F, false, "sum of the contact torques on each sphere"},
        {&energyTranslation, "kinetic_energy_translational", "J", Scalar, F, false, "sum of 1/2 m v^2"},
        {&energyRotation, "kinetic_energy_rotational", "J", Scalar, F, false, "sum of 1/2 J omega^2"},
        {&contactCount, "contact_count", "1", Scalar, I, false,
         "the frame's collisions in progress: its rows of /frames/contacts follow those of the frames before it"},
        {&contactFirst, "contacts/first", nullptr, Scalar, I, true, "the first sphere's id"},
        {&contactSecond, "contacts/second", nullptr, Scalar, I, true, "the second sphere's id, or the wall's id if with_wall"},
        {&contactWithWall, "contacts/with_wall", "1", Scalar, I, true, "1 for a sphere-wall contact"},
        {&contactPoint, "contacts/point", "m", Vector, F, true, "the contact point C (on the wall's plane for a wall)"},
        {&contactNormalForce, "contacts/normal_force", "N", Vector, F, true,
         "the normal force on the first sphere, -R n, n from the first body to the second"},
        {&contactTangentialForce, "contacts/tangential_force", "N", Vector, F, true, "the friction force on the first sphere"},
        {&contactOverlap, "contacts/overlap", "m", Scalar, F, true, "the geometric overlap"},
        {&contactFrictionState, "contacts/friction_state", nullptr, Scalar, I, true,
         "0 none (frictionless), 1 static, 2 rolling, 3 torsion-sliding"},
        {&contactId, "contacts/collision_id", nullptr, Scalar, I, true,
         "the collision's id in /collisions; 0 where the engine numbers a collision when it ends"}};
    for (const Named& n : named) {
      n.series->name = n.name;
      n.series->unit = n.unit;
      n.series->description = n.description;
      n.series->element = n.element;
      n.series->perContact = n.perContact;
      n.series->rank = n.shape == Scalar ? 1 : n.shape == Vector ? 2 : 3;
      n.series->dims = {0, n.shape == PerSphere ? spheres : n.shape == Vector ? 3 : 0, n.shape == PerSphere ? hsize_t{3} : 0};
      all.push_back(n.series);
    }
  }

  void frameMemory(Series& s) const {
    hsize_t elements = 1;
    for (hsize_t n : innerOf(s)) elements *= n;
    s.memory = fail.check(H5Screate_simple(1, &elements, nullptr), H5Sclose, s.name);
  }

  // Every series created empty in `frames` and its group contacts (a new main file or piece).
  void createSeries() {
    Id contacts = fail.check(H5Gcreate2(frames, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "contacts");
    for (Series* s : all) {
      s->dataset = extendible(frames, s->name, innerOf(*s), fileTypeOf(s->element), bytesOf(s->element), s->unit,
                              s->description, s->perContact ? 4096 : 1024);
      s->dims[0] = 0;
      frameMemory(*s);
    }
  }

  // Opens series `s` in the frames group `group` of the file `in`; it must have the record's shape
  // and hold at least `needed` rows (frames, or contacts of a contact series).
  Id openSeries(hid_t group, const Series& s, const std::filesystem::path& in, hsize_t needed) const {
    Id d = fail.check(H5Dopen2(group, s.name, H5P_DEFAULT), H5Dclose, s.name);
    Id space = fail.check(H5Dget_space(d), H5Sclose, s.name);
    std::array<hsize_t, 3> dims{0, 0, 0};
    const std::vector<hsize_t> inner = innerOf(s);
    if (H5Sget_simple_extent_ndims(space) != s.rank || H5Sget_simple_extent_dims(space, dims.data(), nullptr) < 0 ||
        !std::equal(inner.begin(), inner.end(), dims.begin() + 1))
      fail.refuse(in.filename().string() + ": /frames/" + s.name + " does not have the checkpoint's shape");
    if (dims[0] < needed)
      fail.refuse(in.filename().string() + ": /frames/" + s.name + " has " + std::to_string(dims[0]) +
                  (s.perContact ? " contacts" : " frames") + ", fewer than the " + std::to_string(needed) +
                  " the checkpoint needs from it");
    return d;
  }

  // The contacts of the first `needed` frames of the frames group `group` of the file `in`: the sum
  // of their contact_count, the rows of the contact series they take.
  hsize_t contactsOf(hid_t group, const std::filesystem::path& in, hsize_t needed) const {
    if (needed == 0) return 0;
    Id d = openSeries(group, contactCount, in, needed);
    Id space = fail.check(H5Dget_space(d), H5Sclose, contactCount.name);
    const hsize_t start = 0;
    fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &needed, nullptr), contactCount.name);
    Id memory = fail.check(H5Screate_simple(1, &needed, nullptr), H5Sclose, contactCount.name);
    std::vector<std::int32_t> counts(static_cast<std::size_t>(needed));
    fail.check(H5Dread(d, H5T_NATIVE_INT32, memory, space, H5P_DEFAULT, counts.data()),
               in.filename().string() + ": read /frames/contact_count");
    hsize_t contacts = 0;
    for (std::int32_t c : counts) {
      if (c < 0) fail.refuse(in.filename().string() + ": /frames/contact_count holds a negative count");
      contacts += static_cast<hsize_t>(c);
    }
    return contacts;
  }

  // Checks that the closed file `in` (the main file or a piece) holds `needed` frames of every series.
  void checkFrames(const std::filesystem::path& in, hsize_t needed, bool main) const {
    Id f = fail.check(H5Fopen(in.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, in.filename().string() + ": open");
    if (main)
      for (const char* g : {"particles", "walls"})
        fail.check(H5Gopen2(f, g, H5P_DEFAULT), H5Gclose, in.filename().string() + ": /" + g);
    Id g = fail.check(H5Gopen2(f, "frames", H5P_DEFAULT), H5Gclose, in.filename().string() + ": /frames");
    for (const Series* s : all)
      if (!s->perContact) openSeries(g, *s, in, needed);
    const hsize_t contacts = contactsOf(g, in, needed);
    for (const Series* s : all)
      if (s->perContact) openSeries(g, *s, in, contacts);
  }

  // Appends `rows` rows of `s` (a frame of a frame series at every output frame: the one-row case
  // allocates nothing; a frame without contacts adds no row to the contact series).
  void append(Series& s, const void* data, hsize_t rows = 1) const {
    if (rows == 0) return;
    const std::array<hsize_t, 3> start{s.dims[0], 0, 0};
    std::array<hsize_t, 3> block = s.dims;
    block[0] = rows;
    s.dims[0] += rows;
    fail.check(H5Dset_extent(s.dataset, s.dims.data()), "extend a frame dataset");
    Id space = fail.check(H5Dget_space(s.dataset), H5Sclose, "frame dataspace");
    fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr), "select a frame");
    if (rows == 1) {
      fail.check(H5Dwrite(s.dataset, memoryTypeOf(s.element), s.memory, space, H5P_DEFAULT, data), "write a frame");
      return;
    }
    hsize_t elements = rows;
    for (hsize_t n : innerOf(s)) elements *= n;
    Id memory = fail.check(H5Screate_simple(1, &elements, nullptr), H5Sclose, "frames in memory");
    fail.check(H5Dwrite(s.dataset, memoryTypeOf(s.element), memory, space, H5P_DEFAULT, data), "write frames");
  }

  // A frame's collisions in progress: its contact_count and its rows of the contact series, the
  // numbers of its contacts_NNNNNN.vtp (contactOutput).
  void appendContacts(const std::vector<ContactView>& contacts, const MotionState& state) {
    ContactRows& r = frameContacts;
    for (auto* column : {&r.first, &r.second, &r.withWall, &r.frictionState, &r.collisionId}) column->clear();
    for (auto* column : {&r.point, &r.normalForce, &r.tangentialForce, &r.overlap}) column->clear();
    const auto triple = [](std::vector<double>& to, const Vec3& v) { to.insert(to.end(), v.data(), v.data() + 3); };
    for (const ContactView& c : contacts) {
      const ContactOutput o = contactOutput(c, state);
      r.first.push_back(c.record.first);
      r.second.push_back(c.record.second);
      r.withWall.push_back(c.record.withWall ? 1 : 0);
      triple(r.point, c.geometry.point);
      triple(r.normalForce, o.normalForce);
      triple(r.tangentialForce, o.tangentialForce);
      r.overlap.push_back(o.overlap);
      r.frictionState.push_back(o.frictionState);
      r.collisionId.push_back(o.collisionId);
    }
    const auto n = static_cast<hsize_t>(contacts.size());
    const auto inFrame = static_cast<std::int32_t>(contacts.size());
    append(contactCount, &inFrame);
    append(contactFirst, r.first.data(), n);
    append(contactSecond, r.second.data(), n);
    append(contactWithWall, r.withWall.data(), n);
    append(contactPoint, r.point.data(), n);
    append(contactNormalForce, r.normalForce.data(), n);
    append(contactTangentialForce, r.tangentialForce.data(), n);
    append(contactOverlap, r.overlap.data(), n);
    append(contactFrictionState, r.frictionState.data(), n);
    append(contactId, r.collisionId.data(), n);
  }

  // The chunk shape of dataset `d`.
  std::array<hsize_t, 3> chunkOf(hid_t d, const Series& s) const {
    Id plist = fail.check(H5Dget_create_plist(d), H5Pclose, s.name);
    std::array<hsize_t, 3> chunk{0, 0, 0};
    fail.check(H5Pget_chunk(plist, s.rank, chunk.data()) == s.rank ? 0 : -1, s.name);
    return chunk;
  }

  // Appends the first `rows` frames of `from` (series `s` of the piece `in`) to `s` chunk by chunk,
  // still compressed, if both have one frame per chunk (a frame of more than chunkBytes), which is
  // where recompressing would cost: the data are the same. Returns false for other chunk shapes.
  bool copyChunks(hid_t from, Series& s, const std::filesystem::path& in, hsize_t rows) const {
    const std::array<hsize_t, 3> chunk = chunkOf(from, s);
    if (chunk[0] != 1 || chunkOf(s.dataset, s) != chunk) return false;
    const hsize_t first = s.dims[0];
    s.dims[0] += rows;
    fail.check(H5Dset_extent(s.dataset, s.dims.data()), "extend a frame dataset");
    std::vector<unsigned char> bytes;
    for (hsize_t r = 0; r < rows; ++r)
      for (hsize_t at = 0; at < s.dims[1]; at += chunk[1]) {
        const std::array<hsize_t, 3> source{r, at, 0}, into{first + r, at, 0};
        hsize_t size = 0;
        std::uint32_t filters = 0;
        fail.check(H5Dget_chunk_storage_size(from, source.data(), &size), in.filename().string() + ": " + s.name);
        bytes.resize(size);
        fail.check(H5Dread_chunk(from, H5P_DEFAULT, source.data(), &filters, bytes.data()),
                   in.filename().string() + ": read a chunk of /frames/" + s.name);
        fail.check(H5Dwrite_chunk(s.dataset, H5P_DEFAULT, filters, into.data(), size, bytes.data()),
                   std::string("write a chunk of /frames/") + s.name);
      }
    return true;
  }

  // Appends the first `pieceFrames` frames of every series of the piece `in` (and their contacts) to
  // the file being written.
  void appendPiece(const std::filesystem::path& in, hsize_t pieceFrames) const {
    Id f = fail.check(H5Fopen(in.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, in.filename().string() + ": open");
    Id g = fail.check(H5Gopen2(f, "frames", H5P_DEFAULT), H5Gclose, in.filename().string() + ": /frames");
    const hsize_t contacts = contactsOf(g, in, pieceFrames);
    std::vector<unsigned char> buffer;
    for (Series* s : all) {
      const hsize_t rows = s->perContact ? contacts : pieceFrames;
      Id d = openSeries(g, *s, in, rows);
      if (copyChunks(d, *s, in, rows)) continue;
      hsize_t perFrame = 1;
      for (hsize_t n : innerOf(*s)) perFrame *= n;
      const hsize_t blockRows = std::max<hsize_t>(1, copyBlockBytes / (perFrame * bytesOf(s->element)));
      for (hsize_t done = 0; done < rows; done += blockRows) {
        const hsize_t n = std::min(blockRows, rows - done);
        buffer.resize(n * perFrame * bytesOf(s->element));
        const std::array<hsize_t, 3> start{done, 0, 0};
        std::array<hsize_t, 3> block = s->dims;
        block[0] = n;
        Id space = fail.check(H5Dget_space(d), H5Sclose, s->name);
        fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr), s->name);
        const hsize_t elements = n * perFrame;
        Id memory = fail.check(H5Screate_simple(1, &elements, nullptr), H5Sclose, s->name);
        fail.check(H5Dread(d, memoryTypeOf(s->element), memory, space, H5P_DEFAULT, buffer.data()),
                   in.filename().string() + ": read /frames/" + s->name);
        append(*s, buffer.data(), n);
      }
    }
  }

  // The memory type of a CollisionRow, the table's columns in collisions.csv's order.
  Id collisionType() const {
    Id memType = fail.check(H5Tcreate(H5T_COMPOUND, sizeof(CollisionRow)), H5Tclose, "collision type");
    Id criterionType = fail.check(H5Tcopy(H5T_C_S1), H5Tclose, "collision type");
    fail.check(H5Tset_size(criterionType, sizeof(CollisionRow::endCriterion)), "collision type");
    Id outcomeType = fail.check(H5Tcopy(H5T_C_S1), H5Tclose, "collision type");
    fail.check(H5Tset_size(outcomeType, sizeof(CollisionRow::outcome)), "collision type");
    for (const CollisionColumn& c : collisionColumns) {
      const hid_t type = c.kind == ColumnKind::Int         ? H5T_NATIVE_INT
                         : c.kind == ColumnKind::Double    ? H5T_NATIVE_DOUBLE
                         : c.kind == ColumnKind::Criterion ? static_cast<hid_t>(criterionType)
                                                           : static_cast<hid_t>(outcomeType);
      fail.check(H5Tinsert(memType, c.name, c.offset, type), "collision type");
    }
    return memType;
  }

  // The spill file, new or (a restart) continued from its first `rows` rows: never through a link.
  void openSpill(bool continued, hsize_t rows) {
    const std::filesystem::path path = spillPath(target);
    const int fd = continued ? continueOwnFile(path, static_cast<std::uintmax_t>(rows * sizeof(CollisionRow)))
                             : createOwnFile(path);
    spill = std::make_unique<DescriptorStream>(fd, std::ios::out);
    spillCreated = true;
  }

  void closeSpill() {
    if (spill && !spill->close()) throw std::runtime_error("cannot write " + spillPath(target).string() + spill->reason());
    spill.reset();
  }

  void appendCollision(const CollisionRecord& r) {
    spillBlock.push_back(rowOf(r));
    if (spillBlock.size() >= spillBlockRows) flushSpill();
  }

  // The rows gathered, to the spill file (created by the first).
  void flushSpill() {
    if (spillBlock.empty()) return;
    if (!spill) openSpill(false, 0);
    spill->out().write(reinterpret_cast<const char*>(spillBlock.data()),
                       static_cast<std::streamsize>(spillBlock.size() * sizeof(CollisionRow)));
    if (!spill->out()) throw std::runtime_error("cannot write " + spillPath(target).string() + spill->reason());
    spilled += spillBlock.size();
    spillBlock.clear();
  }

  // A restart: the spill file cut back to the checkpoint's `spilled` rows. A stopped run's close()
  // built /collisions and removed the file: its first rows, in the main file, are those rows.
  void resumeSpill() {
    const std::filesystem::path path = spillPath(target);
    spillNeeded = spilled > 0;
    if (spilled == 0) {
      freeNameFor(path);
      return;
    }
    std::error_code ec;
    if (std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found) {
      openSpill(true, spilled);
      return;
    }
    Id f = fail.check(H5Fopen(mainPath().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
    Id d = fail.check(H5Dopen2(f, "collisions", H5P_DEFAULT), H5Dclose, "/collisions");
    Id space = fail.check(H5Dget_space(d), H5Sclose, "/collisions");
    hsize_t rows = 0;
    if (H5Sget_simple_extent_ndims(space) != 1 || H5Sget_simple_extent_dims(space, &rows, nullptr) < 0 || rows < spilled)
      fail.refuse("/collisions holds fewer than the " + std::to_string(spilled) + " collisions of the checkpoint");
    Id memType = collisionType();
    openSpill(false, 0);
    std::vector<CollisionRow> block(spillBlockRows);
    for (hsize_t first = 0; first < spilled; first += spillBlockRows) {
      const hsize_t length = std::min<hsize_t>(spillBlockRows, spilled - first);
      fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, &first, nullptr, &length, nullptr), "/collisions");
      Id memory = fail.check(H5Screate_simple(1, &length, nullptr), H5Sclose, "/collisions");
      fail.check(H5Dread(d, memType, memory, space, H5P_DEFAULT, block.data()), "read /collisions");
      spill->out().write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(length * sizeof(CollisionRow)));
    }
    if (!spill->flush()) throw std::runtime_error("cannot write " + path.string() + spill->reason());
  }

  // /collisions: the spilled rows, then `log` (in order of id, Simulation::finish), whole chunks at
  // a time: a large packing logs millions of collisions, and the table is never held in memory.
  void writeCollisions(const CollisionLog& log) {
    Id memType = collisionType();
    Id fileType = fail.check(H5Tcopy(memType), H5Tclose, "collision type");
    fail.check(H5Tpack(fileType), "collision type");

    Id d = extendible(file, "collisions", {}, fileType, sizeof(CollisionRow), nullptr,
                      "the collision log, one row per collision in order of id (collisions.csv)", 1024);
    for (const CollisionColumn& c : collisionColumns) {
      if (*c.unit) setText(d, ("units." + std::string(c.name)).c_str(), c.unit);
      setText(d, ("description." + std::string(c.name)).c_str(), c.description);
    }
    flushSpill();
    closeSpill();
    const hsize_t n = spilled + log.size();
    if (n == 0) return;
    fail.check(H5Dset_extent(d, &n), "/collisions");
    hsize_t chunk = 1;
    {
      Id plist = fail.check(H5Dget_create_plist(d), H5Pclose, "/collisions");
      fail.check(H5Pget_chunk(plist, 1, &chunk), "/collisions");
    }
    const hsize_t block = 64 * chunk;  // rows written at a time: 64 chunks, about 4 MB
    std::vector<CollisionRow> rows(static_cast<std::size_t>(std::min(n, block)));
    std::unique_ptr<DescriptorStream> in;
    if (spilled > 0) in = std::make_unique<DescriptorStream>(readOwnFile(spillPath(target)), std::ios::in);
    Id space = fail.check(H5Dget_space(d), H5Sclose, "/collisions");
    for (hsize_t first = 0; first < n; first += block) {
      const hsize_t length = std::min(block, n - first);
      const hsize_t fromSpill = first < spilled ? std::min(length, spilled - first) : 0;
      const auto spilledBytes = static_cast<std::streamsize>(fromSpill * sizeof(CollisionRow));
      if (fromSpill > 0 && !in->in().read(reinterpret_cast<char*>(rows.data()), spilledBytes))
        throw std::runtime_error("cannot read " + spillPath(target).string() + ": it is shorter than its rows");
      for (hsize_t k = fromSpill; k < length; ++k) rows[k] = rowOf(log[static_cast<std::size_t>(first + k - spilled)]);
      fail.check(H5Sselect_hyperslab(space, H5S_SELECT_SET, &first, nullptr, &length, nullptr), "/collisions");
      Id memory = fail.check(H5Screate_simple(1, &length, nullptr), H5Sclose, "/collisions");
      fail.check(H5Dwrite(d, memType, memory, space, H5P_DEFAULT, rows.data()), "/collisions");
    }
  }

  // Closes every object of the file being written, then the file. Returns false if HDF5 reports an error.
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

  // A checkpoint: the file being written is closed, so that nothing the checkpoint needs is written
  // again, and the frames after it go to a new piece. (A piece with no frames yet stays open: the
  // checkpoint needs nothing of it.)
  void startPiece() {
    if (!writingMain && pieceFirst == count) {
      fail.check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush");
      return;
    }
    if (!closeAll()) fail("close");
    if (!writingMain) closedPieces.push_back(pieceFirst);
    writingMain = false;
    pieceFirst = count;
    createPiece();
  }

  // The piece that starts at frame pieceFirst, created empty.
  void createPiece() {
    fail.file = writingPath().string();
    file = hdf5::createFile(fail, fail.file);
    setText(file, "program", "fracviz");
    setText(file, "piece_of", target.filename().string());
    frames = group("frames");
    createSeries();
    fail.check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush");
  }

  // The frames each file contributes: the main file up to the first piece, each piece up to the next.
  hsize_t framesBefore(std::size_t piece) const {
    return piece < closedPieces.size() ? closedPieces[piece] : (writingMain ? count : pieceFirst);
  }

  // Once the whole file is run.h5: the main file and every piece.
  void removePieces() const {
    removeOwnFile(mainPath());  // first: without it a restart takes run.h5, which holds every frame
    for (hsize_t first : closedPieces) removeOwnFile(piecePath(target, first));
    if (!writingMain) removeOwnFile(piecePath(target, pieceFirst));
  }
};

Hdf5RunWriter::Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, const Simulation& world,
                             const std::string& version, const std::string& scene)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target = file;
  const std::filesystem::path temporary = temporaryPath(file);
  m.fail.file = temporary.string();
  m.flushEvery = std::max(1, run.flushEvery);
  hdf5::quietErrors();  // errors become exceptions with HDF5's reason

  m.file = hdf5::createFile(m.fail, temporary);
  try {
    m.setText(m.file, "program", "fracviz");
    m.setText(m.file, "version", version);
    m.setText(m.file, "build", buildDescription());
    m.setInt(m.file, "format_version", formatVersion);
    m.setText(m.file, "units", units);
    m.setText(m.file, "scene_name", run.resolved.value("name", std::string()));
    m.setText(m.file, "variant", run.name);
    m.setText(m.file, "description", run.description);
    m.setText(m.file, "scene", scene);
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
    m.fixed(m.particles, "id", {n}, H5T_STD_I32LE, H5T_NATIVE_INT, ids.data(), nullptr, "the spheres' ids in the scene");
    m.fixed(m.particles, "radius", {n}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, radius.data(), "m", "radius");
    m.fixed(m.particles, "mass", {n}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, mass.data(), "kg", "mass");
    m.fixed(m.particles, "inertia", {n}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, inertia.data(), "kg m^2", "moment of inertia, 2/5 m r^2");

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
    m.fixed(m.walls, "id", {w}, H5T_STD_I32LE, H5T_NATIVE_INT, wallIds.data(), nullptr, "the walls' ids in the scene");
    m.fixed(m.walls, "point", {w, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, points.data(), "m", "a point of the plane");
    m.fixed(m.walls, "normal", {w, 3}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, normals.data(), nullptr, "unit normal, towards the free side");

    m.frames = m.group("frames");
    m.spheres = n;
    m.describeSeries();
    m.createSeries();
    m.fail.check(H5Fflush(m.file, H5F_SCOPE_LOCAL), "flush");
  } catch (...) {
    m.closeAll();
    removeOwnFile(temporary);
    throw;
  }
}

Hdf5RunWriter::Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, StateReader& resume)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target = file;
  m.count = resume.getCount();
  m.spilled = resume.getCount();
  m.fail.verb = "cannot continue";
  m.fail.file = temporaryPath(file).string();
  m.flushEvery = std::max(1, run.flushEvery);
  m.spheres = static_cast<hsize_t>(run.spheres.size());
  m.describeSeries();
  hdf5::quietErrors();
  // The main file: run.h5.partial of a killed run, else run.h5 of a stopped one, renamed. The pieces
  // the checkpoint needs start before its frame count; those after it were written after it.
  reopenTemporary(file);
  std::vector<hsize_t> pieces = piecesBeside(file), stale;
  while (!pieces.empty() && pieces.back() >= m.count) {
    stale.push_back(pieces.back());
    pieces.pop_back();
  }
  m.closedPieces = pieces;
  m.writingMain = false;
  m.pieceFirst = m.count;
  m.fail.file = file.string();
  for (std::size_t k = 0; k <= pieces.size(); ++k) {
    const hsize_t first = k == 0 ? 0 : pieces[k - 1];
    m.checkFrames(k == 0 ? m.mainPath() : piecePath(file, first), m.framesBefore(k) - first, k == 0);
  }
  for (hsize_t first : stale) removeOwnFile(piecePath(file, first));
  removeOwnFile(mergedPath(file));
  m.resumeSpill();
  m.fail.verb = "cannot write";
  m.createPiece();
}

void Hdf5RunWriter::save(StateWriter& out) {
  Impl& m = *impl_;
  m.startPiece();
  out.putCount(m.count);
  m.flushSpill();
  if (m.spill && !m.spill->flush()) throw std::runtime_error("cannot write " + spillPath(m.target).string() + m.spill->reason());
  out.putCount(m.spilled);
  m.spillNeeded = m.spilled > 0;
}

void Hdf5RunWriter::appendCollision(const CollisionRecord& record) { impl_->appendCollision(record); }

Hdf5RunWriter::~Hdf5RunWriter() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closeAll();
  // What a checkpoint may still need stays: the main file once a piece was begun, and the closed pieces.
  removeOwnFile(m.writingPath());
  removeOwnFile(mergedPath(m.target));
  if (discarded_) m.removePieces();
  if (m.spill) m.spill->close();
  if ((discarded_ || !m.spillNeeded) && m.spillCreated) removeOwnFile(spillPath(m.target));
}

std::size_t Hdf5RunWriter::frames() const { return static_cast<std::size_t>(impl_->count); }

void Hdf5RunWriter::writeFrame(const Simulation& world, const ParticleLoads& loads,
                               const std::vector<ContactView>& contacts) {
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
  m.appendContacts(contacts, s);
  ++m.count;
  if (m.count % static_cast<hsize_t>(m.flushEvery) == 0) {
    m.setDouble(m.file, "time_reached", s.t);
    m.fail.check(H5Fflush(m.file, H5F_SCOPE_LOCAL), "flush");
  }
}

void Hdf5RunWriter::close(const Simulation& world, bool complete) {
  Impl& m = *impl_;
  if (m.closed) return;
  if (!m.writingMain) {  // the record is in pieces: the whole file is built beside them, from a copy of the main file
    if (!m.closeAll()) m.fail("close");
    const std::filesystem::path merged = mergedPath(m.target);
    m.fail.file = merged.string();
    copyToOwnFile(m.mainPath(), merged);
    m.file = m.fail.check(H5Fopen(merged.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open");
    m.frames = m.fail.check(H5Gopen2(m.file, "frames", H5P_DEFAULT), H5Gclose, "/frames");
    const hsize_t mainFrames = m.framesBefore(0), mainContacts = m.contactsOf(m.frames, merged, mainFrames);
    for (Impl::Series* s : m.all) {
      const hsize_t rows = s->perContact ? mainContacts : mainFrames;
      s->dataset = m.openSeries(m.frames, *s, merged, rows);
      s->dims[0] = rows;  // the main file's frames after the first piece's start are not the run's
      m.fail.check(H5Dset_extent(s->dataset, s->dims.data()), s->name);
      m.frameMemory(*s);
    }
    if (H5Lexists(m.file, "collisions", H5P_DEFAULT) > 0)  // a stopped run's log: written again below
      m.fail.check(H5Ldelete(m.file, "collisions", H5P_DEFAULT), "remove the stopped run's /collisions");
    std::vector<hsize_t> pieces = m.closedPieces;
    pieces.push_back(m.pieceFirst);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const hsize_t end = k + 1 < pieces.size() ? pieces[k + 1] : m.count;
      if (end > pieces[k]) m.appendPiece(piecePath(m.target, pieces[k]), end - pieces[k]);
    }
  }
  m.writeCollisions(world.log());
  m.setInt(m.file, "complete", complete ? 1 : 0);
  m.setDouble(m.file, "time_reached", world.time());
  if (!m.closeAll()) m.fail("close");
  if (m.writingMain) {
    commitTemporary(m.target);
  } else {
    commitFile(mergedPath(m.target), m.target);
    m.removePieces();
  }
  removeOwnFile(spillPath(m.target));  // its rows are in /collisions
  m.closed = true;
}

}  // namespace fracviz
