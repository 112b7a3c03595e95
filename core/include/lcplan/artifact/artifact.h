// Reading and writing lcplan's on-disk artifacts (controller models, map bundles).
//
// A file holds one lcplan.v1.ArtifactEnvelope (proto/lcplan/v1/artifacts.proto) wrapping the
// payload message with a magic string, the format version, the payload's type name and size, and
// its CRC-32. ReadArtifact checks all of them before it parses the payload, so a wrong, corrupt or
// truncated file is a clear error that names the file, never a crash.
//
// Thread-safety: the functions keep no state; concurrent calls on different files are safe.
#ifndef LCPLAN_ARTIFACT_ARTIFACT_H_
#define LCPLAN_ARTIFACT_ARTIFACT_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace google::protobuf {
class Message;
}

namespace lcplan::artifact {

// The envelope/payload schema version this build reads and writes.
inline constexpr uint32_t kFormatVersion = 1;
inline constexpr std::string_view kMagic = "lcplan-artifact";

// Serialises `payload` into an envelope and writes it to `path` (through a temporary file and a
// rename, so readers never see a half-written file). Errors: kInternal (I/O), naming the path.
absl::Status WriteArtifact(const std::string& path, const google::protobuf::Message& payload);

// Same, into a byte string (for tests and fuzzers).
std::string EncodeArtifact(const google::protobuf::Message& payload);

// The largest file ReadArtifact reads by default, bytes (1 GiB; Protobuf parses at most 2 GiB).
inline constexpr std::uint64_t kMaxArtifactBytes = std::uint64_t{1} << 30;

// Reads `path` into `*payload`, whose type must match the stored payload type. Only a regular
// file (after symbolic links) of at most max_bytes is read; its size is checked before any byte
// is, and no more than that size is read.
// Errors (each message starts with the path): kNotFound (no such file), kFailedPrecondition (not
// a regular file, larger than max_bytes, format version or payload type mismatch), kDataLoss
// (truncated, bad checksum, not an lcplan artifact, unparsable payload).
absl::Status ReadArtifact(const std::string& path, google::protobuf::Message* payload,
                          std::uint64_t max_bytes = kMaxArtifactBytes);

// Same, from bytes; `name` stands for the path in messages.
absl::Status DecodeArtifact(std::string_view bytes, std::string_view name,
                            google::protobuf::Message* payload);

// zlib CRC-32 of `bytes`.
uint32_t Crc32(std::string_view bytes);

}  // namespace lcplan::artifact

#endif  // LCPLAN_ARTIFACT_ARTIFACT_H_
