#include "lcplan/jsonl/json_line.h"

#include <cstdio>

namespace lcplan::jsonl {

std::string JsonLine(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void PrintJsonLine(const Json& value) {
  const std::string line = JsonLine(value) + "\n";
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);
}

}  // namespace lcplan::jsonl
