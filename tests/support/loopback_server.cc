#include "tests/support/loopback_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include "absl/strings/str_format.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "prometheus/metric_family.h"
#include "server/convert.h"

namespace lcplan::server {
namespace fs = std::filesystem;

namespace {

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

absl::Status LinkArtifact(const fs::path& from, const fs::path& to, const char* how) {
  if (!fs::exists(from)) {
    return absl::NotFoundError(
        absl::StrFormat("test artifact %s is missing (%s)", from.string(), how));
  }
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::create_symlink(fs::absolute(from), to, ec);
  if (ec) return absl::InternalError(absl::StrFormat("symlink %s: %s", to.string(), ec.message()));
  return absl::OkStatus();
}

}  // namespace

ArtifactChoice DefaultArtifacts(const std::string& source_dir, const std::string& binary_dir) {
  return {EnvOr("LCPLAN_TEST_MODEL", "second_order"), EnvOr("LCPLAN_TEST_MAP", "Berlin_0_256"),
          source_dir + "/models", binary_dir + "/maps"};
}

absl::StatusOr<std::unique_ptr<LoopbackServer>> LoopbackServer::Start(
    const ArtifactChoice& artifacts, ServerOptions options) {
  std::unique_ptr<LoopbackServer> s(new LoopbackServer);
  s->artifacts_ = artifacts;
  s->dir_ = std::make_unique<TempDir>();
  const fs::path models = s->dir_->path() / "models";
  const fs::path maps = s->dir_->path() / "maps";
  absl::Status linked = LinkArtifact(fs::path(artifacts.models_dir) / (artifacts.model + ".lcm"),
                                     models / (artifacts.model + ".lcm"), "make models");
  if (linked.ok()) {
    linked = LinkArtifact(fs::path(artifacts.maps_dir) / (artifacts.map + ".lcmap"),
                          maps / (artifacts.map + ".lcmap"), "make build bundles the maps");
  }
  if (!linked.ok()) return linked;
  options.listen = "127.0.0.1:0";
  options.models_dir = models.string();
  options.maps_dir = maps.string();
  // The artifacts are links to the shipped files, outside the temporary directories.
  options.allow_artifact_links_outside = true;
  absl::StatusOr<std::unique_ptr<LcplanServer>> started = LcplanServer::Start(options);
  if (!started.ok()) return started.status();
  s->server_ = *std::move(started);
  s->channel_ = grpc::CreateChannel(s->address(), grpc::InsecureChannelCredentials());
  return s;
}

std::string LoopbackServer::address() const {
  return absl::StrFormat("127.0.0.1:%d", server_->port());
}

std::unique_ptr<v1::Planner::Stub> LoopbackServer::NewStub() const {
  return v1::Planner::NewStub(channel_);
}

plan::PlanWorld LoopbackServer::World() const { return World(artifacts_.map, artifacts_.model); }

plan::PlanWorld LoopbackServer::World(const std::string& map, const std::string& model) const {
  const std::shared_ptr<const server::Catalog> catalog = server_->catalog();
  plan::PlanWorld world;
  if (const MapEntry* m = catalog->FindMap(map); m != nullptr) world.bundle = m->bundle;
  if (const ModelEntry* c = catalog->FindModel(model); c != nullptr) {
    world.controller = c->controller;
    world.robot = c->controller->robot();
  }
  return world;
}

std::vector<plan::Problem> LoopbackServer::Problems(int count, std::uint64_t seed,
                                                    double min_separation_m) const {
  plan::ProblemOptions options;
  options.min_separation_m = min_separation_m;
  absl::StatusOr<std::vector<plan::Problem>> problems =
      plan::GenerateProblems(World(), count, seed, options);
  return problems.ok() ? *problems : std::vector<plan::Problem>{};
}

std::vector<plan::Problem> LoopbackServer::SolvableProblems(int count, std::uint64_t problem_seed,
                                                            double min_separation_m,
                                                            const PlanChoice& choice) const {
  std::vector<plan::Problem> solvable;
  auto stub = NewStub();
  for (const plan::Problem& p : Problems(4 * count, problem_seed, min_separation_m)) {
    if (static_cast<int>(solvable.size()) == count) break;
    const v1::PlanRequest request = Request(p, choice);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    v1::PlanResponse response;
    if (stub->Plan(&ctx, request, &response).ok() &&
        response.outcome() == v1::OUTCOME_EXACT_SOLUTION) {
      solvable.push_back(p);
    }
  }
  return solvable;
}

v1::PlanRequest LoopbackServer::Request(const plan::Problem& problem,
                                        const PlanChoice& choice) const {
  v1::PlanRequest r = Request(problem, choice.planner, kLongBudgetMs, choice.seed);
  r.set_max_iterations(choice.max_iterations);
  r.set_stop_at_first_solution(choice.stop_at_first_solution);
  return r;
}

double LoopbackServer::MetricValue(const std::string& family,
                                   const std::map<std::string, std::string>& labels) const {
  double sum = 0;
  for (const prometheus::MetricFamily& f : server_->metrics().registry()->Collect()) {
    if (f.name != family) continue;
    for (const prometheus::ClientMetric& m : f.metric) {
      std::size_t matched = 0;
      for (const prometheus::ClientMetric::Label& l : m.label) {
        const auto it = labels.find(l.name);
        if (it != labels.end() && it->second == l.value) ++matched;
      }
      if (matched != labels.size()) continue;
      switch (f.type) {
        case prometheus::MetricType::Counter:
          sum += m.counter.value;
          break;
        case prometheus::MetricType::Gauge:
          sum += m.gauge.value;
          break;
        case prometheus::MetricType::Histogram:
          sum += static_cast<double>(m.histogram.sample_count);
          break;
        default:
          break;
      }
    }
  }
  return sum;
}

void WriteFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteCorruptCopy(const fs::path& from, const fs::path& to, long offset) {
  std::string bytes = ReadFile(from);
  if (bytes.empty()) return;
  const long n = static_cast<long>(bytes.size());
  const long at = std::clamp(offset < 0 ? n + offset : offset, 0L, n - 1);
  bytes[at] = static_cast<char>(~bytes[at]);
  WriteFile(to, bytes);
}

v1::PlanRequest LoopbackServer::Request(const plan::Problem& problem, const std::string& planner,
                                        double budget_ms, std::uint64_t seed) const {
  v1::PlanRequest r;
  r.set_map(artifacts_.map);
  r.set_model(artifacts_.model);
  r.set_planner(planner);
  StateToProto(problem.start, World().robot, r.mutable_start());
  r.mutable_goal()->set_x_m(problem.goal.x_m);
  r.mutable_goal()->set_y_m(problem.goal.y_m);
  r.mutable_goal()->set_tolerance_m(problem.goal.tolerance_m);
  r.set_budget_ms(budget_ms);
  r.set_seed(seed);
  return r;
}

std::string HttpGet(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string body;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
    const std::string request = "GET " + path + " HTTP/1.0\r\nHost: localhost\r\n\r\n";
    if (write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
      char buf[4096];
      ssize_t n;
      while ((n = read(fd, buf, sizeof(buf))) > 0) body.append(buf, n);
    }
  }
  close(fd);
  return body;
}

}  // namespace lcplan::server
