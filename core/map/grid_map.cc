#include "lcplan/map/grid_map.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace lcplan::map {
namespace {

// Debian's absl has its own string_view: convert at the boundary.
absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

std::string_view Strip(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// Fields separated by runs of spaces/tabs.
std::vector<std::string_view> Fields(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// Splits text into lines ('\n'), dropping one trailing '\r' per line. A final newline does not
// start an extra line.
std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::string Stem(std::string_view source) {
  const size_t slash = source.find_last_of('/');
  if (slash != std::string_view::npos) source.remove_prefix(slash + 1);
  if (source.size() > 4 && source.substr(source.size() - 4) == ".map") source.remove_suffix(4);
  return std::string(source);
}

absl::Status LineError(std::string_view source, size_t line, std::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(Sv(source), ":", line, ": ", Sv(what)));
}

bool ParseInt(std::string_view s, int64_t* out) {
  s = Strip(s);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc() && ptr == end;
}

bool ParseDouble(std::string_view s, double* out) {
  s = Strip(s);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc() && ptr == end && std::isfinite(*out);
}

// Parses a "<key> <integer>" header line into a dimension in [1, kMaxMapDimensionCells].
absl::Status ParseDimension(std::string_view source, size_t line_no, std::string_view value,
                            std::string_view key, int* out) {
  int64_t v = 0;
  if (!ParseInt(value, &v)) {
    return LineError(
        source, line_no,
        absl::StrCat("bad header: '", Sv(key), "' needs an integer, got '", Sv(value), "'"));
  }
  if (v < 1 || v > kMaxMapDimensionCells) {
    return LineError(source, line_no,
                     absl::StrCat("bad header: ", Sv(key), " ", v, " is outside [1, ",
                                  kMaxMapDimensionCells, "]"));
  }
  *out = static_cast<int>(v);
  return absl::OkStatus();
}

// 1 blocked, 0 free, -1 illegal.
int CellValue(char c) {
  switch (c) {
    case '.':
    case 'G':
    case 'S':
      return 0;
    case '@':
    case 'O':
    case 'T':
    case 'W':
      return 1;
    default:
      return -1;
  }
}

std::string Printable(char c) {
  if (c >= 32 && c < 127) return absl::StrCat("'", std::string(1, c), "'");
  return absl::StrCat("byte 0x", absl::Hex(static_cast<unsigned char>(c)));
}

}  // namespace

absl::StatusOr<GridMap> GridMap::Create(std::string name, int width_cells, int height_cells,
                                        double resolution_m, std::vector<uint8_t> blocked,
                                        MapOrigin origin) {
  if (width_cells < 1 || height_cells < 1 || width_cells > kMaxMapDimensionCells ||
      height_cells > kMaxMapDimensionCells) {
    return absl::InvalidArgumentError(absl::StrCat("map ", name, ": size ", width_cells, "x",
                                                   height_cells, " is outside [1, ",
                                                   kMaxMapDimensionCells, "]"));
  }
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("map ", name, ": resolution_m must be positive, got ", resolution_m));
  }
  if (resolution_m < kMinResolutionM) {
    return absl::InvalidArgumentError(absl::StrCat("map ", name, ": resolution_m ", resolution_m,
                                                   " is below ", kMinResolutionM, " m"));
  }
  const GridFrame frame(width_cells, height_cells, resolution_m, origin);
  const auto beyond = [](double v) { return !(std::abs(v) <= kMaxAbsCoordinateM); };
  if (beyond(frame.min_x_m()) || beyond(frame.min_y_m()) || beyond(frame.max_x_m()) ||
      beyond(frame.max_y_m())) {
    return absl::InvalidArgumentError(
        absl::StrCat("map ", name, ": origin (", origin.x_m, ", ", origin.y_m,
                     ") m: the map must be finite and lie within +-", kMaxAbsCoordinateM,
                     " m of (0, 0) (positions are stored as float)"));
  }
  const size_t cells = static_cast<size_t>(width_cells) * height_cells;
  if (blocked.size() != cells) {
    return absl::InvalidArgumentError(
        absl::StrCat("map ", name, ": occupancy has ", blocked.size(), " cells, expected ", cells));
  }
  GridMap map;
  map.name_ = std::move(name);
  map.frame_ = frame;
  map.blocked_ = std::move(blocked);
  for (uint8_t& b : map.blocked_) {
    b = b != 0;
    map.free_cells_ += b == 0;
  }
  return map;
}

absl::StatusOr<GridMap> ParseMovingAiMap(std::string_view text, std::string_view source_name,
                                         double resolution_m) {
  const std::vector<std::string_view> lines = SplitLines(text);
  int width = 0, height = 0;
  bool have_type = false;
  size_t i = 0;
  // Header: "type", "height", "width" (any order), then "map".
  for (;; ++i) {
    if (i >= lines.size()) {
      return LineError(source_name, i + 1, "bad header: missing 'map' line");
    }
    std::string_view line = Strip(lines[i]);
    const size_t space = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, space);
    const std::string_view value =
        space == std::string_view::npos ? std::string_view() : line.substr(space + 1);
    if (key == "map" && value.empty()) {
      if (!have_type || width == 0 || height == 0) {
        return LineError(source_name, i + 1,
                         "bad header: 'type', 'height' and 'width' must come before 'map'");
      }
      ++i;
      break;
    }
    if (key == "type") {
      have_type = true;
    } else if (key == "height") {
      if (absl::Status s = ParseDimension(source_name, i + 1, value, key, &height); !s.ok()) {
        return s;
      }
    } else if (key == "width") {
      if (absl::Status s = ParseDimension(source_name, i + 1, value, key, &width); !s.ok()) {
        return s;
      }
    } else {
      return LineError(source_name, i + 1,
                       absl::StrCat("bad header: unexpected line '", Sv(line.substr(0, 40)), "'"));
    }
  }
  // Count rows before allocating, so a header claiming a huge map costs nothing.
  if (lines.size() - i < static_cast<size_t>(height)) {
    return LineError(source_name, lines.size() + 1,
                     absl::StrCat("too few rows: expected ", height, ", got ", lines.size() - i));
  }
  const size_t cells = static_cast<size_t>(width) * height;
  std::vector<uint8_t> blocked(cells);
  for (int r = 0; r < height; ++r, ++i) {
    if (i >= lines.size()) {
      return LineError(source_name, i + 1,
                       absl::StrCat("too few rows: expected ", height, ", got ", r));
    }
    const std::string_view row = lines[i];
    if (row.size() != static_cast<size_t>(width)) {
      return LineError(source_name, i + 1,
                       absl::StrCat("wrong row length: expected ", width, ", got ", row.size()));
    }
    // File row r (from the top) is map row height - 1 - r.
    uint8_t* out = &blocked[static_cast<size_t>(height - 1 - r) * width];
    for (int c = 0; c < width; ++c) {
      const int v = CellValue(row[c]);
      if (v < 0) {
        return LineError(
            source_name, i + 1,
            absl::StrCat("illegal character ", Printable(row[c]), " at column ", c + 1));
      }
      out[c] = static_cast<uint8_t>(v);
    }
  }
  for (; i < lines.size(); ++i) {
    if (!Strip(lines[i]).empty()) {
      return LineError(source_name, i + 1, absl::StrCat("too many rows: expected ", height));
    }
  }
  absl::StatusOr<GridMap> map =
      GridMap::Create(Stem(source_name), width, height, resolution_m, std::move(blocked));
  if (!map.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(Sv(source_name), ": ", map.status().message()));
  }
  return map;
}

absl::StatusOr<std::string> ReadFileToString(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return absl::InternalError(absl::StrCat(path, ": read error"));
  return std::move(ss).str();
}

absl::StatusOr<GridMap> LoadMovingAiMap(const std::string& path, double resolution_m) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseMovingAiMap(*text, path, resolution_m);
}

absl::StatusOr<std::vector<ScenarioEntry>> ParseScenarios(std::string_view text,
                                                          std::string_view source_name,
                                                          double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat(Sv(source_name), ": resolution_m must be positive, got ", resolution_m));
  }
  const std::vector<std::string_view> lines = SplitLines(text);
  std::vector<ScenarioEntry> out;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = Strip(lines[i]);
    if (line.empty()) continue;
    if (i == 0 && line.substr(0, 7) == "version") continue;
    const std::vector<std::string_view> f = Fields(line);
    if (f.size() != 9) {
      return LineError(source_name, i + 1, absl::StrCat("expected 9 fields, got ", f.size()));
    }
    int64_t v[7];
    const int index_of[7] = {0, 2, 3, 4, 5, 6, 7};
    for (int k = 0; k < 7; ++k) {
      if (!ParseInt(f[index_of[k]], &v[k])) {
        return LineError(source_name, i + 1,
                         absl::StrCat("field ", index_of[k] + 1, " is not an integer: '",
                                      Sv(f[index_of[k]]), "'"));
      }
    }
    ScenarioEntry e;
    double optimal = 0.0;
    if (!ParseDouble(f[8], &optimal) || optimal < 0) {
      return LineError(source_name, i + 1, absl::StrCat("bad optimal length '", Sv(f[8]), "'"));
    }
    const int64_t w = v[1], h = v[2];
    if (w < 1 || h < 1 || w > kMaxMapDimensionCells || h > kMaxMapDimensionCells) {
      return LineError(source_name, i + 1, absl::StrCat("bad map size ", w, "x", h));
    }
    for (int k = 3; k < 7; ++k) {
      const int64_t limit = (k % 2 == 1) ? w : h;
      if (v[k] < 0 || v[k] >= limit) {
        return LineError(source_name, i + 1,
                         absl::StrCat("coordinate ", v[k], " outside the ", w, "x", h, " map"));
      }
    }
    e.bucket = static_cast<int>(v[0]);
    e.map_file = std::string(f[1]);
    e.map_width_cells = static_cast<int>(w);
    e.map_height_cells = static_cast<int>(h);
    e.start_col = static_cast<int>(v[3]);
    e.start_row = static_cast<int>(h - 1 - v[4]);
    e.goal_col = static_cast<int>(v[5]);
    e.goal_row = static_cast<int>(h - 1 - v[6]);
    e.start_x_m = (e.start_col + 0.5) * resolution_m;
    e.start_y_m = (e.start_row + 0.5) * resolution_m;
    e.goal_x_m = (e.goal_col + 0.5) * resolution_m;
    e.goal_y_m = (e.goal_row + 0.5) * resolution_m;
    e.optimal_length_m = optimal * resolution_m;
    out.push_back(std::move(e));
  }
  return out;
}

absl::StatusOr<std::vector<ScenarioEntry>> LoadScenarios(const std::string& path,
                                                         double resolution_m) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseScenarios(*text, path, resolution_m);
}

}  // namespace lcplan::map
