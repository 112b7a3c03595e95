// What a name from a request or a file name may be, and how any untrusted text is logged.
//
// Names of maps, models and planners, and planner parameter keys, are refused unless they are
// made of kNameCharacters only: none of them can then carry a line break, a terminal escape or a
// quote into the server's log. Everything else that reaches the log from a request or a file
// name (free-text parameter values repeated in error messages, request ids, paths) goes through
// LogEscape.
//
// Thread-safety: pure functions.
#ifndef LCPLAN_SERVER_NAMES_H_
#define LCPLAN_SERVER_NAMES_H_

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "lcplan/v1/planner.pb.h"

namespace lcplan::server {

// The documented character set of names (README "Status codes"): ASCII letters, digits, '.',
// '_' and '-'.
inline constexpr std::string_view kNameCharacters = "A-Za-z0-9._-";

// True iff every byte of `name` is in kNameCharacters (the empty name too: it means "the
// default" or "not found", decided elsewhere).
bool IsValidName(std::string_view name);

// INVALID_ARGUMENT naming `field` and the first offending byte (as \xNN) when `name` is not a
// valid name; OK otherwise.
absl::Status CheckName(std::string_view name, std::string_view field);

// The request's map, model, planner and planner_params keys checked with CheckName (fields
// "map", "model", "planner", "planner_params key"). Call after the size bounds.
absl::Status CheckPlanRequestNames(const v1::PlanRequest& request);
absl::Status CheckPredictRequestNames(const v1::PredictRequest& request);

// `text` safe for one log line: bytes outside printable ASCII (0x20..0x7e), '\\' and '"' become
// \xNN, so the result has no line break, escape sequence or unbalanced quote.
std::string LogEscape(std::string_view text);

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_NAMES_H_
