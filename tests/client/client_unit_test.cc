// Unit tests of the client's pieces that need no server: JSON, statistics, targets, parsing.
#include <cmath>
#include <limits>

#include "client/channel.h"
#include "client/json.h"
#include "client/load.h"
#include "client/requests.h"
#include "client/stats.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"

namespace lcplan::client {
namespace {

// Quotes, backslashes, every kind of control character (NUL included) and non-ASCII UTF-8.
const std::string kAwkward = std::string("a \"quoted\" \\ back\\slash\n\r\t\b\f\x01\x1f") +
                             std::string(1, '\0') + "nul caf\xc3\xa9 /slash";

// The keys in printed order (ordered_json keeps it; nlohmann::json would sort them).
std::vector<std::string> Keys(const nlohmann::ordered_json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
}

// One line of output, parsed.
nlohmann::ordered_json Parse(const std::string& line) {
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  return nlohmann::ordered_json::parse(line);
}

TEST(JsonTest, HealthRoundTripsAwkwardNames) {
  const auto j = Parse(HealthJson(kAwkward, "SERVING"));
  EXPECT_EQ(j.at("service"), kAwkward);
  EXPECT_EQ(j.at("status"), "SERVING");
  EXPECT_EQ(j.size(), 2u);
}

TEST(JsonTest, MapsKeepTheDocumentedFieldsAndNumbers) {
  v1::ListMapsResponse response;
  v1::MapInfo* m = response.add_maps();
  m->set_name(kAwkward);
  m->set_width_cells(512);
  m->set_resolution_m(0.1);
  m->set_free_cells(uint64_t{1} << 40);
  const auto j = Parse(MapsJson(response));
  ASSERT_EQ(j.at("maps").size(), 1u);
  const auto& map = j["maps"][0];
  EXPECT_EQ(map.at("name"), kAwkward);
  EXPECT_EQ(map.at("width_cells"), 512);
  EXPECT_EQ(map.at("resolution_m"), 0.1);
  ASSERT_TRUE(map.at("free_cells").is_number_unsigned());
  EXPECT_EQ(map.at("free_cells").get<uint64_t>(), uint64_t{1} << 40);
  const std::vector<std::string> keys = {
      "name",       "width_cells", "height_cells", "resolution_m",      "width_m",
      "height_m",   "radius_m",    "free_cells",   "medial_axis_nodes", "medial_axis_edges",
      "origin_x_m", "origin_y_m"};
  EXPECT_EQ(Keys(map), keys);
}

TEST(JsonTest, ModelsGoThroughTheProtoPrinterWithProtoFieldNames) {
  v1::ListModelsResponse response;
  v1::ModelInfo* m = response.add_models();
  m->set_name(kAwkward);
  m->set_system("second_order");
  m->add_state_names(kAwkward + "x");
  m->add_control_min(-0.2);
  m->set_track_width_m(0.6);
  m->set_parameters(1234);
  const std::string line = ModelsJson(response);
  EXPECT_NE(line.find("\"track_width_m\":0.6"), std::string::npos) << line;
  const auto j = Parse(line);
  const auto& model = j.at("models").at(0);
  EXPECT_EQ(model.at("name"), kAwkward);
  EXPECT_EQ(model.at("state_names"), nlohmann::ordered_json::array({kAwkward + "x"}));
  EXPECT_EQ(model.at("control_names"), nlohmann::ordered_json::array());
  EXPECT_EQ(model.at("control_min"), nlohmann::ordered_json::array({-0.2}));
  EXPECT_EQ(model.at("parameters"), 1234);
  EXPECT_EQ(model.at("validation_loss"), 0);  // defaults are printed too
  const std::vector<std::string> keys = {"name",
                                         "system",
                                         "state_names",
                                         "control_names",
                                         "control_min",
                                         "control_max",
                                         "track_width_m",
                                         "wheel_speed_max_mps",
                                         "step_s",
                                         "t_min_s",
                                         "t_max_s",
                                         "parameters",
                                         "validation_loss",
                                         "footprint_radius_m",
                                         "robot_name"};
  EXPECT_EQ(Keys(model), keys);
}

v1::PlanResponse AwkwardPlan() {
  v1::PlanResponse r;
  r.set_request_id(kAwkward);
  r.set_message(kAwkward + " message");
  r.set_outcome(v1::OUTCOME_EXACT_SOLUTION);
  r.set_seed(uint64_t{1} << 63);
  v1::PlanStatistics* st = r.mutable_statistics();
  st->set_iterations(77);
  st->set_cost_s(std::numeric_limits<double>::quiet_NaN());
  st->set_first_solution_iteration(5);
  v1::CostSample* c = st->add_cost_trace();
  c->set_time_s(0.25);
  c->set_iteration(5);
  c->set_cost_s(12.5);
  v1::Trajectory* t = r.mutable_trajectory();
  t->add_states()->add_values(1.5);
  t->add_states()->add_values(2.5);
  t->add_controls()->add_values(0.1);
  t->add_durations_s(0.3);
  t->set_step_s(0.1);
  return r;
}

TEST(JsonTest, PlanRoundTripsAwkwardStringsWithTheDocumentedFields) {
  const auto j = Parse(PlanJson(AwkwardPlan(), 12.5));
  EXPECT_EQ(j.at("request_id"), kAwkward);
  EXPECT_EQ(j.at("message"), kAwkward + " message");
  EXPECT_EQ(j.at("outcome"), "exact_solution");
  EXPECT_EQ(j.at("seed").get<uint64_t>(), uint64_t{1} << 63);
  EXPECT_TRUE(j.at("cost_s").is_null());            // NaN
  EXPECT_TRUE(j.at("first_solution_s").is_null());  // unset
  EXPECT_EQ(j.at("first_solution_iteration"), 5);
  EXPECT_EQ(j.at("cost_trace"), nlohmann::ordered_json::parse("[[0.25,5,12.5]]"));
  EXPECT_EQ(j.at("trajectory"),
            nlohmann::ordered_json::parse(
                R"({"states":[[1.5],[2.5]],"controls":[[0.1]],"durations_s":[0.3],"step_s":0.1})"));
  EXPECT_EQ(j.at("latency_ms"), 12.5);
  const std::vector<std::string> keys = {"request_id",
                                         "outcome",
                                         "message",
                                         "seed",
                                         "cost_s",
                                         "iterations",
                                         "tree_size",
                                         "first_solution_s",
                                         "first_solution_iteration",
                                         "elapsed_s",
                                         "effective_budget_ms",
                                         "goal_distance_m",
                                         "straight_line_bound_s",
                                         "lower_bound_s",
                                         "refinement",
                                         "cost_trace",
                                         "trajectory",
                                         "latency_ms"};
  EXPECT_EQ(Keys(j), keys);
}

TEST(JsonTest, StreamLinesRoundTripAwkwardStrings) {
  v1::Improvement imp;
  imp.mutable_sample()->set_time_s(0.5);
  imp.mutable_sample()->set_iteration(9);
  imp.mutable_sample()->set_cost_s(30);
  *imp.mutable_trajectory() = AwkwardPlan().trajectory();
  auto j = Parse(ImprovementJson(imp, 7.0));
  EXPECT_EQ(Keys(j), (std::vector<std::string>{"type", "time_s", "iteration", "cost_s",
                                               "received_ms", "trajectory"}));
  EXPECT_EQ(j.at("type"), "improvement");
  EXPECT_EQ(j.at("iteration"), 9);
  j = Parse(FinalJson(AwkwardPlan(), 8.0));
  EXPECT_EQ(j.at("type"), "final");
  EXPECT_EQ(j.at("request_id"), kAwkward);
  EXPECT_EQ(j.at("latency_ms"), 8.0);
  EXPECT_EQ(Keys(j).front(), "type");
  EXPECT_EQ(Keys(j).back(), "latency_ms");
}

TEST(JsonTest, PredictionsAreNumberLists) {
  v1::PredictResponse response;
  v1::Prediction* p = response.add_predictions();
  p->mutable_control()->add_values(0.1);
  p->mutable_control()->add_values(-0.2);
  p->set_duration_s(1.5);
  p->mutable_reached()->add_values(3);
  p->set_heading_error_rad(std::numeric_limits<double>::infinity());
  const auto j = Parse(PredictJson(response));
  const auto& one = j.at("predictions").at(0);
  EXPECT_EQ(Keys(one), (std::vector<std::string>{"control", "duration_s", "reached",
                                                 "position_error_m", "heading_error_rad"}));
  EXPECT_EQ(one.at("control"), nlohmann::ordered_json::parse("[0.1,-0.2]"));
  EXPECT_EQ(one.at("reached"), nlohmann::ordered_json::parse("[3]"));
  EXPECT_TRUE(one.at("heading_error_rad").is_null());
}

TEST(JsonTest, LoadReportRoundTripsAwkwardErrorMessages) {
  LoadReport report;
  report.count = 3;
  report.codes["OK"] = 1;
  report.codes["INTERNAL"] = 2;
  report.errors["INTERNAL: " + kAwkward] = 2;
  report.plans = true;
  report.solved_share = 0.5;
  report.cost_s = Summarize({1, 2, 3});
  const auto j = Parse(LoadReportJson(report));
  EXPECT_EQ(j.at("count"), 3);
  EXPECT_EQ(j.at("codes").at("INTERNAL"), 2);
  EXPECT_EQ(j.at("errors").at("INTERNAL: " + kAwkward), 2);
  EXPECT_EQ(j.at("cost_s").at("count"), 3);
  EXPECT_EQ(j.at("cost_s").at("p50"), 2);
  const std::vector<std::string> keys = {
      "count",        "elapsed_s", "rps",       "min_ms",
      "mean_ms",      "p50_ms",    "p90_ms",    "p95_ms",
      "p99_ms",       "p999_ms",   "max_ms",    "codes",
      "errors",       "retries",   "failed",    "channel_max_attempts",
      "solved_share", "cost_s",    "iterations"};
  EXPECT_EQ(Keys(j), keys);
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
  EXPECT_EQ(ChannelTarget("localhost:50051", &error), "ipv4:127.0.0.1:50051");
  EXPECT_EQ(ChannelTarget("planner:50051", &error), "planner:50051");
  EXPECT_EQ(ChannelTarget("dns:///planner:50051", &error), "dns:///planner:50051");
  EXPECT_EQ(ChannelTarget("127.0.0.1:1,localhost:2", &error), "ipv4:127.0.0.1:1,127.0.0.1:2");
  EXPECT_EQ(ChannelTarget("[::1]:1,[::1]:2", &error), "ipv6:[::1]:1,[::1]:2");
  EXPECT_EQ(ChannelTarget("planner-a:1,planner-b:2", &error), "");
  EXPECT_NE(error.find("IP addresses"), std::string::npos);
  EXPECT_EQ(ChannelTarget("127.0.0.1:1,[::1]:2", &error), "");
  EXPECT_EQ(ChannelTarget("", &error), "");
}

// The hint after a refusal that looks like a TLS mismatch, and none for other failures.
TEST(ChannelTest, ConnectionHintOnlyForWhatLooksLikeATlsMismatch) {
  const grpc::Status closed(grpc::StatusCode::UNAVAILABLE,
                            "failed to connect to all addresses; last error: UNAVAILABLE: "
                            "ipv4:127.0.0.1:5: Socket closed");
  const grpc::Status handshake(grpc::StatusCode::UNAVAILABLE,
                               "last error: UNKNOWN: ipv4:127.0.0.1:5: Ssl handshake failed: "
                               "SSL_ERROR_SSL: error:0A00010B:SSL routines::wrong version number");
  const grpc::Status refused(grpc::StatusCode::UNAVAILABLE,
                             "last error: UNKNOWN: ipv4:127.0.0.1:1: Failed to connect to remote "
                             "host: Connection refused");
  ChannelOptions plaintext, tls;
  tls.tls_ca = "ca.pem";
  EXPECT_EQ(ConnectionHint(closed, plaintext),
            "hint: the server may speak TLS: pass --tls-ca FILE (the PEM CA that signed its "
            "certificate)");
  EXPECT_NE(ConnectionHint(handshake, tls).find("the server may speak plaintext (drop --tls-ca)"),
            std::string::npos);
  EXPECT_NE(ConnectionHint(closed, tls).find("another CA than --tls-ca ca.pem"), std::string::npos);
  EXPECT_EQ(ConnectionHint(refused, plaintext), "");
  EXPECT_EQ(ConnectionHint(grpc::Status(grpc::StatusCode::INTERNAL, "Socket closed"), plaintext),
            "");
}

TEST(ChannelTest, ServiceConfigMaxAttemptsIsTheChannelsOwnRetries) {
  ChannelOptions o;
  EXPECT_EQ(ServiceConfigMaxAttempts(o), 5) << "deploy/service-config.json, built in";
  o.service_config = "none";
  EXPECT_EQ(ServiceConfigMaxAttempts(o), 1);
  o.service_config = "/no/such/file.json";
  EXPECT_EQ(ServiceConfigMaxAttempts(o), 1);
}

TEST(RequestsTest, DurationsAreRoundedToWhatMatters) {
  EXPECT_EQ(FormatSeconds(1.13254), "1.13 s");
  EXPECT_EQ(FormatSeconds(0.0008981), "0.898 ms");
  EXPECT_EQ(FormatSeconds(0.0452), "45.2 ms");
  EXPECT_EQ(FormatSeconds(12.345), "12.3 s");
  EXPECT_EQ(FormatSeconds(123.4), "123 s");
  EXPECT_EQ(FormatSeconds(0.99996), "1 s");
  EXPECT_EQ(FormatSeconds(0.0009996), "1 ms");
  EXPECT_EQ(FormatSeconds(std::nan("")), "-");
}

TEST(RequestsTest, ParseNumbers) {
  absl::StatusOr<std::vector<double>> v = ParseNumbers("1,2.5,-0.25", "--start");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, (std::vector<double>{1, 2.5, -0.25}));
  v = ParseNumbers("nan,1", "--start");
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(std::isnan((*v)[0]));
  EXPECT_FALSE(ParseNumbers("1,,2", "--start").ok());
  v = ParseNumbers("1,x", "--goal");
  EXPECT_FALSE(v.ok());
  EXPECT_NE(std::string(v.status().message()).find("--goal"), std::string::npos);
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
  absl::StatusOr<v1::PlanRequest> built = BuildPlanRequest(f);
  ASSERT_TRUE(built.ok()) << built.status().message();
  const v1::PlanRequest& r = *built;
  EXPECT_EQ(r.start().values_size(), 5);
  EXPECT_EQ(r.goal().x_m(), 10);
  EXPECT_TRUE(r.goal().has_theta_rad());
  EXPECT_EQ(r.goal().tolerance_m(), 0.5);
  EXPECT_EQ(r.budget_ms(), 250);
  EXPECT_TRUE(r.has_seed());
  EXPECT_EQ(r.planner_params().at("add_random_control"), "true");
  f.params = {"broken"};
  EXPECT_FALSE(BuildPlanRequest(f).ok());
  f.params = {};
  f.goal = "1";
  EXPECT_FALSE(BuildPlanRequest(f).ok());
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
  o.max_attempts = 0;
  EXPECT_NE(CheckLoadOptions(o), "");
  o.max_attempts = kMaxAttempts + 1;
  EXPECT_NE(CheckLoadOptions(o), "");
  o.max_attempts = kMaxAttempts;
  EXPECT_EQ(CheckLoadOptions(o), "");
  o.rpc = LoadRpc::kPlan;
  EXPECT_NE(CheckLoadOptions(o), "") << "plans need a request";
}

}  // namespace
}  // namespace lcplan::client
