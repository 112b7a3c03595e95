// Concurrency: 8 plans at once plus a stream of Predict calls, all on one in-process server.
// Run under ThreadSanitizer with LCPLAN_SANITIZE=thread.
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "gtest/gtest.h"
#include "server/convert.h"
#include "tests/support/loopback_server.h"

#if defined(__SANITIZE_THREAD__)
// gRPC, Abseil and Protobuf come precompiled from Debian, without TSan instrumentation: the
// synchronisation inside them (absl::Mutex on futexes, gpr atomics, completion queues) is
// invisible to TSan, so every hand-over of a call, reactor or message between threads that gRPC
// orders shows as a race (~870 reports per run, e.g. a stream reactor built on one gRPC thread
// and deleted in OnDone on another). Reports with a frame in those libraries are suppressed.
// Limitation: this also hides races in lcplan code whose stack runs through gRPC (reactions);
// races between lcplan's own threads outside gRPC stacks (worker pool, planner, client) still
// show and fail the test.
extern "C" const char* __tsan_default_suppressions() {
  return "called_from_lib:libgrpc.so.29\n"
         "called_from_lib:libgpr.so.29\n"
         "called_from_lib:libgrpc++.so.1.51\n"
         "called_from_lib:libprotobuf.so.32\n"
         "race:libgrpc.so.29\n"
         "race:libgpr.so.29\n"
         "race:libgrpc++.so.1.51\n"
         "race:libgrpc++_reflection.so.1.51\n"
         "race:libprotobuf.so.32\n"
         "race:libabsl_\n"
         "deadlock:libabsl_\n";
}
#endif

namespace lcplan::server {
namespace {

void SetDeadlineMs(grpc::ClientContext* ctx, double ms) {
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::microseconds(static_cast<int64_t>(ms * 1e3)));
}

TEST(ServerConcurrencyTest, EightPlansAndAPredictStream) {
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

  std::atomic<bool> plans_done{false};
  std::atomic<int> predicts_ok{0};
  std::thread predictor([&] {
    auto stub = s.NewStub();
    v1::PredictRequest request;
    request.set_model(s.model());
    for (int i = 0; i < 16; ++i) {
      v1::PredictQuery* q = request.add_queries();
      StateToProto(problems[i % 8].start, world.robot, q->mutable_state());
      dynamics::State w = problems[i % 8].start;
      w.x += 1.0;
      StateToProto(w, world.robot, q->mutable_waypoint());
    }
    // Bounded: stops when the plans are done or after 2000 calls.
    for (int n = 0; n < 2000 && !plans_done.load(); ++n) {
      grpc::ClientContext ctx;
      SetDeadlineMs(&ctx, 10000);
      v1::PredictResponse response;
      if (stub->Predict(&ctx, request, &response).ok() && response.predictions_size() == 16) {
        ++predicts_ok;
      }
    }
  });

  const char* planners[] = {"dirt_ma", "dirt_lc", "dirt_rand", "sst"};
  std::vector<std::thread> planners_threads;
  std::vector<grpc::Status> statuses(8);
  std::vector<v1::PlanResponse> responses(8);
  for (int i = 0; i < 8; ++i) {
    planners_threads.emplace_back([&, i] {
      auto stub = s.NewStub();
      v1::PlanRequest request = s.Request(problems[i], planners[i % 4], 400, 100 + i);
      grpc::ClientContext ctx;
      SetDeadlineMs(&ctx, 60000);
      if (i % 2 == 0) {
        statuses[i] = stub->Plan(&ctx, request, &responses[i]);
        return;
      }
      auto reader = stub->PlanStream(&ctx, request);
      v1::PlanProgress progress;
      while (reader->Read(&progress)) {
        if (progress.has_final()) responses[i] = progress.final();
      }
      statuses[i] = reader->Finish();
    });
  }
  for (std::thread& t : planners_threads) t.join();
  plans_done = true;
  predictor.join();

  for (int i = 0; i < 8; ++i) {
    ASSERT_TRUE(statuses[i].ok()) << i << ": " << statuses[i].error_message();
    EXPECT_NE(responses[i].outcome(), v1::OUTCOME_UNSPECIFIED) << i;
    EXPECT_NE(responses[i].outcome(), v1::OUTCOME_START_INVALID) << i;
    EXPECT_GT(responses[i].statistics().iterations(), 0u) << i;
  }
  EXPECT_GT(predicts_ok.load(), 0);
  EXPECT_EQ(s.server().metrics().inflight_plans().Value(), 0);
}

}  // namespace
}  // namespace lcplan::server
