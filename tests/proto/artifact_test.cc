#include "lcplan/artifact/artifact.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::artifact {
namespace {

lcplan::v1::ControllerModel SampleModel() {
  lcplan::v1::ControllerModel m;
  m.mutable_robot()->set_system(lcplan::v1::ROBOT_SYSTEM_SECOND_ORDER);
  m.mutable_robot()->set_track_width_m(0.6);
  auto* layer = m.add_layers();
  layer->set_inputs(2);
  layer->set_outputs(1);
  layer->add_weights(0.5);
  layer->add_weights(-0.25);
  layer->add_bias(0.125);
  m.set_t_min_s(0.5);
  m.set_t_max_s(5.0);
  return m;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcplan_artifact_test_" + name)).string();
}

TEST(ArtifactTest, WriteThenReadRoundTrips) {
  const std::string path = TempPath("roundtrip.lcm");
  ASSERT_TRUE(WriteArtifact(path, SampleModel()).ok());
  lcplan::v1::ControllerModel read;
  ASSERT_TRUE(ReadArtifact(path, &read).ok());
  EXPECT_EQ(read.SerializeAsString(), SampleModel().SerializeAsString());
  std::filesystem::remove(path);
}

TEST(ArtifactTest, MissingFileIsNotFoundNamingThePath) {
  lcplan::v1::ControllerModel read;
  const absl::Status s = ReadArtifact("/nonexistent/model.lcm", &read);
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(s.message().find("/nonexistent/model.lcm"), std::string::npos);
}

TEST(ArtifactTest, EveryTruncationIsACleanError) {
  const std::string bytes = EncodeArtifact(SampleModel());
  for (size_t n = 0; n < bytes.size(); ++n) {
    lcplan::v1::ControllerModel read;
    const absl::Status s = DecodeArtifact(std::string_view(bytes).substr(0, n), "cut.lcm", &read);
    EXPECT_FALSE(s.ok()) << "prefix of " << n << " bytes accepted";
    EXPECT_EQ(s.message().substr(0, 8), "cut.lcm:") << s.message();
  }
}

TEST(ArtifactTest, FlippedPayloadByteIsABadChecksum) {
  const auto model = SampleModel();
  std::string bytes = EncodeArtifact(model);
  const std::string payload = model.SerializeAsString();
  const size_t at = bytes.find(payload);
  ASSERT_NE(at, std::string::npos);
  bytes[at + payload.size() / 2] ^= 0x40;
  lcplan::v1::ControllerModel read;
  const absl::Status s = DecodeArtifact(bytes, "flip.lcm", &read);
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("checksum"), std::string::npos) << s.message();
}

TEST(ArtifactTest, WrongVersionAndWrongTypeAreFailedPrecondition) {
  lcplan::v1::ArtifactEnvelope envelope;
  ASSERT_TRUE(envelope.ParseFromString(EncodeArtifact(SampleModel())));
  envelope.set_format_version(kFormatVersion + 1);
  lcplan::v1::ControllerModel read;
  absl::Status s = DecodeArtifact(envelope.SerializeAsString(), "v2.lcm", &read);
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("version 2"), std::string::npos) << s.message();

  lcplan::v1::MapBundle bundle;
  s = DecodeArtifact(EncodeArtifact(SampleModel()), "model.lcm", &bundle);
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("lcplan.v1.ControllerModel"), std::string::npos) << s.message();
}

TEST(ArtifactTest, GarbageIsNotAnArtifact) {
  lcplan::v1::ControllerModel read;
  EXPECT_EQ(DecodeArtifact("type octile\nheight 4\n", "x.map", &read).code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeArtifact("", "empty.lcm", &read).code(), absl::StatusCode::kDataLoss);
}

TEST(ArtifactTest, Crc32KnownValue) { EXPECT_EQ(Crc32("123456789"), 0xCBF43926u); }

}  // namespace
}  // namespace lcplan::artifact
