#include "tests/fuzz/server/request_path.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <ompl/util/Console.h>

#include "grpcpp/client_context.h"
#include "tests/support/loopback_server.h"

namespace lcplan::fuzz {
namespace {

[[noreturn]] void Fail(const char* what, const grpc::Status& status) {
  std::fprintf(stderr, "request-path fuzz: %s (code %d: %s)\n", what,
               static_cast<int>(status.error_code()), status.error_message().c_str());
  std::abort();
}

// The two servers, one per robot; built once per process.
class Servers {
 public:
  Servers() {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // OMPL's per-plan lines would flood the output
    server::ServerOptions options;
    options.max_inflight = 2;
    options.log_requests = false;
    for (const char* model : {"first_order", "second_order"}) {
      server::ArtifactChoice a = server::DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR);
      a.model = model;
      auto s = server::LoopbackServer::Start(a, options);
      if (!s.ok()) {
        std::fprintf(stderr, "request-path fuzz: %s\n", std::string(s.status().message()).c_str());
        std::abort();
      }
      servers_.push_back(*std::move(s));
      stubs_.push_back(servers_.back()->NewStub());
    }
  }
  v1::Planner::Stub* For(const std::string& model) {
    return model == "first_order" ? stubs_[0].get() : stubs_[1].get();
  }

 private:
  std::vector<std::unique_ptr<server::LoopbackServer>> servers_;
  std::vector<std::unique_ptr<v1::Planner::Stub>> stubs_;
};

// The servers, built on first use; under libFuzzer they live until exit (it never returns).
Servers*& ServersSlot() {
  static Servers* servers = nullptr;
  return servers;
}

Servers& TheServers() {
  Servers*& servers = ServersSlot();
  if (servers == nullptr) servers = new Servers();
  return *servers;
}

void SetDeadline(grpc::ClientContext* ctx) {
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
}

// Plans may be refused as malformed or naming an unknown map/model/planner, and nothing else.
void CheckPlanStatus(const grpc::Status& s) {
  switch (s.error_code()) {
    case grpc::StatusCode::OK:
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::NOT_FOUND:
      return;
    default:
      Fail("unexpected Plan status", s);
  }
}

void CheckPlanResponse(const v1::PlanRequest& request, const v1::PlanResponse& response,
                       const grpc::Status& s) {
  if (response.outcome() == v1::OUTCOME_UNSPECIFIED) Fail("OK plan without an outcome", s);
  if (!request.request_id().empty() && response.request_id() != request.request_id()) {
    Fail("request_id not echoed", s);
  }
  if (response.statistics().iterations() > kMaxIterations + 1) Fail("iteration cap ignored", s);
  const v1::Trajectory& t = response.trajectory();
  if (t.states_size() > 0 && t.states_size() != t.controls_size() + 1) {
    Fail("trajectory states != controls + 1", s);
  }
}

void Plan(v1::PlanRequest request, bool stream) {
  request.set_max_iterations(request.max_iterations() == 0
                                 ? kMaxIterations
                                 : std::min(request.max_iterations(), kMaxIterations));
  // Invalid budgets (<= 0, NaN, inf) stay as they are: refusing them is the server's job.
  if (std::isfinite(request.budget_ms()) && request.budget_ms() > kMaxBudgetMs) {
    request.set_budget_ms(kMaxBudgetMs);
  }
  v1::Planner::Stub* stub = TheServers().For(request.model());
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::PlanResponse response;
  if (!stream) {
    const grpc::Status s = stub->Plan(&ctx, request, &response);
    CheckPlanStatus(s);
    if (s.ok()) CheckPlanResponse(request, response, s);
    return;
  }
  auto reader = stub->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  bool final_seen = false;
  for (int messages = 0; messages < 100000 && reader->Read(&progress); ++messages) {
    if (progress.has_final()) {
      final_seen = true;
      response = progress.final();
    }
  }
  const grpc::Status s = reader->Finish();
  CheckPlanStatus(s);
  if (s.ok() && !final_seen) Fail("OK stream without a final response", s);
  if (s.ok()) CheckPlanResponse(request, response, s);
}

void Predict(const v1::PredictRequest& request) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::PredictResponse response;
  const grpc::Status s = TheServers().For(request.model())->Predict(&ctx, request, &response);
  switch (s.error_code()) {
    case grpc::StatusCode::OK:
      if (response.predictions_size() != request.queries_size()) Fail("prediction count", s);
      return;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::NOT_FOUND:
      return;
    default:
      Fail("unexpected Predict status", s);
  }
}

}  // namespace

void RunInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const Rpc rpc = static_cast<Rpc>(data[0] % 3);
  const int body = static_cast<int>(std::min<std::size_t>(size - 1, 1 << 20));
  if (rpc == Rpc::kPredict) {
    v1::PredictRequest request;
    if (request.ParseFromArray(data + 1, body)) Predict(request);
    return;
  }
  v1::PlanRequest request;
  if (request.ParseFromArray(data + 1, body)) Plan(request, rpc == Rpc::kPlanStream);
}

void StopServers() {
  Servers*& servers = ServersSlot();
  delete servers;
  servers = nullptr;
}

std::string EncodeInput(Rpc rpc, const google::protobuf::Message& request) {
  return std::string(1, static_cast<char>(rpc)) + request.SerializeAsString();
}

}  // namespace lcplan::fuzz
