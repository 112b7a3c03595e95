// The one JSON-line printer of every --json output (client, tools, bench programs): a value built
// with nlohmann::json (strings escaped by construction) as one compact line. Objects keep their
// fields in insertion order (nlohmann::ordered_json), which is the documented order. Numbers:
// integers exactly, doubles in their shortest form that reads back exactly; NaN and infinities
// print as null. Invalid UTF-8 in a string (e.g. a file name) prints as U+FFFD rather than failing.
//
// Thread-safety: JsonLine is a pure function; PrintJsonLine writes one line with one stdio call,
// so lines from several threads do not interleave.
#ifndef LCPLAN_JSONL_JSON_LINE_H_
#define LCPLAN_JSONL_JSON_LINE_H_

#include <string>

#include "nlohmann/json.hpp"

namespace lcplan::jsonl {

using Json = nlohmann::ordered_json;

// `value` as one compact line, without a trailing newline.
std::string JsonLine(const Json& value);

// JsonLine(value) and a newline on stdout, flushed (scripts read the lines as they come).
void PrintJsonLine(const Json& value);

}  // namespace lcplan::jsonl

#endif  // LCPLAN_JSONL_JSON_LINE_H_
