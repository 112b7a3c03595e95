// The request-path fuzz harness, shared by the libFuzzer target, its corpus replay and the seed
// writer: two in-process lcplan-servers on 127.0.0.1 (first_order and second_order, each on the
// small bundled map), and the input format.
//
// Input: byte 0 picks the RPC (0 Plan, 1 PlanStream, 2 Predict, modulo 3); the rest is a
// serialized PlanRequest (Plan, PlanStream) or PredictRequest (Predict). The request goes to the
// server whose model it names (any other name: the second_order one, which answers NOT_FOUND).
// Plans are capped to kMaxIterations iterations and kMaxBudgetMs so that each input takes
// milliseconds; everything else is left as the bytes say.
#ifndef LCPLAN_TESTS_FUZZ_SERVER_REQUEST_PATH_H_
#define LCPLAN_TESTS_FUZZ_SERVER_REQUEST_PATH_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "lcplan/v1/planner.pb.h"

namespace lcplan::fuzz {

inline constexpr std::uint64_t kMaxIterations = 40;
inline constexpr double kMaxBudgetMs = 20.0;
enum class Rpc : std::uint8_t { kPlan = 0, kPlanStream = 1, kPredict = 2 };

// Sends one input through the servers (started on first use) and checks the answer; aborts on a
// status code the RPC must never return or an inconsistent answer. Not thread-safe: one input at
// a time.
void RunInput(const std::uint8_t* data, std::size_t size);

// Stops the servers, if started, and joins their threads (the next input starts them again). A
// program that returns from main calls it first: static destructors must not run while a worker
// thread that wrote the objects they free is still alive. libFuzzer never returns and never calls
// it.
void StopServers();

// Encodes an input of the format above.
std::string EncodeInput(Rpc rpc, const google::protobuf::Message& request);

}  // namespace lcplan::fuzz

#endif  // LCPLAN_TESTS_FUZZ_SERVER_REQUEST_PATH_H_
