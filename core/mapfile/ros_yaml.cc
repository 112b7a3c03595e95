// The ROS map_server YAML (map_file.h) over yaml-cpp.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lcplan/mapfile/map_file.h"

namespace lcplan::mapfile {
namespace {

absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// Reads one key of the map with "<source>:<line>: <key>: <what>" errors.
class Keys {
 public:
  Keys(const YAML::Node& root, std::string_view source) : root_(root), source_(source) {}

  absl::Status Missing(const char* key) const {
    return absl::InvalidArgumentError(absl::StrCat(Sv(source_), ": missing key '", key,
                                                   "' (a ROS map_server map needs image, "
                                                   "resolution, origin, negate, "
                                                   "occupied_thresh, free_thresh)"));
  }
  absl::Status Bad(const YAML::Node& node, const char* key, std::string_view what) const {
    return absl::InvalidArgumentError(
        absl::StrCat(Sv(source_), ":", node.Mark().line + 1, ": ", key, ": ", Sv(what)));
  }
  std::optional<YAML::Node> Find(const char* key) const {
    const YAML::Node node = root_[key];
    if (!node.IsDefined() || node.IsNull()) return std::nullopt;
    return node;
  }
  // A finite number.
  absl::StatusOr<double> Number(const YAML::Node& node, const char* key) const {
    double v = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v)) {
      return Bad(node, key, absl::StrCat("not a number: '", Text(node), "'"));
    }
    if (!std::isfinite(v)) return Bad(node, key, absl::StrCat("not finite: '", Text(node), "'"));
    return v;
  }
  absl::StatusOr<double> Number(const char* key) const {
    const std::optional<YAML::Node> node = Find(key);
    if (!node) return Missing(key);
    return Number(*node, key);
  }
  absl::StatusOr<double> Threshold(const char* key) const {
    absl::StatusOr<double> v = Number(key);
    if (!v.ok()) return v;
    if (*v < 0.0 || *v > 1.0) return Bad(*Find(key), key, absl::StrCat(*v, " is outside [0, 1]"));
    return v;
  }
  static std::string Text(const YAML::Node& node) {
    if (!node.IsScalar()) return node.IsSequence() ? "a sequence" : "a mapping";
    return node.Scalar().substr(0, 40);
  }

 private:
  const YAML::Node& root_;
  std::string_view source_;
};

absl::StatusOr<bool> Negate(const Keys& keys) {
  const std::optional<YAML::Node> node = keys.Find("negate");
  if (!node) return keys.Missing("negate");
  int i = 0;
  bool b = false;
  if (node->IsScalar() && YAML::convert<int>::decode(*node, i) && (i == 0 || i == 1)) {
    return i == 1;
  }
  if (node->IsScalar() && YAML::convert<bool>::decode(*node, b)) return b;
  return keys.Bad(*node, "negate",
                  absl::StrCat("expected 0, 1, false or true, got '", Keys::Text(*node), "'"));
}

absl::Status Origin(const Keys& keys, RosMapYaml* out) {
  const std::optional<YAML::Node> node = keys.Find("origin");
  if (!node) return keys.Missing("origin");
  if (!node->IsSequence() || node->size() != 3) {
    return keys.Bad(*node, "origin", "expected [x, y, yaw] (three numbers)");
  }
  double v[3];
  for (size_t i = 0; i < 3; ++i) {
    absl::StatusOr<double> n = keys.Number((*node)[i], "origin");
    if (!n.ok()) return n.status();
    v[i] = *n;
  }
  if (v[2] != 0.0) {
    return keys.Bad(*node, "origin",
                    absl::StrCat("yaw ", v[2], " rad is not 0: rotated maps are not supported"));
  }
  out->origin = map::MapOrigin{v[0], v[1]};
  return absl::OkStatus();
}

absl::StatusOr<OccupancyMode> Mode(const Keys& keys) {
  const std::optional<YAML::Node> node = keys.Find("mode");
  if (!node) return OccupancyMode::kTrinary;
  const std::string mode = node->IsScalar() ? node->Scalar() : "";
  if (mode == "trinary") return OccupancyMode::kTrinary;
  if (mode == "scale") return OccupancyMode::kScale;
  if (mode == "raw") return OccupancyMode::kRaw;
  return keys.Bad(*node, "mode",
                  absl::StrCat("expected trinary, scale or raw, got '", Keys::Text(*node), "'"));
}

absl::StatusOr<RosMapYaml> FromRoot(const YAML::Node& root, std::string_view source) {
  const Keys keys(root, source);
  RosMapYaml out;
  const std::optional<YAML::Node> image = keys.Find("image");
  if (!image) return keys.Missing("image");
  if (!image->IsScalar() || image->Scalar().empty()) {
    return keys.Bad(*image, "image", "expected a file name");
  }
  out.image = image->Scalar();
  absl::StatusOr<double> resolution = keys.Number("resolution");
  if (!resolution.ok()) return resolution.status();
  if (!(*resolution > 0.0)) {
    return keys.Bad(*keys.Find("resolution"), "resolution",
                    absl::StrCat(*resolution, " is not > 0"));
  }
  out.resolution_m = *resolution;
  if (absl::Status s = Origin(keys, &out); !s.ok()) return s;
  absl::StatusOr<bool> negate = Negate(keys);
  if (!negate.ok()) return negate.status();
  out.rule.negate = *negate;
  absl::StatusOr<double> occupied = keys.Threshold("occupied_thresh");
  if (!occupied.ok()) return occupied.status();
  absl::StatusOr<double> free = keys.Threshold("free_thresh");
  if (!free.ok()) return free.status();
  if (!(*free < *occupied)) {
    return keys.Bad(*keys.Find("free_thresh"), "free_thresh",
                    absl::StrCat(*free, " is not below occupied_thresh ", *occupied));
  }
  out.rule.occupied_thresh = *occupied;
  out.rule.free_thresh = *free;
  absl::StatusOr<OccupancyMode> mode = Mode(keys);
  if (!mode.ok()) return mode.status();
  out.rule.mode = *mode;
  return out;
}

}  // namespace

absl::StatusOr<RosMapYaml> ParseRosMapYaml(std::string_view text, std::string_view source) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    if (!root.IsMap()) {
      return absl::InvalidArgumentError(
          absl::StrCat(Sv(source), ": not a YAML mapping of map_server keys"));
    }
    return FromRoot(root, source);
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.is_null() ? "" : absl::StrCat(":", e.mark.line + 1);
    return absl::InvalidArgumentError(absl::StrCat(Sv(source), line, ": YAML: ", e.msg));
  }
}

}  // namespace lcplan::mapfile
