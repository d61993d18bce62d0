#include "results/VtkFrameWriter.hpp"

#include "results/AtomicFile.hpp"
#include "results/ContactOutput.hpp"
#include "results/OwnFile.hpp"
#include "results/PvdCollection.hpp"
#include "results/WallQuad.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <malloc.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracviz {

namespace {

template <class Array>
Array* named(vtkNew<Array>& array, const char* name, int components, vtkIdType tuples) {
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(tuples);
  return array.GetPointer();
}

void setTuple(vtkDoubleArray* array, vtkIdType k, const Vec3& v) {
  double* p = array->GetPointer(3 * k);
  p[0] = v.x();
  p[1] = v.y();
  p[2] = v.z();
}

// The 3 x n column-major matrix is n xyz triples in a row: VTK's layout.
void copyColumns(vtkDoubleArray* array, const Eigen::Matrix3Xd& m) {
  std::copy_n(m.data(), m.size(), array->GetPointer(0));
  array->Modified();
}

// `data` as an unstructured grid of cells of one `type`: its points, cells and arrays shared, not
// copied, so that the grid follows what is written into the polydata's arrays.
void shareAsGrid(vtkUnstructuredGrid* grid, vtkPolyData* data, vtkCellArray* cells, int type) {
  grid->SetPoints(data->GetPoints());
  grid->SetCells(type, cells);
  grid->GetPointData()->ShallowCopy(data->GetPointData());
  grid->GetCellData()->ShallowCopy(data->GetCellData());
  grid->GetFieldData()->ShallowCopy(data->GetFieldData());
}

}  // namespace

struct VtkFrameWriter::Impl {
  std::filesystem::path dir;
  VtkFormat format = VtkFormat::PolyData;
  std::string extension;  // ".vtp" or ".vtu"
  std::vector<double> times;
  std::size_t nextCollection = 1;  // rewrite the .pvd files when the stream reaches this length
  vtkSmartPointer<vtkXMLWriter> writer;
  // The frames in VtkFormat::UnstructuredGrid: views of `particles` and `contacts`.
  vtkNew<vtkUnstructuredGrid> particlesGrid, contactsGrid;

  vtkNew<vtkPolyData> particles;
  vtkNew<vtkDoubleArray> particleCoords, pRadius, pMass, pVelocity, pOmega, pForce, pTorque;
  vtkNew<vtkIntArray> particleIds, particleContacts;
  vtkNew<vtkDoubleArray> particleTime;

  vtkNew<vtkPolyData> contacts;
  vtkNew<vtkDoubleArray> contactCoords, normalForce, tangentialForce, overlap, contactTime;
  vtkNew<vtkIntArray> frictionState, collisionId;
  vtkNew<vtkCellArray> lines;

  // VTK writes the document to memory (its file output seeks back and forth in small writes),
  // then AtomicFile writes it out in one go.
  void write(vtkDataObject* data, const std::filesystem::path& target) {
    writer->SetInputData(data);
    const int ok = writer->Write();
    const unsigned long code = writer->GetErrorCode();
    writer->SetInputData(nullptr);
    if (ok != 1 || code != vtkErrorCode::NoError)
      throw std::runtime_error("cannot write " + target.string() + ": " + writer->GetClassName() + ": " +
                               (code != vtkErrorCode::NoError ? vtkErrorCode::GetStringFromErrorCode(code) : "failed"));
    AtomicFile out(target);
    const std::string& text = writer->GetOutputString();
    out.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
    out.commit();
  }

  // The polydata `data` as the format's file.
  void write(vtkPolyData* data, vtkUnstructuredGrid* grid, const std::filesystem::path& target) {
    if (format == VtkFormat::UnstructuredGrid) write(grid, target);
    else write(data, target);
  }

  void writeCollections() {
    writePvd(dir / "particles.pvd", "particles", times, extension);
    writePvd(dir / "contacts.pvd", "contacts", times, extension);
  }

  void setUp(const std::filesystem::path& framesDir, const Simulation& world, VtkFormat kind) {
    dir = framesDir;
    format = kind;
    extension = format == VtkFormat::UnstructuredGrid ? ".vtu" : ".vtp";
    if (format == VtkFormat::UnstructuredGrid) writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    else writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    std::error_code ec;
    std::filesystem::create_directories(framesDir, ec);
    if (ec) throw std::runtime_error("cannot create " + framesDir.string() + ": " + ec.message());
    // vtkZLibDataCompressor calls zlib's compress2() per array, which allocates and frees ~260 kB of
    // deflate state each time; with glibc's default trim threshold (128 kB) every free returns the
    // pages to the system and the next call faults them in again, which made a frame cost ~3 ms of
    // system time. Keeping up to 32 MB of free heap makes it ~0.3 ms.
    mallopt(M_TRIM_THRESHOLD, 32 * 1024 * 1024);
    writer->WriteToOutputStringOn();
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw binary
    writer->SetCompressorTypeToZLib();
    writer->SetHeaderTypeToUInt64();
    setUpParticles(world);
    setUpContacts();
  }

  void setUpParticles(const Simulation& world) {
    const auto n = static_cast<vtkIdType>(world.spheres().size());
    vtkNew<vtkPoints> points;
    points->SetData(named(particleCoords, "position", 3, n));
    particles->SetPoints(points);
    vtkNew<vtkCellArray> verts;
    verts->AllocateExact(n, n);
    for (vtkIdType k = 0; k < n; ++k) verts->InsertNextCell(1, &k);
    particles->SetVerts(verts);
    vtkPointData* data = particles->GetPointData();
    data->AddArray(named(particleIds, "id", 1, n));
    data->AddArray(named(pRadius, "radius", 1, n));
    data->AddArray(named(pMass, "mass", 1, n));
    data->AddArray(named(pVelocity, "velocity", 3, n));
    data->AddArray(named(pOmega, "omega", 3, n));
    data->AddArray(named(pForce, "force", 3, n));
    data->AddArray(named(pTorque, "torque", 3, n));
    data->AddArray(named(particleContacts, "active_contacts", 1, n));
    for (vtkIdType k = 0; k < n; ++k) {
      const Sphere& s = world.spheres()[static_cast<std::size_t>(k)];
      particleIds->SetValue(k, s.id);
      pRadius->SetValue(k, s.radius);
      pMass->SetValue(k, s.mass);
    }
    // The writer caches these constant arrays' ranges at the first frame it writes, and from then
    // on writes their XML elements in another (equivalent) form. Caching them here makes every
    // frame the same bytes whether it is a run's first or a restarted run's first.
    for (vtkDataArray* constant : std::initializer_list<vtkDataArray*>{particleIds, pRadius, pMass}) constant->GetRange();
    particles->GetFieldData()->AddArray(named(particleTime, "time", 1, 1));
    shareAsGrid(particlesGrid, particles, particles->GetVerts(), VTK_VERTEX);
  }

  void setUpContacts() {
    vtkNew<vtkPoints> points;
    points->SetData(named(contactCoords, "position", 3, 0));
    contacts->SetPoints(points);
    contacts->SetLines(lines);
    vtkCellData* data = contacts->GetCellData();
    data->AddArray(named(normalForce, "normal_force", 3, 0));
    data->AddArray(named(tangentialForce, "tangential_force", 3, 0));
    data->AddArray(named(frictionState, "friction_state", 1, 0));
    data->AddArray(named(overlap, "overlap", 1, 0));
    data->AddArray(named(collisionId, "collision_id", 1, 0));
    contacts->GetFieldData()->AddArray(named(contactTime, "time", 1, 1));
    shareAsGrid(contactsGrid, contacts, lines, VTK_LINE);
  }

  void writeWalls(const Simulation& world) {
    const std::vector<Wall>& walls = world.walls();
    const Box box = frameBox(world.state().position, world.spheres(), walls);
    const auto m = static_cast<vtkIdType>(walls.size());
    vtkNew<vtkPolyData> data;
    vtkNew<vtkDoubleArray> coords, normals;
    vtkNew<vtkIntArray> ids;
    vtkNew<vtkPoints> points;
    points->SetData(named(coords, "position", 3, 4 * m));
    vtkNew<vtkCellArray> quads;
    quads->AllocateExact(m, 4 * m);
    named(ids, "id", 1, m);
    named(normals, "normal", 3, m);
    for (vtkIdType w = 0; w < m; ++w) {
      const Wall& wall = walls[static_cast<std::size_t>(w)];
      const std::array<Vec3, 4> corners = wallQuad(wall, box);
      vtkIdType cell[4];
      for (vtkIdType c = 0; c < 4; ++c) {
        setTuple(coords, 4 * w + c, corners[static_cast<std::size_t>(c)]);
        cell[c] = 4 * w + c;
      }
      quads->InsertNextCell(4, cell);
      ids->SetValue(w, wall.id);
      setTuple(normals, w, wall.normal);
    }
    data->SetPoints(points);
    data->SetPolys(quads);
    data->GetCellData()->AddArray(ids);
    data->GetCellData()->SetNormals(normals);
    vtkNew<vtkUnstructuredGrid> grid;
    shareAsGrid(grid, data, quads, VTK_QUAD);
    write(data, grid, dir / ("walls" + extension));
  }
};

VtkFrameWriter::VtkFrameWriter(const std::filesystem::path& framesDir, const Simulation& world, VtkFormat format)
    : impl_(std::make_unique<Impl>()) {
  impl_->setUp(framesDir, world, format);
  impl_->writeWalls(world);
  impl_->writeCollections();
}

VtkFrameWriter::VtkFrameWriter(const std::filesystem::path& framesDir, const Simulation& world, StateReader& resume)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.times = resume.getDoubles();
  m.nextCollection = resume.getCount();
  // The checkpoint's format, whatever the restarted run's --vtk-format: one run's frames are of one kind.
  m.setUp(framesDir, world, resume.getCount() == 1 ? VtkFormat::UnstructuredGrid : VtkFormat::PolyData);
  if (!std::filesystem::exists(framesDir / ("walls" + m.extension)))
    throw std::runtime_error("cannot continue " + framesDir.string() + ": walls" + m.extension + " is not there any more");
  // Frames written after the checkpoint (before the run was stopped or killed) are written again.
  for (std::size_t index = m.times.size();; ++index) {
    bool found = false;
    for (const char* stem : {"particles", "contacts"}) {
      const std::filesystem::path frame = framesDir / frameFileName(stem, index, m.extension);
      found = removeOwnFile(frame) || found;
      found = removeOwnFile(temporaryPath(frame)) || found;
    }
    if (!found) break;
  }
}

void VtkFrameWriter::save(StateWriter& out) const {
  out.putDoubles(impl_->times);
  out.putCount(impl_->nextCollection);
  out.putCount(impl_->format == VtkFormat::UnstructuredGrid ? 1 : 0);
}

VtkFrameWriter::~VtkFrameWriter() = default;

std::size_t VtkFrameWriter::frames() const { return impl_->times.size(); }

void VtkFrameWriter::writeFrame(const Simulation& world, const ParticleLoads& loads,
                                const std::vector<ContactView>& active) {
  Impl& m = *impl_;
  const MotionState& s = world.state();
  const std::size_t index = m.times.size();

  copyColumns(m.particleCoords, s.position);
  copyColumns(m.pVelocity, s.velocity);
  copyColumns(m.pOmega, s.omega);
  copyColumns(m.pForce, loads.force);
  copyColumns(m.pTorque, loads.torque);
  std::copy(loads.contacts.begin(), loads.contacts.end(), m.particleContacts->GetPointer(0));
  m.particleContacts->Modified();
  m.particleTime->SetValue(0, s.t);
  m.particleTime->Modified();  // SetValue keeps the array's cached range, which the XML header writes
  m.particles->Modified();
  if (m.format == VtkFormat::UnstructuredGrid) m.particlesGrid->Modified();
  m.write(m.particles, m.particlesGrid, m.dir / frameFileName("particles", index, m.extension));

  const auto count = static_cast<vtkIdType>(active.size());
  m.contactCoords->SetNumberOfTuples(2 * count);
  m.normalForce->SetNumberOfTuples(count);
  m.tangentialForce->SetNumberOfTuples(count);
  m.frictionState->SetNumberOfTuples(count);
  m.overlap->SetNumberOfTuples(count);
  m.collisionId->SetNumberOfTuples(count);
  m.lines->Reset();
  for (vtkIdType q = 0; q < count; ++q) {
    const ContactOutput c = contactOutput(active[static_cast<std::size_t>(q)], s);
    setTuple(m.contactCoords, 2 * q, c.from);
    setTuple(m.contactCoords, 2 * q + 1, c.to);
    const vtkIdType ends[2] = {2 * q, 2 * q + 1};
    m.lines->InsertNextCell(2, ends);
    setTuple(m.normalForce, q, c.normalForce);
    setTuple(m.tangentialForce, q, c.tangentialForce);
    m.frictionState->SetValue(q, c.frictionState);
    m.overlap->SetValue(q, c.overlap);
    m.collisionId->SetValue(q, c.collisionId);
  }
  m.contactTime->SetValue(0, s.t);
  // SetValue and GetPointer keep each array's cached range, which the XML header writes (RangeMin,
  // RangeMax): without Modified() a frame would carry the range of an earlier frame.
  for (vtkDataArray* array : std::initializer_list<vtkDataArray*>{m.contactCoords, m.normalForce, m.tangentialForce,
                                                                  m.frictionState, m.overlap, m.collisionId, m.contactTime})
    array->Modified();
  m.contacts->Modified();
  if (m.format == VtkFormat::UnstructuredGrid) m.contactsGrid->SetCells(VTK_LINE, m.lines);  // the cell types follow the count
  m.write(m.contacts, m.contactsGrid, m.dir / frameFileName("contacts", index, m.extension));

  m.times.push_back(s.t);
  if (m.times.size() >= m.nextCollection) {
    m.writeCollections();
    m.nextCollection = 2 * m.times.size();
  }
}

void VtkFrameWriter::close() { impl_->writeCollections(); }

}  // namespace fracviz
