// An experiment's runs as OMPL benchmark logs (written by lcplan/ompl_log, the writer
// lcplan-plan-bench uses too), as ompl_benchmark_statistics reads them into a Planner Arena
// database: one experiment per robot and map, one "planner" per planner and blossom size
// ("dirt_ma_b8", "sst"), one run per problem and seed, with a progress section (best cost over
// time) from the cost trace.
#ifndef LCPLAN_CLIENT_EXPERIMENT_OMPL_LOG_H_
#define LCPLAN_CLIENT_EXPERIMENT_OMPL_LOG_H_

#include <string>
#include <vector>

#include "client/experiment/config.h"
#include "nlohmann/json.hpp"

namespace lcplan::client::experiment {

// "dirt_ma_b8" for a planner with a blossom size, "sst" without.
std::string PlannerLabel(const std::string& planner, uint32_t blossom);

// Writes the logs of `results` (runs.jsonl lines): to `path` itself when the config has one
// robot and one map, else to <stem>_<robot>_<map><ext> beside it. False with *error on I/O.
bool WriteOmplLogs(const std::string& path, const ExperimentConfig& config,
                   const std::vector<nlohmann::json>& results, std::string* error);

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_OMPL_LOG_H_
