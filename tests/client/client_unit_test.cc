// Unit tests of the client's pieces that need no server: JSON, statistics, targets, parsing.
#include <cmath>
#include <limits>

#include "client/channel.h"
#include "client/json.h"
#include "client/load.h"
#include "client/requests.h"
#include "client/stats.h"
#include "gtest/gtest.h"

namespace lcplan::client {
namespace {

TEST(JsonWriterTest, WritesNestedValues) {
  JsonWriter json;
  json.BeginObject()
      .Key("a")
      .Int(-3)
      .Key("b")
      .String("x\"y\n")
      .Key("c")
      .Numbers({0.5, 1e-3})
      .Key("d")
      .BeginArray()
      .BeginArray()
      .Uint(1)
      .EndArray()
      .Null()
      .EndArray()
      .Key("e")
      .Number(std::numeric_limits<double>::quiet_NaN())
      .Key("f")
      .Bool(true)
      .EndObject();
  EXPECT_EQ(json.str(),
            R"({"a":-3,"b":"x\"y\n","c":[0.5,0.001],"d":[[1],null],"e":null,"f":true})");
}

TEST(JsonWriterTest, NumbersRoundTrip) {
  JsonWriter json;
  json.BeginArray().Number(0.1).Number(1.0 / 3.0).Number(12345.678).EndArray();
  EXPECT_EQ(json.str(), "[0.1,0.3333333333333333,12345.678]");
}

TEST(StatsTest, PercentilesInterpolateLinearly) {
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i);
  const Summary s = Summarize(v);
  EXPECT_EQ(s.count, 1000u);
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 1000);
  EXPECT_DOUBLE_EQ(s.mean, 500.5);
  EXPECT_DOUBLE_EQ(s.p50, 500.5);
  EXPECT_DOUBLE_EQ(s.p90, 900.1);
  EXPECT_DOUBLE_EQ(s.p99, 990.01);
  EXPECT_DOUBLE_EQ(s.p999, 999.001);
  EXPECT_DOUBLE_EQ(Summarize({1, 2, 3, 4}).p50, 2.5);
  EXPECT_EQ(Summarize({}).count, 0u);
  EXPECT_EQ(Summarize({7}).p99, 7);
}

TEST(ChannelTest, TargetsFromServerLists) {
  std::string error;
  EXPECT_EQ(ChannelTarget("localhost:50051", &error), "localhost:50051");
  EXPECT_EQ(ChannelTarget("dns:///planner:50051", &error), "dns:///planner:50051");
  EXPECT_EQ(ChannelTarget("127.0.0.1:1,localhost:2", &error), "ipv4:127.0.0.1:1,127.0.0.1:2");
  EXPECT_EQ(ChannelTarget("[::1]:1,[::1]:2", &error), "ipv6:[::1]:1,[::1]:2");
  EXPECT_EQ(ChannelTarget("planner-a:1,planner-b:2", &error), "");
  EXPECT_NE(error.find("IP addresses"), std::string::npos);
  EXPECT_EQ(ChannelTarget("127.0.0.1:1,[::1]:2", &error), "");
  EXPECT_EQ(ChannelTarget("", &error), "");
}

TEST(RequestsTest, ParseNumbers) {
  std::vector<double> v;
  std::string error;
  ASSERT_TRUE(ParseNumbers("1,2.5,-0.25", "--start", &v, &error));
  EXPECT_EQ(v, (std::vector<double>{1, 2.5, -0.25}));
  ASSERT_TRUE(ParseNumbers("nan,1", "--start", &v, &error));
  EXPECT_TRUE(std::isnan(v[0]));
  EXPECT_FALSE(ParseNumbers("1,,2", "--start", &v, &error));
  EXPECT_FALSE(ParseNumbers("1,x", "--goal", &v, &error));
  EXPECT_NE(error.find("--goal"), std::string::npos);
}

TEST(RequestsTest, BuildPlanRequest) {
  PlanFlags f;
  f.map = "Berlin_1_512";
  f.model = "second_order";
  f.start = "1,2,0.5,0,0";
  f.goal = "10,20,1.5";
  f.budget_ms = 250;
  f.seed = 9;
  f.params = {"add_random_control=true"};
  v1::PlanRequest r;
  std::string error;
  ASSERT_TRUE(BuildPlanRequest(f, &r, &error)) << error;
  EXPECT_EQ(r.start().values_size(), 5);
  EXPECT_EQ(r.goal().x_m(), 10);
  EXPECT_TRUE(r.goal().has_theta_rad());
  EXPECT_EQ(r.goal().tolerance_m(), 0.5);
  EXPECT_EQ(r.budget_ms(), 250);
  EXPECT_TRUE(r.has_seed());
  EXPECT_EQ(r.planner_params().at("add_random_control"), "true");
  f.params = {"broken"};
  EXPECT_FALSE(BuildPlanRequest(f, &r, &error));
  f.params = {};
  f.goal = "1";
  EXPECT_FALSE(BuildPlanRequest(f, &r, &error));
}

TEST(RequestsTest, StatusLineStartsWithTheCodeName) {
  EXPECT_EQ(StatusLine(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "start.x_m is NaN")),
            "INVALID_ARGUMENT: start.x_m is NaN");
  EXPECT_EQ(StatusLine(grpc::Status(grpc::StatusCode::UNAVAILABLE, "a\nb")), "UNAVAILABLE: a b");
  EXPECT_EQ(OutcomeShortName(v1::OUTCOME_EXACT_SOLUTION), "exact_solution");
}

TEST(LoadTest, OptionsAreBounded) {
  LoadOptions o;
  EXPECT_NE(CheckLoadOptions(o), "") << "neither count nor duration";
  o.count = 10;
  EXPECT_EQ(CheckLoadOptions(o), "");
  o.count = kMaxCount + 1;
  EXPECT_NE(CheckLoadOptions(o), "");
  o.count = 0;
  o.duration_s = 1e5;
  EXPECT_NE(CheckLoadOptions(o), "");
  o.duration_s = 1;
  o.concurrency = 0;
  EXPECT_NE(CheckLoadOptions(o), "");
  o.concurrency = 1;
  o.rpc = LoadRpc::kPlan;
  EXPECT_NE(CheckLoadOptions(o), "") << "plans need a request";
}

}  // namespace
}  // namespace lcplan::client
