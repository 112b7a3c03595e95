// Hardening, second pass (issue 33): what a hostile client or a hostile file could do to a
// running server, each attack tried on a real server over loopback (127.0.0.1), bounded in time.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "gtest/gtest.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/v1/artifacts.pb.h"
#include "server/catalog.h"
#include "server/names.h"
#include "server/plan_limits.h"
#include "spdlog/sinks/ostream_sink.h"
#include "spdlog/spdlog.h"
#include "tests/support/loopback_server.h"

namespace lcplan::server {
namespace {

using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;

std::unique_ptr<LoopbackServer> StartServer(ServerOptions options) {
  auto s = LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *std::move(s) : nullptr;
}

// The server's log (spdlog's default logger) captured for the object's lifetime.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text_);
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("lcplan-server", sink));
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::vector<std::string> Lines() {
    spdlog::default_logger()->flush();
    return absl::StrSplit(text_.str(), '\n', absl::SkipEmpty());
  }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::logger> previous_;
};

// What an attacker puts in a name or a value: a line break, then a whole log line of its own
// with a terminal escape.
constexpr char kForged[] = "x\n[2026-12-19 00:00:00.000] [lcplan-server] [info] FORGED \x1b[2K\r";

// Every line the server logged starts as spdlog starts its lines, and none carries a control
// byte: nothing a request sent could begin a line of its own.
void ExpectNoForgedLine(const std::vector<std::string>& lines) {
  ASSERT_FALSE(lines.empty());
  for (const std::string& line : lines) {
    EXPECT_FALSE(line.rfind("[2026-12-19 00:00:00.000]", 0) == 0) << "forged: " << line;
    for (const char c : line) {
      EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << "control byte in: " << line;
    }
  }
}

TEST(NamesTest, CharacterSet) {
  EXPECT_TRUE(IsValidName("Berlin_1_512"));
  EXPECT_TRUE(IsValidName("second-order.v2"));
  EXPECT_TRUE(IsValidName(""));
  EXPECT_FALSE(IsValidName("a b"));
  EXPECT_FALSE(IsValidName("../x"));
  EXPECT_FALSE(IsValidName("a\nb"));
  const absl::Status s = CheckName("ma\np", "map");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("map contains byte \\x0a at offset 2"));
  EXPECT_EQ(LogEscape("a\n\"b\\\x1b\xff"), "a\\x0a\\x22b\\x5c\\x1b\\xff");
}

TEST(LogInjectionTest, NamesAreRefusedAndLoggedTextIsEscaped) {
  CapturedLog log;
  ServerOptions options;
  options.log_requests = true;
  auto server = StartServer(options);
  ASSERT_NE(server, nullptr);
  auto stub = server->NewStub();
  const std::vector<plan::Problem> problems = server->Problems(1, 7, 5.0);
  ASSERT_EQ(problems.size(), 1u);
  const v1::PlanRequest good = server->Request(problems[0], "dirt_rand", 50, 1);

  // Each name field, with the forged line in it: INVALID_ARGUMENT naming the field.
  for (const char* field : {"map", "model", "planner", "planner_params key"}) {
    v1::PlanRequest request = good;
    if (std::string(field) == "map") request.set_map(kForged);
    if (std::string(field) == "model") request.set_model(kForged);
    if (std::string(field) == "planner") request.set_planner(kForged);
    if (std::string(field) == "planner_params key") {
      (*request.mutable_planner_params())[kForged] = "1";
    }
    grpc::ClientContext ctx;
    v1::PlanResponse response;
    const grpc::Status status = stub->Plan(&ctx, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field;
    EXPECT_THAT(status.error_message(), HasSubstr(std::string(field) + " contains byte"));
  }
  // A parameter value is free text; the error repeats it, and the log escapes it.
  {
    v1::PlanRequest request = good;
    (*request.mutable_planner_params())["use_pruning"] = kForged;
    grpc::ClientContext ctx;
    v1::PlanResponse response;
    EXPECT_EQ(stub->Plan(&ctx, request, &response).error_code(),
              grpc::StatusCode::INVALID_ARGUMENT);
  }
  // And a Predict's model.
  {
    v1::PredictRequest request;
    request.set_model(kForged);
    grpc::ClientContext ctx;
    v1::PredictResponse response;
    const grpc::Status status = stub->Predict(&ctx, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("model contains byte"));
  }
  server.reset();
  const std::vector<std::string> lines = log.Lines();
  ExpectNoForgedLine(lines);
  int escaped = 0;
  for (const std::string& line : lines) escaped += line.find("FORGED \\x1b") != line.npos ? 1 : 0;
  EXPECT_GE(escaped, 5) << "each refused call is still logged, escaped";
}

// A TCP connection to 127.0.0.1:port with receive and send timeouts; -1 on failure.
int Connect(int port, double timeout_s) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout_s);
  tv.tv_usec = static_cast<suseconds_t>((timeout_s - static_cast<double>(tv.tv_sec)) * 1e6);
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

// GET /metrics on a fresh connection; the response ("" when none came within timeout_s).
std::string Scrape(int port, double timeout_s) {
  const int fd = Connect(port, timeout_s);
  if (fd < 0) return "";
  const std::string get = "GET /metrics HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  std::string out;
  if (send(fd, get.data(), get.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(get.size())) {
    const Clock::time_point end =
        Clock::now() + std::chrono::milliseconds(static_cast<int>(timeout_s * 1e3));
    char buf[4096];
    while (Clock::now() < end) {
      const ssize_t n = recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
  }
  close(fd);
  return out;
}

TEST(MetricsSocketTest, IdleHalfRequestsDoNotBlockScrapes) {
  ServerOptions options;
  options.log_requests = false;
  options.metrics_listen = "127.0.0.1:0";
  auto server = StartServer(options);
  ASSERT_NE(server, nullptr);
  const int port = server->server().metrics_port();
  ASSERT_GT(port, 0);
  ASSERT_THAT(Scrape(port, 5.0), HasSubstr("lcplan_inflight_plans"));
  // One socket that sends half a request and then nothing: a scrape still answers in a second.
  const int idle = Connect(port, 1.0);
  ASSERT_GE(idle, 0);
  const std::string half = "GET /metrics HTTP/1.1\r\nHost: 1";
  ASSERT_EQ(send(idle, half.data(), half.size(), MSG_NOSIGNAL), static_cast<ssize_t>(half.size()));
  const Clock::time_point start = Clock::now();
  EXPECT_THAT(Scrape(port, 1.0), HasSubstr("lcplan_inflight_plans"));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
  // As many idle sockets as there are threads: the request timeout frees them, and a scrape
  // answers within that timeout (plus a second).
  std::vector<int> idles;
  for (int i = 0; i < options.metrics_threads; ++i) {
    const int fd = Connect(port, 1.0);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(send(fd, half.data(), half.size(), MSG_NOSIGNAL), static_cast<ssize_t>(half.size()));
    idles.push_back(fd);
  }
  EXPECT_THAT(Scrape(port, options.metrics_request_timeout_ms / 1e3 + 1.0),
              HasSubstr("lcplan_inflight_plans"));
  for (const int fd : idles) close(fd);
  close(idle);
}

// Item 3: a plan's tree is capped; the plan ends at the cap with its best solution and says why.
TEST(PlanMemoryTest, NodeCapFromMegabytes) {
  EXPECT_EQ(MaxTreeNodes(0.0, "dirt_rand", 64), 0u);
  const std::uint64_t dirt64 = MaxTreeNodes(256.0, "dirt_rand", 64);
  const std::uint64_t dirt8 = MaxTreeNodes(256.0, "dirt_ma", 8);
  const std::uint64_t sst = MaxTreeNodes(256.0, "sst", 8);
  EXPECT_GT(dirt8, dirt64);  // a bigger blossom stores more candidates per node
  EXPECT_GT(dirt64, 10000u);
  EXPECT_GT(sst, 100000u);
  EXPECT_EQ(MaxTreeNodes(0.001, "rrt", 8), 1000u);  // never below 1000 nodes
}

TEST(PlanMemoryTest, EveryPlannerStopsAtItsNodeCap) {
  ServerOptions options;
  options.log_requests = false;
  options.max_plan_memory_mb = 0.001;  // the smallest cap: 1000 nodes for every planner
  auto server = StartServer(options);
  ASSERT_NE(server, nullptr);
  auto stub = server->NewStub();
  const std::vector<plan::Problem> problems = server->Problems(1, 11, 20.0);
  ASSERT_EQ(problems.size(), 1u);
  for (const char* planner : {"dirt_rand", "dirt_ma", "sst", "rrt", "rrt_lc"}) {
    v1::PlanRequest request = server->Request(problems[0], planner, 20000, 3);
    request.set_blossom(64);
    if (std::string(planner) == "dirt_rand")
      (*request.mutable_planner_params())["use_pruning"] = "0";
    if (std::string(planner) == "rrt") request.set_blossom(8);
    grpc::ClientContext ctx;
    v1::PlanResponse response;
    const Clock::time_point start = Clock::now();
    ASSERT_TRUE(stub->Plan(&ctx, request, &response).ok()) << planner;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    const bool rrt = std::string(planner).rfind("rrt", 0) == 0;
    if (rrt && response.outcome() == v1::OUTCOME_EXACT_SOLUTION &&
        response.message().find("cap") == std::string::npos) {
      continue;  // rrt / rrt_lc stop at their first solution, which may come before the cap
    }
    EXPECT_LE(response.statistics().tree_size(), 1001) << planner;
    EXPECT_THAT(response.message(), HasSubstr("cap of 1000 nodes")) << planner;
    EXPECT_LT(elapsed_s, 15.0) << planner << ": ended at the cap, long before its budget";
    EXPECT_TRUE(response.outcome() == v1::OUTCOME_EXACT_SOLUTION ||
                response.outcome() == v1::OUTCOME_APPROXIMATE_SOLUTION)
        << planner << " " << v1::Outcome_Name(response.outcome());
  }
}

// Item 4: Predict has its own admission.
TEST(PredictAdmissionTest, ConcurrentPredictsPastTheLimitAreRefused) {
  ServerOptions options;
  options.log_requests = false;
  options.max_inflight_predicts = 1;
  auto server = StartServer(options);
  ASSERT_NE(server, nullptr);
  v1::PredictRequest request;
  request.set_model(server->model());
  for (int i = 0; i < 4096; ++i) {
    v1::PredictQuery* q = request.add_queries();
    for (double v : {10.0, 10.0, 0.0, 0.1, 0.1}) q->mutable_state()->add_values(v);
    for (double v : {11.0, 10.5 + 1e-4 * i, 0.3, 0.2, 0.2}) q->mutable_waypoint()->add_values(v);
  }
  std::atomic<int> ok{0}, exhausted{0}, other{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 6; ++c) {
    clients.emplace_back([&] {
      auto stub = server->NewStub();
      for (int k = 0; k < 5; ++k) {
        grpc::ClientContext ctx;
        ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
        v1::PredictResponse response;
        const grpc::Status st = stub->Predict(&ctx, request, &response);
        if (st.ok()) {
          ++ok;
        } else if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          EXPECT_THAT(st.error_message(), HasSubstr("--max-inflight-predicts"));
          ++exhausted;
        } else {
          ++other;
        }
      }
    });
  }
  for (std::thread& t : clients) t.join();
  EXPECT_GT(ok.load(), 0);
  EXPECT_GT(exhausted.load(), 0);
  EXPECT_EQ(other.load(), 0);
  EXPECT_EQ(server->MetricValue("lcplan_rejected_total", {{"reason", "predict_capacity"}}),
            exhausted.load());
  EXPECT_EQ(server->MetricValue("lcplan_inflight_predicts"), 0);
}

// Item 5: artifact loading.
namespace fs = std::filesystem;

void CopyTruncated(const fs::path& from, const fs::path& to, std::uintmax_t keep) {
  std::string bytes = ReadFile(from);
  bytes.resize(std::min<std::size_t>(bytes.size(), keep));
  WriteFile(to, bytes);
}

struct ArtifactDirs {
  TempDir dir;
  fs::path models, maps, outside;
  ArtifactChoice choice = DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR);
  fs::path model_file() const { return fs::path(choice.models_dir) / (choice.model + ".lcm"); }
  fs::path map_file() const { return fs::path(choice.maps_dir) / (choice.map + ".lcmap"); }
  ArtifactDirs() {
    models = dir.path() / "models";
    maps = dir.path() / "maps";
    outside = dir.path() / "outside";
    for (const fs::path& p : {models, maps, outside}) fs::create_directories(p);
  }
};

TEST(ArtifactLoadingTest, CapsLinksNamesAndRememberedFailures) {
  ArtifactDirs d;
  fs::copy_file(d.model_file(), d.models / "m.lcm");
  fs::copy_file(d.map_file(), d.maps / "good.lcmap");
  CopyTruncated(d.map_file(), d.maps / "truncated.lcmap", 1000);
  fs::copy_file(d.map_file(), d.outside / "secret.lcmap");
  fs::create_symlink(d.outside / "secret.lcmap", d.maps / "escaped.lcmap");
  fs::create_symlink(d.maps / "good.lcmap", d.maps / "alias.lcmap");  // inside: followed
  fs::copy_file(d.map_file(), d.maps / "bad name\x1b.lcmap");
  // A sparse file far over the cap: refused from its size, unread.
  {
    std::ofstream big(d.maps / "huge.lcmap", std::ios::binary);
    big.seekp((std::streamoff{700} << 20) - 1);
    big.put('\0');
  }
  CatalogOptions options;
  options.max_artifact_bytes = std::uint64_t{64} << 20;
  const Clock::time_point start = Clock::now();
  RescanResult first =
      Catalog::Rescan(*Catalog::Empty(), d.models.string(), d.maps.string(), options);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0);
  ASSERT_NE(first.catalog, nullptr);
  EXPECT_EQ(first.catalog->models().size(), 1u);
  EXPECT_NE(first.catalog->FindMap("good"), nullptr);
  EXPECT_NE(first.catalog->FindMap("alias"), nullptr);
  EXPECT_EQ(first.catalog->FindMap("escaped"), nullptr);
  EXPECT_EQ(first.catalog->FindMap("huge"), nullptr);
  EXPECT_EQ(first.catalog->FindMap("truncated"), nullptr);
  EXPECT_EQ(first.catalog->maps().size(), 2u);
  std::string all;
  for (const absl::Status& s : first.map_failures) all += std::string(s.message()) + "\n";
  EXPECT_EQ(first.map_failures.size(), 4u) << all;
  EXPECT_THAT(all, HasSubstr("escaped.lcmap: a link to"));
  EXPECT_THAT(all, HasSubstr("huge.lcmap: 734003200 bytes, larger than --max-artifact-mb"));
  EXPECT_THAT(all, HasSubstr("truncated.lcmap"));
  EXPECT_THAT(all, HasSubstr("is not a valid name"));
  EXPECT_EQ(all.find('\x1b'), std::string::npos) << "file names are escaped";
  // The failed files are not read again while unchanged.
  RescanResult second =
      Catalog::Rescan(*first.catalog, d.models.string(), d.maps.string(), options);
  EXPECT_EQ(second.still_failing, 2);  // huge and truncated: remembered
  EXPECT_EQ(second.unchanged, 3);
  EXPECT_EQ(second.loaded, 0);
  // A fixed file is read again.
  fs::remove(d.maps / "truncated.lcmap");
  fs::copy_file(d.map_file(), d.maps / "truncated.lcmap");
  RescanResult third =
      Catalog::Rescan(*second.catalog, d.models.string(), d.maps.string(), options);
  EXPECT_NE(third.catalog->FindMap("truncated"), nullptr);
  EXPECT_EQ(third.still_failing, 1);
}

TEST(ArtifactLoadingTest, ReadArtifactRefusesNonRegularAndOversizedFiles) {
  TempDir dir;
  const fs::path fifo = dir.path() / "pipe.lcmap";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  v1::MapBundle payload;
  absl::Status s = artifact::ReadArtifact(fifo.string(), &payload);
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("not a regular file"));
  const fs::path big = dir.path() / "big.lcmap";
  {
    std::ofstream out(big, std::ios::binary);
    out.seekp(4096);
    out.put('\0');
  }
  s = artifact::ReadArtifact(big.string(), &payload, 1024);
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("larger than the 1024 bytes"));
}

bool HealthServing(const std::string& address) {
  auto health = grpc::health::v1::Health::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(kServiceName);
  grpc::health::v1::HealthCheckResponse response;
  return health->Check(&ctx, request, &response).ok() &&
         response.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

TEST(ArtifactLoadingTest, StartUpSkipsBadFilesUnlessStrict) {
  ArtifactDirs d;
  fs::copy_file(d.model_file(), d.models / "m.lcm");
  CopyTruncated(d.map_file(), d.maps / "truncated.lcmap", 1000);
  ServerOptions options;
  options.log_requests = false;
  options.listen = "127.0.0.1:0";
  options.models_dir = d.models.string();
  options.maps_dir = d.maps.string();
  {
    // Only a truncated map: the server starts, NOT_SERVING; a good map and a reload: SERVING.
    absl::StatusOr<std::unique_ptr<LcplanServer>> s = LcplanServer::Start(options);
    ASSERT_TRUE(s.ok()) << s.status();
    const std::string address = absl::StrCat("127.0.0.1:", (*s)->port());
    EXPECT_FALSE(HealthServing(address));
    fs::copy_file(d.map_file(), d.maps / "good.lcmap");
    (*s)->Reload();
    EXPECT_TRUE(HealthServing(address));
  }
  options.strict_artifacts = true;
  absl::StatusOr<std::unique_ptr<LcplanServer>> strict = LcplanServer::Start(options);
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(std::string(strict.status().message()), HasSubstr("truncated.lcmap"));
}

// Item 8: an answer that can never carry its samples is refused before planning.
TEST(SampleCapTest, RefusedUpFrontWhenNoAnswerCanFit) {
  ServerOptions options;
  options.log_requests = false;
  options.max_samples = 100;
  auto server = StartServer(options);
  ASSERT_NE(server, nullptr);
  auto stub = server->NewStub();
  const std::vector<plan::Problem> problems = server->Problems(1, 5, 20.0);
  ASSERT_EQ(problems.size(), 1u);
  v1::PlanRequest request = server->Request(problems[0], "dirt_ma", 10000, 1);
  request.set_sample_period_s(0.1);  // >= 20 m at 0.7 m/s: more than 270 samples
  grpc::ClientContext ctx;
  v1::PlanResponse response;
  const Clock::time_point start = Clock::now();
  const grpc::Status status = stub->Plan(&ctx, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("sample_period_s 0.1 s: any trajectory"));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 2.0)
      << "refused before planning, not after its 10 s budget";
  // A period that may fit still plans.
  request.set_sample_period_s(2.0);
  request.set_max_iterations(200);
  grpc::ClientContext ctx2;
  EXPECT_TRUE(stub->Plan(&ctx2, request, &response).ok());
}

}  // namespace
}  // namespace lcplan::server
