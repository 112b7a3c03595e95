#include "client/experiment/ompl_log.h"

#include "lcplan/ompl_log/ompl_log.h"

namespace lcplan::client::experiment {
namespace {

using Json = nlohmann::json;

// A number, integer or boolean of a runs.jsonl line as a log value ("" for null).
std::string Value(const Json& j) {
  if (j.is_null()) return "";
  if (j.is_boolean()) return ompl_log::Bool(j.get<bool>());
  if (j.is_number_float()) return ompl_log::Number(j.get<double>());
  return j.dump();
}

// One run's values, in the order of kRunProperties.
std::vector<std::string> RunValues(const Json& r) {
  const std::string outcome = r["outcome"];
  const bool has_path = !r["cost_s"].is_null();
  return {ompl_log::Bool(outcome == "approximate_solution"),
          has_path ? ompl_log::Bool(r["check"]["verdict"] == "valid") : "",
          Value(r["first_solution_iteration"]),
          Value(r["first_solution_s"]),
          Value(r["iterations"]),
          Value(r["lower_bound_s"]),
          Value(r["problem"]),
          Value(r["seed"]),
          Value(r["cost_s"]),
          ompl_log::Bool(r["solved"].get<bool>()),
          std::to_string(ompl_log::StatusOf(outcome)),
          Value(r["elapsed_s"])};
}

ompl_log::Log MakeLog(const ExperimentConfig& config, const std::string& robot,
                      const std::string& map, const std::vector<const Json*>& runs) {
  ompl_log::Log log;
  const std::size_t problems = config.problems.at(map).size();
  log.experiment = "lcplan_" + config.name + "_" + map + "_" + robot;
  log.experiment_properties = {"problems INTEGER = " + std::to_string(problems),
                               "seeds INTEGER = " + std::to_string(config.seeds.size())};
  log.host = ompl_log::HostName();
  log.start_date = ompl_log::UtcNow();
  log.setup = "lcplan experiment " + config.name + " map " + map + " robot " + robot +
              " budget_ms " + ompl_log::Number(config.budget_ms);
  log.machine = "run through the lcplan.v1.Planner service";
  log.random_seed = config.seeds.front();
  log.time_limit_s = config.budget_ms / 1000.0;
  log.runs_per_planner = problems * config.seeds.size();
  for (const Json* r : runs) log.total_s += (*r)["elapsed_s"].get<double>();
  log.run_properties = {"approximate solution BOOLEAN",
                        "correct solution BOOLEAN",
                        "first solution iterations INTEGER",
                        "first solution time REAL",
                        "iterations INTEGER",
                        "lower bound REAL",
                        "problem INTEGER",
                        "seed INTEGER",
                        "solution length REAL",
                        "solved BOOLEAN",
                        "status ENUM",
                        "time REAL"};
  // Planner labels in config order.
  for (const PlannerSpec& p : config.planners) {
    for (uint32_t b : p.blossom) {
      ompl_log::Planner planner;
      planner.name = PlannerLabel(p.name, b);
      for (const Json* rp : runs) {
        const Json& r = *rp;
        if (PlannerLabel(r["planner"].get<std::string>(), r["blossom"].get<uint32_t>()) !=
            planner.name) {
          continue;
        }
        planner.runs.push_back(RunValues(r));
        // cost_trace entries are [time_s, iteration, cost_s].
        std::vector<std::pair<double, double>> progress;
        for (const Json& c : r["cost_trace"]) {
          progress.emplace_back(c[2].get<double>(), c[0].get<double>());
        }
        planner.progress.push_back(std::move(progress));
      }
      log.planners.push_back(std::move(planner));
    }
  }
  return log;
}

}  // namespace

std::string PlannerLabel(const std::string& planner, uint32_t blossom) {
  return blossom == 0 ? planner : planner + "_b" + std::to_string(blossom);
}

bool WriteOmplLogs(const std::string& path, const ExperimentConfig& config,
                   const std::vector<Json>& results, std::string* error) {
  const bool single = config.robots.size() == 1 && config.maps.size() == 1;
  for (const std::string& robot : config.robots) {
    for (const std::string& map : config.maps) {
      std::vector<const Json*> runs;
      for (const Json& r : results) {
        if (r["robot"] == robot && r["map"] == map) runs.push_back(&r);
      }
      const std::string file = ompl_log::PathFor(path, single, robot + "_" + map);
      if (absl::Status s = ompl_log::Write(file, MakeLog(config, robot, map, runs)); !s.ok()) {
        *error = std::string(s.message());
        return false;
      }
    }
  }
  return true;
}

}  // namespace lcplan::client::experiment
