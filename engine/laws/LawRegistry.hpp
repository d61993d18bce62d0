#pragma once
// The normal laws a scene can name, each with the parameters it declares (name, unit, range) and
// how to build it from their values, and how to fit it to a target t_c and e. The scene loader, its
// messages, the column study, calibration and the fuzzer's dictionary take the names and specs from
// here, so a new law is its own two files and one row in LawRegistry.cpp (docs/architecture.md,
// "Adding a normal law").
#include "engine/laws/LawCalibration.hpp"
#include "engine/laws/NormalLaw.hpp"

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fracviz {

struct LawParameter {
  enum class Kind { Number, Flag, Choice };
  std::string name;  // the scene key
  Kind kind = Kind::Number;
  std::string unit;     // SI, for a number ("1" when it has none)
  std::string meaning;  // one line, for docs and messages
  // A number's interval; -inf/inf: unbounded.
  double low = -std::numeric_limits<double>::infinity();
  bool lowClosed = false;
  double high = std::numeric_limits<double>::infinity();
  bool highClosed = false;
  std::vector<std::string> choices;  // Choice: the strings it takes, its value is the index
  bool required = true;
  // An optional parameter's value when the scene leaves it out (a Flag's 0 or 1, a Choice's index);
  // none: the law tells "not given" apart (LawValues::given).
  std::optional<double> fallback;
};

// The values of one law's parameters, by name: a number as it is, a Flag as 0 or 1, a Choice as
// the index of its string.
class LawValues {
 public:
  void set(const std::string& name, double value) { values_[name] = value; }
  bool given(std::string_view name) const { return values_.find(name) != values_.end(); }
  double operator[](std::string_view name) const;  // throws std::out_of_range naming it
  bool flag(std::string_view name) const { return (*this)[name] != 0; }

 private:
  std::map<std::string, double, std::less<>> values_;
};

// What a law may need from the run it is built for.
struct LawContext {
  double duration = 0;  // the run's: no collision is older (the fractional law's memory horizon)
};

// A rule between parameters that the values break: the parameter to blame and what it must be
// ("must be >= k1 (5)"); the loader adds where and what was given.
struct LawRuleBroken {
  std::string parameter;
  std::string expected;
};

struct LawSpec {
  std::string type;     // the scene's "type"
  std::string summary;  // the force, in one line
  std::vector<LawParameter> parameters;  // in the order they are read and listed
  std::function<std::optional<LawRuleBroken>(const LawValues&)> rules;  // may be empty
  std::function<std::shared_ptr<const NormalLaw>(const LawValues&, const LawContext&)> make;
  // The law's fit to a target t_c and e (engine/laws/LawCalibration.hpp), which calibration and the
  // column study run; empty: the law has none.
  std::function<LawFit(const CalibrationTarget&, const HeadOnTrial&)> calibrate;
};

// Every law, in the order the docs and messages list them.
const std::vector<LawSpec>& lawRegistry();
// The law of that type, or null.
const LawSpec* findLaw(std::string_view type);
// "linear, kuwabara-kono, ...": the types, for messages.
std::string lawTypeList();

}  // namespace fracviz
