#include "lcplan/artifact/artifact.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_format.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::artifact {
namespace {

absl::Status Fail(absl::StatusCode code, std::string_view name, std::string_view what) {
  return absl::Status(code, std::string(name) + ": " + std::string(what));
}

}  // namespace

uint32_t Crc32(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed large buffers in chunks.
  constexpr size_t kChunk = 1u << 30;
  for (size_t off = 0; off < bytes.size(); off += kChunk) {
    const size_t n = std::min(kChunk, bytes.size() - off);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + off), static_cast<uInt>(n));
  }
  return static_cast<uint32_t>(crc);
}

std::string EncodeArtifact(const google::protobuf::Message& payload) {
  lcplan::v1::ArtifactEnvelope envelope;
  envelope.set_magic(std::string(kMagic));
  envelope.set_format_version(kFormatVersion);
  envelope.set_payload_type(payload.GetDescriptor()->full_name());
  std::string* bytes = envelope.mutable_payload();
  payload.SerializeToString(bytes);
  envelope.set_payload_size(bytes->size());
  envelope.set_payload_crc32(Crc32(*bytes));
  return envelope.SerializeAsString();
}

absl::Status WriteArtifact(const std::string& path, const google::protobuf::Message& payload) {
  const std::string bytes = EncodeArtifact(payload);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Fail(absl::StatusCode::kInternal, path, "cannot open for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) return Fail(absl::StatusCode::kInternal, path, "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Fail(absl::StatusCode::kInternal, path, "rename failed: " + ec.message());
  return absl::OkStatus();
}

absl::Status DecodeArtifact(std::string_view bytes, std::string_view name,
                            google::protobuf::Message* payload) {
  using absl::StatusCode;
  if (bytes.empty()) return Fail(StatusCode::kDataLoss, name, "empty file");
  lcplan::v1::ArtifactEnvelope envelope;
  if (!envelope.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Fail(StatusCode::kDataLoss, name, "not an lcplan artifact or truncated (unparsable)");
  }
  if (envelope.magic() != kMagic) {
    return Fail(StatusCode::kDataLoss, name, "not an lcplan artifact (bad magic)");
  }
  if (envelope.format_version() != kFormatVersion) {
    return Fail(StatusCode::kFailedPrecondition, name,
                absl::StrFormat("format version %u, this build reads version %u",
                                envelope.format_version(), kFormatVersion));
  }
  const std::string& want = payload->GetDescriptor()->full_name();
  if (envelope.payload_type() != want) {
    return Fail(StatusCode::kFailedPrecondition, name,
                "holds a " + envelope.payload_type() + ", expected a " + want);
  }
  if (!envelope.has_payload_crc32()) {
    return Fail(StatusCode::kDataLoss, name, "truncated: no checksum");
  }
  if (envelope.payload().size() != envelope.payload_size()) {
    return Fail(StatusCode::kDataLoss, name,
                absl::StrFormat("truncated: payload has %u of %u bytes", envelope.payload().size(),
                                envelope.payload_size()));
  }
  const uint32_t crc = Crc32(envelope.payload());
  if (crc != envelope.payload_crc32()) {
    return Fail(StatusCode::kDataLoss, name,
                absl::StrFormat("bad checksum (stored %08x, computed %08x): corrupt or truncated",
                                envelope.payload_crc32(), crc));
  }
  if (!payload->ParseFromString(envelope.payload())) {
    return Fail(StatusCode::kDataLoss, name, "payload does not parse");
  }
  return absl::OkStatus();
}

absl::Status ReadArtifact(const std::string& path, google::protobuf::Message* payload,
                          std::uint64_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    return Fail(absl::StatusCode::kNotFound, path, "cannot open (no such file)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    return Fail(absl::StatusCode::kFailedPrecondition, path, "not a regular file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return Fail(absl::StatusCode::kPermissionDenied, path, "cannot read its size");
  if (size > max_bytes) {
    return Fail(absl::StatusCode::kFailedPrecondition, path,
                absl::StrFormat("%d bytes, larger than the %d bytes an artifact may have", size,
                                max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(absl::StatusCode::kPermissionDenied, path, "cannot open");
  // Exactly the size checked above: a file that grows meanwhile is read no further (it is then
  // truncated, and the envelope says so).
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  return DecodeArtifact(bytes, path, payload);
}

}  // namespace lcplan::artifact
