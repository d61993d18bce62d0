#include "scene/ColumnStudy.hpp"

#include "engine/laws/LawRegistry.hpp"
#include "engine/studies/Calibration.hpp"
#include "scene/JsonReader.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace fracviz {
namespace {

ColumnLawSpec parseLaw(JsonReader r, std::set<std::string>& names) {
  r.expectObject();
  ColumnLawSpec law;
  const JsonReader nameReader = r.required("name");
  law.name = nameReader.string();
  if (law.name.empty()) nameReader.fail("must be a non-empty string");
  // The name is a field of calibration.csv and energy_lost.csv, written as it is.
  if (std::any_of(law.name.begin(), law.name.end(), [](char ch) {
        return ch == ',' || ch == '"' || std::iscntrl(static_cast<unsigned char>(ch));
      }))
    nameReader.fail("must not hold a comma, a double quote or a control character (it is a CSV field)");
  if (!names.insert(law.name).second) nameReader.fail("must be unique among the laws");

  const JsonReader typeReader = r.required("type");
  law.type = typeReader.value().is_string() ? typeReader.string() : "";
  if (!law.eventDriven() && !(findLaw(law.type) && hasCalibration(law.type))) {
    std::string types;
    for (const LawSpec& spec : lawRegistry())
      if (hasCalibration(spec.type)) types += spec.type + ", ";
    typeReader.fail("must be one of " + types + "event-driven");
  }

  if (law.fractional()) {
    if (auto a = r.optional("a")) law.conversionDegree = a->inInterval(0.0, false, 1.0, false);
    if (auto rule = r.optional("rule")) {
      constexpr ConversionDegreeRule::Kind kinds[] = {ConversionDegreeRule::Kind::Constant, ConversionDegreeRule::Kind::Scale,
                                                      ConversionDegreeRule::Kind::Derivative};
      law.rule = kinds[rule->oneOf({"constant", "scale", "derivative"})];
    }
    if (auto slope = r.optional("slope")) {
      if (law.rule != ConversionDegreeRule::Kind::Derivative) slope->failWith("only the derivative rule has a slope");
      law.slope = slope->nonNegative();
    } else {
      law.slope = -1;  // the base a, once known
    }
    if (auto ceiling = r.optional("ceiling")) law.ceiling = ceiling->inInterval(0.0, false, 1.0, false);
  } else if (law.eventDriven()) {
    if (auto cut = r.optional("elasticBelow")) law.elasticBelow = cut->nonNegative();
  }
  r.finish();
  return law;
}
}  // namespace

ColumnStudySpec parseColumnStudy(JsonReader& root) {
  ColumnStudySpec study;
  JsonReader column = root.required("column");
  column.expectObject();
  study.setup.radius = column.required("radius").positive();
  study.setup.mass = column.required("mass").positive();
  study.setup.speed = column.required("speed").positive();
  const JsonReader stepReader = column.required("timeStep");
  study.setup.timeStep = stepReader.positive();
  if (auto maxTime = column.optional("maxTime")) study.setup.maxTime = maxTime->positive();
  JsonReader counts = column.required("counts");
  counts.expectObject();
  const JsonReader fromReader = counts.required("from");
  study.from = fromReader.integer();
  if (study.from < 1) fromReader.fail("must be an integer >= 1");
  const JsonReader toReader = counts.required("to");
  study.to = toReader.integer();
  if (study.to < study.from) toReader.fail("must be >= counts.from (" + std::to_string(study.from) + ")");
  if (study.to > 1000) toReader.fail("must be <= 1000");
  counts.finish();
  column.finish();

  JsonReader target = root.required("calibration");
  target.expectObject();
  study.collisionalTime = target.required("collisionalTime").positive();
  study.restitution = target.required("restitution").inInterval(0.0, false, 1.0, false);
  target.finish();
  if (study.setup.timeStep > study.collisionalTime / 10)
    stepReader.fail("must be <= calibration.collisionalTime / 10 (" + formatNumber(study.collisionalTime / 10) + ")");

  std::set<std::string> names;
  const JsonReader list = root.required("laws");
  const std::vector<JsonReader> items = list.elements();
  if (items.empty()) list.fail("expected a non-empty array");
  for (const JsonReader& item : items) study.laws.push_back(parseLaw(item, names));
  return study;
}

}  // namespace fracviz
