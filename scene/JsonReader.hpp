#pragma once
// A path-tracking reader over nlohmann::json for validating scene files. Every error names the JSON
// path, what was expected and what was found: `particles[1].radius: must be > 0, got -0.003`.
// Reading an object's member marks the key as known; finish() then rejects every other key.
#include "engine/core/Body.hpp"
#include "engine/core/NumberText.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fracviz {

// A scene that cannot be run as written (bad JSON, wrong type, out of range, unknown key, ...).
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `value` as it would appear in the file, shortened when long: "fast", [1,2], -0.003.
std::string describe(const nlohmann::json& value);

class JsonReader {
 public:
  // `value` must outlive the reader. `path` is "" for the document root.
  JsonReader(const nlohmann::json& value, std::string path);

  const nlohmann::json& value() const { return *value_; }
  const std::string& path() const { return path_; }
  std::string pathOf(std::string_view key) const;  // "time" + "step" -> "time.step"

  // --- objects ---------------------------------------------------------------------------------
  // Throws unless the value is an object.
  void expectObject() const;
  // True if the key is present (and not marked as read).
  bool has(std::string_view key) const;
  // The member `key`, marked as read. Throws `path.key: required key is missing` if absent.
  JsonReader required(std::string_view key);
  // The member `key` if present; either way `key` counts as a known key.
  std::optional<JsonReader> optional(std::string_view key);
  // Rejects the first key that was never asked for: `path.key: unknown key (expected one of: ...)`.
  void finish() const;

  // --- arrays ----------------------------------------------------------------------------------
  // The elements, each with its path `path[i]`. Throws unless the value is an array.
  std::vector<JsonReader> elements() const;
  // The number of elements and element i (path `path[i]`), for a list too long to hold a reader
  // per element. Both throw unless the value is an array.
  std::size_t size() const;
  JsonReader element(std::size_t i) const;

  // --- scalars ---------------------------------------------------------------------------------
  double number() const;                // finite
  int integer() const;                  // a number with an integral value that fits an int
  bool boolean() const;
  std::string string() const;
  Vec3 vector3() const;                 // an array of 3 finite numbers
  // A string from a fixed set: its index in `names`; else `must be one of a, b, got <the value>`.
  std::size_t oneOf(std::initializer_list<std::string_view> names) const;

  // Checked numbers: `must be > 0, got -0.003` and so on.
  double positive() const;              // > 0
  double nonNegative() const;           // >= 0
  double inInterval(double low, bool lowClosed, double high, bool highClosed) const;

  // `path: <expected>, got <the value>`.
  [[noreturn]] void fail(std::string_view expected) const;
  // `path: <message>` with no "got" part.
  [[noreturn]] void failWith(std::string_view message) const;

 private:
  const nlohmann::json* value_;
  std::string path_;
  std::vector<std::string> known_;  // keys asked for, in the order asked
};


// The path of member `key` of the value at `path`: `time.step`, or, for a key that is not a short
// run of printable ASCII (it comes from the file: a NUL, a newline, a dot, 5000 characters), the
// key quoted and shortened, `output["\u0000"]`, so that a message is always one readable line.
std::string memberPath(const std::string& path, std::string_view key);

// `text` with control characters escaped (\u000a) and bytes that are not UTF-8 written as \xff:
// for messages quoting the file (the JSON parser's "last read: ..." part).
std::string printable(std::string_view text);

}  // namespace fracviz
