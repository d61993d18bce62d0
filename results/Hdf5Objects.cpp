#include "results/Hdf5Objects.hpp"

#include "results/OwnFile.hpp"

#include <stdexcept>

namespace fracviz::hdf5 {

namespace {
herr_t innermost(unsigned n, const H5E_error2_t* error, void* out) {
  if (n == 0 && error && error->desc) *static_cast<std::string*>(out) = error->desc;
  return 0;
}

Id textType(const Failure& fail) {
  Id t = fail.check(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  fail.check(H5Tset_size(t, H5T_VARIABLE), "string type");
  fail.check(H5Tset_cset(t, H5T_CSET_UTF8), "string type");
  return t;
}

Id attribute(const Failure& fail, hid_t object, const char* name, hid_t type) {
  if (H5Aexists(object, name) > 0) return fail.check(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, name);
  Id space = fail.check(H5Screate(H5S_SCALAR), H5Sclose, name);
  return fail.check(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, name);
}

Id existing(const Failure& fail, hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) fail.refuse(std::string("no attribute ") + name);
  return fail.check(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, name);
}
}  // namespace

std::string reason() {
  std::string text;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &text);
  H5Eclear2(H5E_DEFAULT);
  if (text.empty()) return "HDF5 error";
  // A failed system call: "file write failed: time = ..., filename = ..., errno = 28, error message =
  // 'No space left on device', buf = ...": its first words and the system's reason say it all.
  const std::string quoted = "error message = '";
  const std::size_t message = text.find(quoted), details = text.find(": time = ");
  if (message != std::string::npos && details != std::string::npos) {
    const std::size_t begin = message + quoted.size(), end = text.find('\'', begin);
    if (end != std::string::npos) return text.substr(0, details) + ": " + text.substr(begin, end - begin);
  }
  return text;
}

void quietErrors() {
  // Once, before HDF5 initialises itself: without its exit handler. A file whose close failed (a
  // full disk) stays half closed in HDF5's tables, and closing it again at exit crashes; every
  // file fracviz writes is closed by its Id before then, so the handler has nothing left to do.
  static const bool once = [] {
    H5dont_atexit();
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

void Failure::operator()(std::string_view what) const { refuse(std::string(what) + ": " + reason()); }

void Failure::refuse(std::string_view what) const { throw std::runtime_error(verb + " " + file + ": " + std::string(what)); }

Id createFile(const Failure& fail, const std::filesystem::path& file) {
  freeNameFor(file);
  return fail.check(H5Fcreate(file.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
}

void setText(const Failure& fail, hid_t object, const char* name, const std::string& value) {
  Id type = textType(fail);
  Id a = attribute(fail, object, name, type);
  const char* text = value.c_str();
  fail.check(H5Awrite(a, type, &text), name);
}

void setDouble(const Failure& fail, hid_t object, const char* name, double value) {
  Id a = attribute(fail, object, name, H5T_IEEE_F64LE);
  fail.check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), name);
}

void setInt(const Failure& fail, hid_t object, const char* name, int value) {
  Id a = attribute(fail, object, name, H5T_STD_I32LE);
  fail.check(H5Awrite(a, H5T_NATIVE_INT, &value), name);
}

std::string getText(const Failure& fail, hid_t object, const char* name) {
  Id a = existing(fail, object, name);
  Id type = textType(fail);
  Id stored = fail.check(H5Aget_type(a), H5Tclose, name);
  if (H5Tget_class(stored) != H5T_STRING || H5Tis_variable_str(stored) <= 0) fail.refuse(std::string(name) + " is not text");
  char* text = nullptr;
  fail.check(H5Aread(a, type, &text), name);
  std::string value = text ? text : "";
  H5free_memory(text);
  return value;
}

double getDouble(const Failure& fail, hid_t object, const char* name) {
  Id a = existing(fail, object, name);
  double value = 0;
  fail.check(H5Aread(a, H5T_NATIVE_DOUBLE, &value), name);
  return value;
}

int getInt(const Failure& fail, hid_t object, const char* name) {
  Id a = existing(fail, object, name);
  int value = 0;
  fail.check(H5Aread(a, H5T_NATIVE_INT, &value), name);
  return value;
}

}  // namespace fracviz::hdf5
