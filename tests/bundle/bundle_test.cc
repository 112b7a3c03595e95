#include "lcplan/bundle/bundle.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::bundle {
namespace {

using ::testing::HasSubstr;

std::string Msg(const absl::Status& s) { return std::string(s.message()); }

class BundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<map::GridMap> m =
        map::LoadMovingAiMap(std::string(LCPLAN_SOURCE_DIR) + "/data/maps/Boston_0_256.map");
    ASSERT_TRUE(m.ok()) << m.status();
    BundleOptions options;
    options.source_file = "Boston_0_256.map";
    options.source_sha256 = "abc";
    absl::StatusOr<std::shared_ptr<const Bundle>> b = Bundle::Build(*std::move(m), options);
    ASSERT_TRUE(b.ok()) << b.status();
    bundle_ = *b;
    dir_ = std::filesystem::temp_directory_path() /
           ("lcplan_bundle_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  static void Write(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
  }

  std::shared_ptr<const Bundle> bundle_;
  std::filesystem::path dir_;
};

TEST_F(BundleTest, BuildsEverything) {
  const Bundle& b = *bundle_;
  EXPECT_EQ(b.name(), "Boston_0_256");
  EXPECT_DOUBLE_EQ(b.radius_m(), 0.3);
  EXPECT_GT(b.medial_axis().node_count(), 100u);
  EXPECT_GT(b.free_space().component_count(), 0);
  EXPECT_EQ(b.repulsive().x.size(), b.map().cell_count());
  EXPECT_GT(b.build_elapsed_s(), 0.0);
}

TEST_F(BundleTest, SaveLoadRoundTrip) {
  const std::string path = Path("b.lcmap");
  ASSERT_TRUE(bundle_->Save(path).ok());
  absl::StatusOr<std::shared_ptr<const Bundle>> loaded = LoadBundle(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const Bundle& a = *bundle_;
  const Bundle& b = **loaded;
  EXPECT_EQ(b.name(), a.name());
  EXPECT_EQ(b.options().source_file, "Boston_0_256.map");
  EXPECT_EQ(b.options().source_sha256, "abc");
  EXPECT_EQ(b.map().occupancy(), a.map().occupancy());
  EXPECT_EQ(b.distance_field().clearance(), a.distance_field().clearance());
  EXPECT_EQ(b.repulsive().x, a.repulsive().x);
  EXPECT_EQ(b.repulsive().y, a.repulsive().y);
  ASSERT_EQ(b.medial_axis().node_count(), a.medial_axis().node_count());
  ASSERT_EQ(b.medial_axis().edge_count(), a.medial_axis().edge_count());
  EXPECT_EQ(b.medial_axis().nodes().back().cell, a.medial_axis().nodes().back().cell);
  EXPECT_EQ(b.medial_axis().options().spur_clearance_factor,
            a.medial_axis().options().spur_clearance_factor);
  EXPECT_EQ(b.free_space().component_count(), a.free_space().component_count());
  // The loaded bundle answers the same queries.
  const double gx = a.medial_axis().nodes()[10].x_m, gy = a.medial_axis().nodes()[10].y_m;
  auto fa = *a.fields().ForGoal(gx, gy);
  auto fb = *b.fields().ForGoal(gx, gy);
  EXPECT_EQ(fa->node_cost_m(), fb->node_cost_m());
  EXPECT_EQ(a.collision().IsPositionValid(3.0, 4.0), b.collision().IsPositionValid(3.0, 4.0));
}

TEST_F(BundleTest, CorruptFilesAreClearErrorsNamingTheFile) {
  const std::string good = Path("good.lcmap");
  ASSERT_TRUE(bundle_->Save(good).ok());
  const std::string bytes = Read(good);

  const std::string truncated = Path("truncated.lcmap");
  Write(truncated, bytes.substr(0, bytes.size() / 2));
  absl::Status s = LoadBundle(truncated).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(Msg(s), HasSubstr(truncated));

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  const std::string bad_crc = Path("crc.lcmap");
  Write(bad_crc, flipped);
  s = LoadBundle(bad_crc).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(Msg(s), HasSubstr(bad_crc));

  v1::ArtifactEnvelope envelope;
  ASSERT_TRUE(envelope.ParseFromString(bytes));
  envelope.set_format_version(artifact::kFormatVersion + 1);
  const std::string wrong_version = Path("version.lcmap");
  Write(wrong_version, envelope.SerializeAsString());
  s = LoadBundle(wrong_version).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(Msg(s), HasSubstr(wrong_version));

  const std::string model = Path("model.lcmap");
  ASSERT_TRUE(artifact::WriteArtifact(model, v1::ControllerModel()).ok());
  s = LoadBundle(model).status();
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(Msg(s), HasSubstr(model));

  s = LoadBundle(Path("missing.lcmap")).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
}

// A valid envelope around inconsistent contents: every field is validated.
TEST_F(BundleTest, MalformedContentsAreRejected) {
  v1::MapBundle good;
  bundle_->ToProto(&good);
  struct Case {
    const char* what;
    void (*mutate)(v1::MapBundle*);
  };
  const Case cases[] = {
      {"clearance_m has", [](v1::MapBundle* p) { p->mutable_clearance_m()->RemoveLast(); }},
      {"repulsive_y has", [](v1::MapBundle* p) { p->mutable_repulsive_y()->Add(0.0f); }},
      {"occupancy has", [](v1::MapBundle* p) { p->mutable_occupancy()->pop_back(); }},
      {"width_cells x height_cells", [](v1::MapBundle* p) { p->set_width_cells(0); }},
      {"height_cells = 256x99999", [](v1::MapBundle* p) { p->set_height_cells(99999); }},
      {"resolution_m", [](v1::MapBundle* p) { p->set_resolution_m(-1.0); }},
      {"radius_m", [](v1::MapBundle* p) { p->set_radius_m(std::nan("")); }},
      {"field name is empty", [](v1::MapBundle* p) { p->clear_name(); }},
      {"occupancy[3] = 7", [](v1::MapBundle* p) { (*p->mutable_occupancy())[3] = 7; }},
      {"clearance_m[5]", [](v1::MapBundle* p) { p->set_clearance_m(5, -2.0f); }},
      {"repulsive vector 4",
       [](v1::MapBundle* p) { p->set_repulsive_x(4, std::numeric_limits<float>::infinity()); }},
      {"medial edge 2",
       [](v1::MapBundle* p) { p->mutable_medial_axis()->mutable_edges(2)->set_to(1u << 30); }},
      {"medial node 1",
       [](v1::MapBundle* p) { p->mutable_medial_axis()->mutable_nodes(1)->set_cell(1u << 31); }},
  };
  for (const Case& c : cases) {
    v1::MapBundle p = good;
    c.mutate(&p);
    absl::Status s = DecodeBundle(artifact::EncodeArtifact(p), "x.lcmap").status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << c.what;
    EXPECT_THAT(Msg(s), HasSubstr("x.lcmap")) << c.what;
    EXPECT_THAT(Msg(s), HasSubstr(c.what)) << Msg(s);
  }
}

// Bundles from before the square obstacle model carry clearances that are too large at corners.
TEST_F(BundleTest, OldObstacleModelIsRefusedWithAHint) {
  v1::MapBundle old;
  bundle_->ToProto(&old);
  EXPECT_EQ(old.obstacle_model(), v1::OBSTACLE_MODEL_SQUARES);
  old.clear_obstacle_model();
  absl::Status s = DecodeBundle(artifact::EncodeArtifact(old), "old.lcmap").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition) << s;
  EXPECT_THAT(Msg(s), HasSubstr("old.lcmap"));
  EXPECT_THAT(Msg(s), HasSubstr("rebuild it"));
}

}  // namespace
}  // namespace lcplan::bundle
