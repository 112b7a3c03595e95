// PGM (P5, P2) and PNG (libpng's simplified API) decoding into RasterImage.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lcplan/mapfile/map_file.h"

namespace lcplan::mapfile {
namespace {

absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

absl::Status Bad(std::string_view source, std::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(Sv(source), ": ", Sv(what)));
}

absl::Status CheckSize(std::string_view source, int64_t width, int64_t height, int64_t max_pixels) {
  if (width < 1 || height < 1 || width > map::kMaxMapDimensionCells ||
      height > map::kMaxMapDimensionCells) {
    return Bad(source, absl::StrCat("image size ", width, "x", height, " is outside [1, ",
                                    map::kMaxMapDimensionCells, "]"));
  }
  if (width * height > max_pixels) {
    return Bad(source, absl::StrCat("image size ", width, "x", height, " is more than ", max_pixels,
                                    " pixels"));
  }
  return absl::OkStatus();
}

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Reads PGM tokens (whitespace separated, '#' to the end of the line is a comment), counting lines.
class PgmTokens {
 public:
  explicit PgmTokens(std::string_view bytes) : bytes_(bytes) {}
  size_t line() const { return line_; }
  size_t pos() const { return pos_; }
  // The next decimal number; false at the end, or for anything else (*what says which).
  bool Number(int64_t* out, std::string* what) {
    SkipSpaceAndComments();
    if (pos_ >= bytes_.size()) {
      *what = "missing (end of file)";
      return false;
    }
    int64_t v = 0;
    size_t digits = 0;
    while (pos_ < bytes_.size() && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      if (v > 1'000'000'000) {
        *what = "too large";
        return false;
      }
      v = v * 10 + (bytes_[pos_] - '0');
      ++pos_;
      ++digits;
    }
    if (digits == 0 || (pos_ < bytes_.size() && !IsSpace(bytes_[pos_]) && bytes_[pos_] != '#')) {
      *what = "not a number";
      return false;
    }
    *out = v;
    return true;
  }
  // After the header's last number: exactly one whitespace character precedes binary data.
  bool SkipOneSpace() {
    if (pos_ >= bytes_.size() || !IsSpace(bytes_[pos_])) return false;
    ++pos_;
    return true;
  }
  void SkipSpaceAndComments() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else if (IsSpace(c)) {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
  }
  bool AtEnd() {
    SkipSpaceAndComments();
    return pos_ >= bytes_.size();
  }

 private:
  std::string_view bytes_;
  size_t pos_ = 2;  // after the magic
  size_t line_ = 1;
};

uint16_t ScaleTo255(int64_t value, int64_t maxval) {
  return static_cast<uint16_t>((value * 255 * 2 + maxval) / (2 * maxval));  // round half up
}

}  // namespace

absl::StatusOr<RasterImage> DecodePgm(std::string_view bytes, std::string_view source,
                                      int64_t max_pixels) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    return Bad(source, "not a PGM image: the magic number is not P5 or P2");
  }
  const bool binary = bytes[1] == '5';
  PgmTokens tokens(bytes);
  int64_t header[3] = {0, 0, 0};
  const char* names[3] = {"width", "height", "maxval"};
  for (int k = 0; k < 3; ++k) {
    std::string what;
    if (!tokens.Number(&header[k], &what)) {
      return Bad(source,
                 absl::StrCat("line ", tokens.line(), ": PGM header: ", names[k], " ", what));
    }
  }
  if (absl::Status s = CheckSize(source, header[0], header[1], max_pixels); !s.ok()) return s;
  const int64_t maxval = header[2];
  if (maxval < 1 || maxval > 255) {
    return Bad(source, absl::StrCat("line ", tokens.line(), ": PGM header: maxval ", maxval,
                                    " is outside 1..255 (16-bit PGM is not supported)"));
  }
  RasterImage image;
  image.width = static_cast<int>(header[0]);
  image.height = static_cast<int>(header[1]);
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  if (binary) {
    if (!tokens.SkipOneSpace()) {
      return Bad(source, "PGM header: no whitespace between maxval and the pixels");
    }
    const size_t available = bytes.size() - tokens.pos();
    if (available < pixels) {
      return Bad(source, absl::StrCat("truncated pixels: expected ", pixels, " bytes (",
                                      image.width, "x", image.height, "), got ", available));
    }
    image.color_sum.resize(pixels);
    for (size_t i = 0; i < pixels; ++i) {
      const int64_t v = static_cast<unsigned char>(bytes[tokens.pos() + i]);
      if (v > maxval) {
        return Bad(source, absl::StrCat("pixel ", i, " has value ", v, " above maxval ", maxval));
      }
      image.color_sum[i] = ScaleTo255(v, maxval);
    }
    return image;
  }
  image.color_sum.reserve(std::min<size_t>(pixels, bytes.size()));
  for (size_t i = 0; i < pixels; ++i) {
    int64_t v = 0;
    std::string what;
    if (!tokens.Number(&v, &what)) {
      return Bad(source, absl::StrCat("line ", tokens.line(), ": pixel ", i, " of ", pixels, ": ",
                                      what == "missing (end of file)" ? "truncated pixels" : what));
    }
    if (v > maxval) {
      return Bad(source, absl::StrCat("line ", tokens.line(), ": pixel ", i, " has value ", v,
                                      " above maxval ", maxval));
    }
    image.color_sum.push_back(ScaleTo255(v, maxval));
  }
  if (!tokens.AtEnd()) {
    return Bad(source, absl::StrCat("line ", tokens.line(), ": more pixels than ", image.width, "x",
                                    image.height));
  }
  return image;
}

absl::StatusOr<RasterImage> DecodePng(std::string_view bytes, std::string_view source,
                                      int64_t max_pixels) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    const std::string message = png.message;
    png_image_free(&png);
    return Bad(source, absl::StrCat("not a readable PNG image: ", message));
  }
  if (absl::Status s = CheckSize(source, png.width, png.height, max_pixels); !s.ok()) {
    png_image_free(&png);
    return s;
  }
  // Keep the alpha channel (so that colours are not composited onto a background), ignore it.
  const bool color = (png.format & PNG_FORMAT_FLAG_COLOR) != 0;
  png.format = color ? PNG_FORMAT_RGBA : PNG_FORMAT_GA;
  const int channels = color ? 4 : 2;
  std::vector<png_byte> buffer(static_cast<size_t>(png.width) * png.height * channels);
  if (!png_image_finish_read(&png, nullptr, buffer.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    return Bad(source, absl::StrCat("PNG pixels: ", message));
  }
  RasterImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.color_channels = color ? 3 : 1;
  png_image_free(&png);
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  image.color_sum.resize(pixels);
  for (size_t i = 0; i < pixels; ++i) {
    const png_byte* p = &buffer[i * channels];
    image.color_sum[i] = color ? static_cast<uint16_t>(p[0] + p[1] + p[2]) : p[0];
  }
  return image;
}

absl::StatusOr<RasterImage> DecodeImage(std::string_view bytes, std::string_view source,
                                        int64_t max_pixels) {
  static constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngSignature, 8) == 0) {
    return DecodePng(bytes, source, max_pixels);
  }
  return DecodePgm(bytes, source, max_pixels);
}

}  // namespace lcplan::mapfile
