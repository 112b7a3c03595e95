// Planner parameters declared once: a ParamField is one tunable of a planner's options struct,
// with its name, type, OMPL range string and description, and the field it sets. The registry
// (planners.h) lists the fields of each planner, parses a query's values against them and sets
// them into the planner's options through them; Dirt (dirt.h) declares its own to OMPL from the
// same fields. A value is read only through its field: no parameter is named twice, so none can
// be misspelt.
//
// Thread-safety: fields are immutable values; set/get touch only the options passed in.
#ifndef LCPLAN_CORE_PLAN_PARAMS_H_
#define LCPLAN_CORE_PLAN_PARAMS_H_

#include <functional>
#include <string>
#include <type_traits>
#include <utility>

namespace lcplan::plan {

// One declared planner parameter, as OMPL's declareParam takes it (and ListPlanners() shows it).
struct ParamSpec {
  enum class Type { kBool, kInt, kDouble };
  std::string name;
  Type type = Type::kDouble;
  double default_value = 0.0;  // bool: 0 or 1
  // OMPL range string: "0,1" for bool, "lo:hi" or "lo:step:hi" otherwise; values outside
  // [lo, hi] are refused.
  std::string range;
  std::string description;
  // [lo, hi] of `range` (bool: [0, 1]).
  double lo = 0.0;
  double hi = 1.0;
};

// The spec of a parameter; lo and hi parsed from `range` (bool: "0,1"). Aborts on a range string
// it cannot parse (a typo in a declaration, found by the first use of the registry).
ParamSpec MakeParamSpec(std::string name, ParamSpec::Type type, double default_value,
                        std::string range, std::string description);

// A parameter of `Options`: its spec (default_value: what the declaring table's defaults hold,
// see PlannerEntry) and how its value, as a double (bool 0 / 1, int whole), goes into and comes
// out of an Options.
template <typename Options>
struct ParamField {
  ParamSpec spec;
  std::function<void(Options&, double)> set;
  std::function<double(const Options&)> get;
};

// The ParamSpec::Type of a field of C++ type T (bool, int or double).
template <typename T>
constexpr ParamSpec::Type ParamTypeOf() {
  static_assert(std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, double>,
                "a parameter is a bool, an int or a double");
  if constexpr (std::is_same_v<T, bool>) return ParamSpec::Type::kBool;
  if constexpr (std::is_same_v<T, int>) return ParamSpec::Type::kInt;
  return ParamSpec::Type::kDouble;
}

// The member `field` of Options as a parameter: its type is the member's, its default
// Options{}'s.
template <typename Options, typename T>
ParamField<Options> Field(std::string name, T Options::*field, std::string range,
                          std::string description) {
  ParamField<Options> f;
  f.spec = MakeParamSpec(std::move(name), ParamTypeOf<T>(), static_cast<double>(Options{}.*field),
                         std::move(range), std::move(description));
  f.set = [field](Options& o, double v) {
    if constexpr (std::is_same_v<T, bool>) {
      o.*field = v != 0.0;
    } else {
      o.*field = static_cast<T>(v);
    }
  };
  f.get = [field](const Options& o) { return static_cast<double>(o.*field); };
  return f;
}

// A parameter of the part `part` of Outer (Outer::*part is an Inner) as a parameter of Outer.
template <typename Outer, typename Inner>
ParamField<Outer> Within(Inner Outer::*part, const ParamField<Inner>& inner) {
  ParamField<Outer> f;
  f.spec = inner.spec;
  f.set = [part, set = inner.set](Outer& o, double v) { set(o.*part, v); };
  f.get = [part, get = inner.get](const Outer& o) { return get(o.*part); };
  return f;
}

}  // namespace lcplan::plan

#endif  // LCPLAN_CORE_PLAN_PARAMS_H_
