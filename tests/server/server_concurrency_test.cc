// Concurrency: 8 plans at once plus a loop of Predict calls, all on one in-process server; the
// answers must equal those of the same requests run alone.
// make test-sanitize runs it under ThreadSanitizer.
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "server/convert.h"
#include "tests/support/loopback_server.h"

// Under ThreadSanitizer (make test-sanitize) Debian's uninstrumented gRPC, Abseil and Protobuf
// are suppressed by tests/sanitizers/tsan.supp, which says why.

namespace lcplan::server {
namespace {

void SetDeadlineMs(grpc::ClientContext* ctx, double ms) {
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::microseconds(static_cast<int64_t>(ms * 1e3)));
}

using google::protobuf::util::MessageDifferencer;

// Plan (even i) or PlanStream (odd i, the final message) of `request`.
grpc::Status PlanOrStream(v1::Planner::Stub* stub, const v1::PlanRequest& request, bool stream,
                          v1::PlanResponse* response) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, 120000);
  if (!stream) return stub->Plan(&ctx, request, response);
  auto reader = stub->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  while (reader->Read(&progress)) {
    if (progress.has_final()) *response = progress.final();
  }
  return reader->Finish();
}

// The parts of a response that depend only on the request (not on timing).
void ExpectSameResult(const v1::PlanResponse& concurrent, const v1::PlanResponse& serial) {
  EXPECT_EQ(concurrent.outcome(), serial.outcome());
  EXPECT_EQ(concurrent.seed(), serial.seed());
  EXPECT_EQ(concurrent.statistics().iterations(), serial.statistics().iterations());
  EXPECT_EQ(concurrent.statistics().tree_size(), serial.statistics().tree_size());
  EXPECT_EQ(concurrent.statistics().cost_s(), serial.statistics().cost_s());
  EXPECT_TRUE(MessageDifferencer::Equals(concurrent.trajectory(), serial.trajectory()))
      << "concurrent: " << concurrent.trajectory().ShortDebugString()
      << "\nserial: " << serial.trajectory().ShortDebugString();
}

// 8 DIRT plans at once (half unary, half streamed), each ended by an iteration cap, plus a loop of
// Predict calls: every call succeeds, and every answer equals the one the same request gets when
// it runs alone (plans: same trajectory and statistics; Predict: the same predictions).
TEST(ServerConcurrencyTest, EightPlansAndPredictsAnswerAsTheyDoAlone) {
  ServerOptions options;
  options.max_inflight = 8;
  options.log_requests = false;
  auto started =
      LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  ASSERT_TRUE(started.ok()) << started.status();
  LoopbackServer& s = **started;
  const std::vector<plan::Problem> problems = s.Problems(8, 21, 6.0);
  ASSERT_EQ(problems.size(), 8u);
  const plan::PlanWorld world = s.World();

  v1::PredictRequest predict;
  predict.set_model(s.model());
  for (int i = 0; i < 16; ++i) {
    v1::PredictQuery* q = predict.add_queries();
    StateToProto(problems[i % 8].start, world.robot, q->mutable_state());
    dynamics::State w = problems[i % 8].start;
    w.x += 1.0;
    StateToProto(w, world.robot, q->mutable_waypoint());
  }
  v1::PredictResponse predict_alone;
  {
    grpc::ClientContext ctx;
    SetDeadlineMs(&ctx, 10000);
    ASSERT_TRUE(s.NewStub()->Predict(&ctx, predict, &predict_alone).ok());
    ASSERT_EQ(predict_alone.predictions_size(), 16);
  }

  const char* planners[] = {"dirt_ma", "dirt_lc", "dirt_rand", "dirt_ma"};
  std::vector<v1::PlanRequest> requests;
  for (int i = 0; i < 8; ++i) {
    requests.push_back(s.Request(problems[i], PlanChoice{planners[i % 4], 100u + i, 600}));
  }

  std::atomic<bool> plans_done{false};
  std::atomic<int> predicts{0}, predicts_differing{0};
  std::vector<grpc::Status> predict_failures;
  std::thread predictor([&] {
    auto stub = s.NewStub();
    // Bounded: stops when the plans are done or after 2000 calls.
    for (int n = 0; n < 2000 && !plans_done.load(); ++n) {
      grpc::ClientContext ctx;
      SetDeadlineMs(&ctx, 10000);
      v1::PredictResponse response;
      const grpc::Status status = stub->Predict(&ctx, predict, &response);
      ++predicts;
      if (!status.ok()) {
        predict_failures.push_back(status);
      } else if (!MessageDifferencer::Equals(response, predict_alone)) {
        ++predicts_differing;
      }
    }
  });

  std::vector<std::thread> planners_threads;
  std::vector<grpc::Status> statuses(8);
  std::vector<v1::PlanResponse> responses(8);
  for (int i = 0; i < 8; ++i) {
    planners_threads.emplace_back([&, i] {
      statuses[i] = PlanOrStream(s.NewStub().get(), requests[i], i % 2 == 1, &responses[i]);
    });
  }
  for (std::thread& t : planners_threads) t.join();
  plans_done = true;
  predictor.join();

  EXPECT_GT(predicts.load(), 0);
  EXPECT_TRUE(predict_failures.empty())
      << predict_failures.size() << " of " << predicts.load() << " Predict calls failed, first "
      << predict_failures.front().error_code() << " " << predict_failures.front().error_message();
  EXPECT_EQ(predicts_differing.load(), 0) << "of " << predicts.load();
  auto stub = s.NewStub();
  for (int i = 0; i < 8; ++i) {
    SCOPED_TRACE(::testing::Message() << "plan " << i << " " << requests[i].planner());
    ASSERT_TRUE(statuses[i].ok()) << statuses[i].error_code() << " " << statuses[i].error_message();
    EXPECT_NE(responses[i].outcome(), v1::OUTCOME_UNSPECIFIED);
    EXPECT_EQ(responses[i].statistics().iterations(), 600u);
    v1::PlanResponse alone;
    const grpc::Status status = PlanOrStream(stub.get(), requests[i], false, &alone);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ExpectSameResult(responses[i], alone);
  }
  EXPECT_EQ(s.server().metrics().inflight_plans().Value(), 0);
}

}  // namespace
}  // namespace lcplan::server
