// A real lcplan-server for tests and benchmarks, started in this process and reached over
// loopback TCP (127.0.0.1, a port the kernel picks), serving one shipped model
// (models/<model>.lcm) and one bundle (<build>/maps/<map>.lcmap), plus helpers to make valid
// planning requests on that map (plan::GenerateProblems).
#ifndef LCPLAN_TESTS_SUPPORT_LOOPBACK_SERVER_H_
#define LCPLAN_TESTS_SUPPORT_LOOPBACK_SERVER_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "grpcpp/channel.h"
#include "lcplan/plan/plan.h"
#include "lcplan/plan/problems.h"
#include "lcplan/v1/planner.grpc.pb.h"
#include "server/options.h"
#include "server/server.h"
#include "tests/support/temp_dir.h"

namespace lcplan::server {

// Which artifacts to serve. Defaults: $LCPLAN_TEST_MODEL or "second_order", $LCPLAN_TEST_MAP or
// "Berlin_0_256", from `models_dir` and `maps_dir`.
struct ArtifactChoice {
  std::string model;
  std::string map;
  std::string models_dir;
  std::string maps_dir;
};
ArtifactChoice DefaultArtifacts(const std::string& source_dir, const std::string& binary_dir);

using TempDir = lcplan::testing::TempDir;  // (tests/support/temp_dir.h)

// How a test plans: the planner, its seed and an iteration cap that ends the search long before
// the budget (kLongBudgetMs) would.
inline constexpr double kLongBudgetMs = 60000;
struct PlanChoice {
  std::string planner = "dirt_ma";
  std::uint64_t seed = 1;
  std::uint64_t max_iterations = 2000;
  bool stop_at_first_solution = false;
};

// Writes `bytes` to `path` (binary), replacing the file.
void WriteFile(const std::filesystem::path& path, const std::string& bytes);
// The bytes of `path` ("" when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);
// A copy of the file `from` at `to` with the byte at `offset` (from the end when negative)
// inverted: a corrupt artifact whose framing is intact.
void WriteCorruptCopy(const std::filesystem::path& from, const std::filesystem::path& to,
                      long offset);

class LoopbackServer {
 public:
  // Links the chosen artifacts into a temporary models/ and maps/ and starts a server with
  // `options` (listen, models_dir and maps_dir are overwritten). Errors: a missing artifact
  // (kNotFound naming it and how to build it) or a failed start.
  static absl::StatusOr<std::unique_ptr<LoopbackServer>> Start(const ArtifactChoice& artifacts,
                                                               ServerOptions options);

  LcplanServer& server() { return *server_; }
  std::string address() const;
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }
  std::unique_ptr<v1::Planner::Stub> NewStub() const;
  const std::string& model() const { return artifacts_.model; }
  const std::string& map() const { return artifacts_.map; }
  // The world the server plans in (for validating answers in tests).
  plan::PlanWorld World() const;
  // The same for any loaded map and model (the server's current catalog); a null bundle or
  // controller when that one is not loaded.
  plan::PlanWorld World(const std::string& map, const std::string& model) const;

  // `count` seeded problems on the map with start-goal distance >= min_separation_m.
  std::vector<plan::Problem> Problems(int count, std::uint64_t seed, double min_separation_m) const;
  // Up to `count` problems (from candidates of Problems(4 * count, problem_seed,
  // min_separation_m)) that `choice` solves exactly (some maps' problems start in pockets no
  // planner leaves quickly). The search is ended by choice.max_iterations under kLongBudgetMs, so
  // for a deterministic planner (DIRT) a request Request(problem, choice) solves the problem again
  // on any machine, however loaded.
  std::vector<plan::Problem> SolvableProblems(int count, std::uint64_t problem_seed,
                                              double min_separation_m,
                                              const PlanChoice& choice = {}) const;
  // A request for `problem` with a wall-clock budget.
  v1::PlanRequest Request(const plan::Problem& problem, const std::string& planner,
                          double budget_ms, std::uint64_t seed) const;
  // A request for `problem` ended by choice.max_iterations (budget kLongBudgetMs).
  v1::PlanRequest Request(const plan::Problem& problem, const PlanChoice& choice) const;

  // The current value of the metric series of `family` whose labels include all of `labels`,
  // summed over the matching series (counters and gauges: the value; histograms: the sample
  // count), read from the server's registry as /metrics would show it.
  double MetricValue(const std::string& family,
                     const std::map<std::string, std::string>& labels = {}) const;

 private:
  LoopbackServer() = default;
  ArtifactChoice artifacts_;
  std::unique_ptr<TempDir> dir_;
  std::unique_ptr<LcplanServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

// An HTTP/1.0 GET of `path` on 127.0.0.1:port (a server's /metrics): the whole response, headers
// included; "" when the connection fails.
std::string HttpGet(int port, const std::string& path);

}  // namespace lcplan::server

#endif  // LCPLAN_TESTS_SUPPORT_LOOPBACK_SERVER_H_
