#include "engine/laws/LawRegistry.hpp"

#include "engine/laws/HertzLaw.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/core/NumberText.hpp"

#include <stdexcept>

namespace fracviz {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

LawParameter parameter(std::string name, LawParameter::Kind kind, std::string unit, std::string meaning) {
  LawParameter p;
  p.name = std::move(name);
  p.kind = kind;
  p.unit = std::move(unit);
  p.meaning = std::move(meaning);
  return p;
}
LawParameter number(std::string name, std::string unit, std::string meaning, double low = -inf, bool lowClosed = false,
                    double high = inf, bool highClosed = false) {
  LawParameter p = parameter(std::move(name), LawParameter::Kind::Number, std::move(unit), std::move(meaning));
  p.low = low;
  p.lowClosed = lowClosed;
  p.high = high;
  p.highClosed = highClosed;
  return p;
}
LawParameter positive(std::string name, std::string unit, std::string meaning) {
  return number(std::move(name), std::move(unit), std::move(meaning), 0, false);
}
LawParameter nonNegative(std::string name, std::string unit, std::string meaning) {
  return number(std::move(name), std::move(unit), std::move(meaning), 0, true);
}
LawParameter optionalFlag(std::string name, std::string meaning) {
  LawParameter p = parameter(std::move(name), LawParameter::Kind::Flag, "", std::move(meaning));
  p.required = false;
  p.fallback = 0;
  return p;
}
LawParameter optionalChoice(std::string name, std::vector<std::string> choices, std::optional<double> fallback,
                            std::string meaning) {
  LawParameter p = parameter(std::move(name), LawParameter::Kind::Choice, "", std::move(meaning));
  p.choices = std::move(choices);
  p.required = false;
  p.fallback = fallback;
  return p;
}

std::vector<LawSpec> makeRegistry() {
  std::vector<LawSpec> laws;
  laws.push_back(LawSpec{
      "linear", "R = k zeta + c zeta' (Cundall-Strack)",
      {positive("k", "kg/s^2", "stiffness"), nonNegative("c", "kg/s", "damping"),
       optionalFlag("allowTension",
                    "R may turn attractive; the collision ends when the overlap closes (Table 1 linear1)")},
      nullptr,
      [](const LawValues& v, const LawContext&) -> std::shared_ptr<const NormalLaw> {
        return std::make_shared<LinearLaw>(v["k"], v["c"], v.flag("allowTension"));
      },
      fitLinearForceEnd});  // linear2: the scenes' linear law ends at zero force
  laws.push_back(LawSpec{
      "kuwabara-kono", "R = k zeta^(3/2) + c zeta^(1/2) zeta'",
      {positive("k", "kg/(s^2 m^0.5)", "stiffness"), nonNegative("c", "kg/(s m^0.5)", "damping")},
      nullptr,
      [](const LawValues& v, const LawContext&) -> std::shared_ptr<const NormalLaw> {
        return std::make_shared<KuwabaraKonoLaw>(v["k"], v["c"]);
      },
      fitKuwabaraKono});
  {
    const LawParameter k2 = number("k2", "kg/s^2", "unloading and reloading stiffness, >= k1");
    laws.push_back(LawSpec{
        "walton-braun", "R = k1 zeta loading; k2 (zeta - zeta0) unloading (hysteretic)",
        {positive("k1", "kg/s^2", "loading stiffness"), k2},
        [](const LawValues& v) -> std::optional<LawRuleBroken> {
          if (!(v["k2"] >= v["k1"])) return LawRuleBroken{"k2", "must be >= k1 (" + formatNumber(v["k1"]) + ")"};
          return std::nullopt;
        },
        [](const LawValues& v, const LawContext&) -> std::shared_ptr<const NormalLaw> {
          return std::make_shared<WaltonBraunLaw>(v["k1"], v["k2"]);
        },
        [](const CalibrationTarget& t, const HeadOnTrial&) { return fitWaltonBraun(t); }});
  }
  {
    const LawParameter degree = number("a", "1", "conversion degree: 0 elastic, 1 viscous", -2.0, false, 2.0, false);
    laws.push_back(LawSpec{
        "fractional", "R = c^a k^(1-a) D^a zeta (eq31); K = c^a k^(1-a) in kg/(s^(2-a))",
        {positive("k", "kg/s^2", "stiffness"), positive("c", "kg/s", "damping"), degree,
         optionalChoice("scheme", {"l1", "paper"}, 0, "the discrete operator (docs/numerics.md)"),
         optionalChoice("memory", {"exact", "fast"}, std::nullopt,
                        "the exact sums, or the fast memory (default: fast where its bound holds)")},
        [](const LawValues& v) -> std::optional<LawRuleBroken> {
          const double a = v["a"];
          if (v.given("memory") && v["memory"] == 1 && !FractionalLaw::fastMemoryAllowed(a))
            return LawRuleBroken{
                "memory", "must be exact for a = " + formatNumber(a) +
                              (a <= -1.0 ? " (the fast memory needs a in (-1, 2))"
                                         : " (the fast memory takes kernel exponents from 1e-7 on, so a may not lie "
                                           "within 1e-7 above -1, 0 or 1: docs/numerics.md, \"Fast memory\")")};
          return std::nullopt;
        },
        [](const LawValues& v, const LawContext& context) -> std::shared_ptr<const NormalLaw> {
          const FractionalScheme scheme = v["scheme"] == 0 ? FractionalScheme::L1 : FractionalScheme::Paper;
          const FractionalMemoryChoice memory = !v.given("memory") ? FractionalMemoryChoice::FastWhereAvailable
                                                : v["memory"] == 0 ? FractionalMemoryChoice::Exact
                                                                   : FractionalMemoryChoice::Fast;
          return std::make_shared<FractionalLaw>(v["k"], v["c"], v["a"], scheme, memory, context.duration);
        },
        [](const CalibrationTarget& t, const HeadOnTrial& trial) {  // k: linear2's, as the paper's Table 1
          return fitFractional(t, trial, fitLinearForceEnd(t, trial).coefficient("k"));
        }});
  }
  laws.push_back(LawSpec{
      "hertz", "R = k zeta^(3/2) + c zeta^(1/4) zeta' (Hertz, Tsuji's viscoelastic damping)",
      {positive("k", "kg/(s^2 m^0.5)", "stiffness"), nonNegative("c", "kg/(s m^0.25)", "damping")},
      nullptr,
      [](const LawValues& v, const LawContext&) -> std::shared_ptr<const NormalLaw> {
        return std::make_shared<HertzLaw>(v["k"], v["c"]);
      },
      fitHertz});
  return laws;
}

}  // namespace

double LawValues::operator[](std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("the law has no value for " + std::string(name));
  return it->second;
}

const std::vector<LawSpec>& lawRegistry() {
  static const std::vector<LawSpec> laws = makeRegistry();
  return laws;
}

const LawSpec* findLaw(std::string_view type) {
  for (const LawSpec& law : lawRegistry())
    if (law.type == type) return &law;
  return nullptr;
}

std::string lawTypeList() {
  std::string list;
  for (const LawSpec& law : lawRegistry()) list += (list.empty() ? "" : ", ") + law.type;
  return list;
}

}  // namespace fracviz
