#include "server/names.h"

#include "absl/strings/str_format.h"

namespace lcplan::server {
namespace {

bool IsNameByte(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

}  // namespace

bool IsValidName(std::string_view name) {
  for (const char c : name) {
    if (!IsNameByte(c)) return false;
  }
  return true;
}

absl::Status CheckName(std::string_view name, std::string_view field) {
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (IsNameByte(name[i])) continue;
    return absl::InvalidArgumentError(
        absl::StrFormat("%s contains byte \\x%02x at offset %d; names are made of %s only", field,
                        static_cast<unsigned char>(name[i]), i, kNameCharacters));
  }
  return absl::OkStatus();
}

absl::Status CheckPlanRequestNames(const v1::PlanRequest& request) {
  if (absl::Status s = CheckName(request.map(), "map"); !s.ok()) return s;
  if (absl::Status s = CheckName(request.model(), "model"); !s.ok()) return s;
  if (absl::Status s = CheckName(request.planner(), "planner"); !s.ok()) return s;
  for (const auto& [key, value] : request.planner_params()) {
    if (absl::Status s = CheckName(key, "planner_params key"); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::Status CheckPredictRequestNames(const v1::PredictRequest& request) {
  return CheckName(request.model(), "model");
}

std::string LogEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7e || c == '\\' || c == '"') {
      absl::StrAppendFormat(&out, "\\x%02x", u);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace lcplan::server
