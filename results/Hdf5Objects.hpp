#pragma once
// Small RAII and error helpers over HDF5's C API, shared by run.h5 (Hdf5RunWriter) and the
// checkpoint file (CheckpointFile): identifiers closed by their own close function, HDF5's
// innermost message as the exception's text, scalar attributes. Only for results/*.cpp: it
// includes hdf5.h.
#include <hdf5.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

namespace fracviz::hdf5 {

// An HDF5 identifier, closed with its own close function.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { reset(); }
  operator hid_t() const { return id_; }
  // Closes now; returns false if HDF5 reports an error.
  bool reset() {
    bool ok = true;
    if (id_ >= 0 && closer_) ok = closer_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// HDF5's own message for the error just reported (call quietErrors() first), and clears it.
std::string reason();
// Turns off HDF5's automatic printing of errors: they become exceptions with reason(). Called
// before the first HDF5 call of any path; the first call also keeps HDF5 from closing files at exit.
void quietErrors();

// Throws std::runtime_error "<verb> <file>: <what>: <HDF5's reason>". The message is built only
// on failure: checks run for every frame.
struct Failure {
  std::string verb = "cannot write";
  std::string file;
  [[noreturn]] void operator()(std::string_view what) const;
  // "<verb> <file>: <what>", for a failure that is not HDF5's (it has no reason to add).
  [[noreturn]] void refuse(std::string_view what) const;
  Id check(hid_t id, Id::Closer closer, std::string_view what) const {
    if (id < 0) (*this)(what);
    return Id(id, closer);
  }
  void check(herr_t status, std::string_view what) const {
    if (status < 0) (*this)(what);
  }
};

// Creates the HDF5 file `file`, new: a killed run's leftover regular file there is removed first,
// anything else is refused (results/OwnFile.hpp), and H5F_ACC_EXCL makes HDF5 create it, never
// open what is there.
Id createFile(const Failure& fail, const std::filesystem::path& file);

// Scalar attributes of `object`, created or overwritten.
void setText(const Failure& fail, hid_t object, const char* name, const std::string& value);
void setDouble(const Failure& fail, hid_t object, const char* name, double value);
void setInt(const Failure& fail, hid_t object, const char* name, int value);
// Read back; a missing attribute or another type is a failure naming it.
std::string getText(const Failure& fail, hid_t object, const char* name);
double getDouble(const Failure& fail, hid_t object, const char* name);
int getInt(const Failure& fail, hid_t object, const char* name);

}  // namespace fracviz::hdf5
