#include "core/plan/params.h"

#include <cstdlib>
#include <utility>

#include "absl/strings/numbers.h"

namespace lcplan::plan {

ParamSpec MakeParamSpec(std::string name, ParamSpec::Type type, double default_value,
                        std::string range, std::string description) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = type;
  p.default_value = default_value;
  p.range = std::move(range);
  p.description = std::move(description);
  if (type == ParamSpec::Type::kBool) return p;
  const std::size_t first = p.range.find(':');
  const std::size_t last = p.range.rfind(':');
  const bool parsed = first != std::string::npos &&
                      absl::SimpleAtod(p.range.substr(0, first), &p.lo) &&
                      absl::SimpleAtod(p.range.substr(last + 1), &p.hi);
  if (!parsed) std::abort();  // a typo in a declaration
  return p;
}

}  // namespace lcplan::plan
