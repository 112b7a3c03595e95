// PlanRequest.sample_period_s end to end through a real server on 127.0.0.1: the samples of the
// answer (Plan and PlanStream) re-propagate bit for bit from the trajectory, their times are exact
// multiples of the period, the last is the last state; bad periods and the per-answer cap are
// INVALID_ARGUMENT naming the field; without the option the trajectory is what it was.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "server/convert.h"
#include "tests/support/loopback_server.h"
#include "tests/support/timing.h"

namespace lcplan::server {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<LoopbackServer> StartServer(ServerOptions options) {
  options.log_requests = false;
  options.max_inflight = 2;
  auto s = LoopbackServer::Start(DefaultArtifacts(LCPLAN_SOURCE_DIR, LCPLAN_BINARY_DIR), options);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *std::move(s) : nullptr;
}

grpc::Status Plan(LoopbackServer& server, const v1::PlanRequest& request,
                  v1::PlanResponse* response) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  return server.NewStub()->Plan(&ctx, request, response);
}

// Every promise of planner.proto about Trajectory.samples, checked from the wire format.
void ExpectSamplesOf(const v1::Trajectory& t, double period_s, const dynamics::Robot& robot) {
  ASSERT_GT(t.controls_size(), 0);
  const int m = static_cast<int>(std::lround(period_s / t.step_s()));
  std::vector<dynamics::State> states;
  for (const v1::State& s : t.states()) states.push_back(*StateFromProto(s, robot, "state"));
  std::vector<int> steps;
  std::int64_t total = 0;
  for (double d : t.durations_s()) {
    steps.push_back(static_cast<int>(std::lround(d / t.step_s())));
    total += steps.back();
  }
  const bool ends_on_period = total % m == 0;
  ASSERT_EQ(t.samples_size(), total / m + (ends_on_period ? 1 : 2));
  for (int k = 0; k < t.samples_size(); ++k) {
    const bool last = k + 1 == t.samples_size();
    const std::int64_t step = last ? total : static_cast<std::int64_t>(k) * m;
    EXPECT_EQ(t.samples(k).time_s(), last && !ends_on_period
                                         ? static_cast<double>(total) * t.step_s()
                                         : static_cast<double>(k) * period_s)
        << k;
    std::int64_t before = 0;
    int i = 0;
    while (i + 1 < t.controls_size() && before + steps[i] <= step) before += steps[i++];
    const dynamics::State expected =
        robot.Propagate(states[i], {t.controls(i).values(0), t.controls(i).values(1)},
                        static_cast<int>(step - before));
    const dynamics::State got = *StateFromProto(t.samples(k).state(), robot, "sample");
    EXPECT_TRUE(got.x == expected.x && got.y == expected.y && got.theta == expected.theta &&
                got.v_left == expected.v_left && got.v_right == expected.v_right)
        << "sample " << k << " differs from the re-propagation";
  }
  // The last sample is the last state, value for value.
  const auto& end = t.samples(t.samples_size() - 1).state().values();
  const auto& final_state = t.states(t.states_size() - 1).values();
  ASSERT_EQ(end.size(), final_state.size());
  for (int j = 0; j < end.size(); ++j) EXPECT_EQ(end[j], final_state[j]);
}

class SamplesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = StartServer(ServerOptions()).release();
    if (server_ != nullptr) {
      problems_ = new std::vector<plan::Problem>(server_->SolvableProblems(2, 7, 8.0));
    }
  }
  static void TearDownTestSuite() {
    delete server_;
    delete problems_;
    server_ = nullptr;
    problems_ = nullptr;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    ASSERT_EQ(problems_->size(), 2u);
  }
  v1::PlanRequest Request(int problem = 0) const {
    v1::PlanRequest r = server_->Request((*problems_)[problem], "dirt_ma", 2000, 5);
    r.set_stop_at_first_solution(true);
    return r;
  }

  static LoopbackServer* server_;
  static std::vector<plan::Problem>* problems_;
};
LoopbackServer* SamplesTest::server_ = nullptr;
std::vector<plan::Problem>* SamplesTest::problems_ = nullptr;

TEST_F(SamplesTest, PlanSamplesRePropagateBitForBitAtExactMultiples) {
  const dynamics::Robot robot = server_->World().robot;
  for (int problem = 0; problem < 2; ++problem) {
    for (double period_s : {0.1, 0.3, 0.5, 2.0}) {
      SCOPED_TRACE(::testing::Message() << "problem " << problem << " period " << period_s);
      v1::PlanRequest request = Request(problem);
      request.set_sample_period_s(period_s);
      v1::PlanResponse response;
      const grpc::Status status = Plan(*server_, request, &response);
      ASSERT_TRUE(status.ok()) << status.error_message();
      ExpectSamplesOf(response.trajectory(), period_s, robot);
    }
  }
}

TEST_F(SamplesTest, WithoutThePeriodTheTrajectoryIsUnchanged) {
  // An iteration cap and a budget it never reaches: DIRT is then deterministic (plan.h).
  v1::PlanRequest request = Request();
  request.set_stop_at_first_solution(false);
  request.set_max_iterations(400);
  request.set_budget_ms(60000);
  v1::PlanResponse plain, zero, sampled;
  ASSERT_TRUE(Plan(*server_, request, &plain).ok());
  request.set_sample_period_s(0.0);
  ASSERT_TRUE(Plan(*server_, request, &zero).ok());
  request.set_sample_period_s(0.5);
  ASSERT_TRUE(Plan(*server_, request, &sampled).ok());
  ASSERT_GT(plain.trajectory().controls_size(), 0);
  EXPECT_EQ(plain.trajectory().samples_size(), 0);
  EXPECT_EQ(zero.trajectory().SerializeAsString(), plain.trajectory().SerializeAsString());
  EXPECT_GT(sampled.trajectory().samples_size(), 0);
  sampled.mutable_trajectory()->clear_samples();
  EXPECT_EQ(sampled.trajectory().SerializeAsString(), plain.trajectory().SerializeAsString());
}

TEST_F(SamplesTest, StreamImprovementsAndTheFinalCarrySamples) {
  const dynamics::Robot robot = server_->World().robot;
  v1::PlanRequest request = Request();
  request.set_stop_at_first_solution(false);
  // Wall-clock: scaled by the slack factor (tests/support/timing.h), 1.5 s in the normal build.
  request.set_budget_ms(lcplan::testing::ThresholdMs(1500));
  request.set_sample_period_s(0.4);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto reader = server_->NewStub()->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  int improvements = 0, finals = 0;
  while (reader->Read(&progress)) {
    if (progress.has_improvement()) {
      ++improvements;
      ExpectSamplesOf(progress.improvement().trajectory(), 0.4, robot);
    } else if (progress.has_final()) {
      ++finals;
      ExpectSamplesOf(progress.final().trajectory(), 0.4, robot);
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_GE(improvements, 1);
  EXPECT_EQ(finals, 1);
}

TEST_F(SamplesTest, BadPeriodsAreInvalidArgumentNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double period_s : {-0.5, 0.05, 0.15, 0.25000001, 60.1, 1e9, nan, inf}) {
    SCOPED_TRACE(period_s);
    v1::PlanRequest request = Request();
    request.set_sample_period_s(period_s);
    v1::PlanResponse response;
    const grpc::Status status = Plan(*server_, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("sample_period_s"));
  }
  // The bounds themselves are accepted.
  for (double period_s : {0.1, 60.0}) {
    v1::PlanRequest request = Request();
    request.set_sample_period_s(period_s);
    v1::PlanResponse response;
    EXPECT_TRUE(Plan(*server_, request, &response).ok()) << period_s;
  }
}

TEST(SamplesCapTest, AnAnswerPastTheCapIsInvalidArgumentNamingTheField) {
  ServerOptions options;
  options.max_samples = 6;
  std::unique_ptr<LoopbackServer> server = StartServer(options);
  ASSERT_NE(server, nullptr);
  const std::vector<plan::Problem> problems = server->SolvableProblems(1, 7, 8.0);
  ASSERT_EQ(problems.size(), 1u);
  v1::PlanRequest request = server->Request(problems[0], "dirt_ma", 2000, 5);
  request.set_stop_at_first_solution(true);
  // Find the trajectory's length first, then ask for one sample more than the cap allows.
  v1::PlanResponse response;
  ASSERT_TRUE(Plan(*server, request, &response).ok());
  const double cost_s = response.statistics().cost_s();
  ASSERT_GT(cost_s, 1.0);
  request.set_sample_period_s(0.1);
  const grpc::Status status = Plan(*server, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("sample_period_s"));
  EXPECT_THAT(status.error_message(), HasSubstr("more than the 6"));
  // A period that gives at most 6 samples (the start, 4 more, the end) is answered.
  request.set_sample_period_s(std::ceil(cost_s / 4.0 / 0.1) * 0.1);
  v1::PlanResponse fitting;
  const grpc::Status ok = Plan(*server, request, &fitting);
  ASSERT_TRUE(ok.ok()) << ok.error_message();
  EXPECT_LE(fitting.trajectory().samples_size(), 6);
  EXPECT_GE(fitting.trajectory().samples_size(), 2);
  // On a stream no improvement past the cap is sent, and the final fails the same way.
  request.set_sample_period_s(0.1);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto reader = server->NewStub()->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  while (reader->Read(&progress)) {
    EXPECT_FALSE(progress.has_final());
    if (progress.has_improvement()) {
      EXPECT_LE(progress.improvement().trajectory().samples_size(), 6);
    }
  }
  const grpc::Status stream_status = reader->Finish();
  EXPECT_EQ(stream_status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(stream_status.error_message(), HasSubstr("sample_period_s"));
}

}  // namespace
}  // namespace lcplan::server
