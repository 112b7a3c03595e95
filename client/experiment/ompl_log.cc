#include "client/experiment/ompl_log.h"

#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

namespace lcplan::client::experiment {
namespace {

using Json = nlohmann::json;

// OMPL 1.5.2's ompl::base::PlannerStatus::StatusType, in enum order, as asString() spells them.
constexpr const char* kStatusNames[] = {
    "Unknown status",         "Invalid start", "Invalid goal",
    "Unrecognized goal type", "Timeout",       "Approximate solution",
    "Exact solution",         "Crash",         "Abort"};

int StatusOf(const std::string& outcome) {
  if (outcome == "exact_solution") return 6;
  if (outcome == "approximate_solution") return 5;
  if (outcome == "no_solution") return 4;
  if (outcome == "start_invalid") return 1;
  if (outcome == "goal_invalid") return 2;
  if (outcome == "cancelled") return 8;
  return 0;
}

std::string Num(const Json& j) {
  if (j.is_null()) return "";
  if (j.is_boolean()) return j.get<bool>() ? "1" : "0";
  return j.dump();
}

bool WriteOne(const std::string& path, const ExperimentConfig& config, const std::string& robot,
              const std::string& map, const std::vector<const Json*>& runs) {
  std::ofstream out(path);
  if (!out) return false;
  out.precision(17);
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  // Planner labels in config order.
  std::vector<std::string> labels;
  for (const PlannerSpec& p : config.planners) {
    for (uint32_t b : p.blossom) labels.push_back(PlannerLabel(p.name, b));
  }
  double total_s = 0.0;
  for (const Json* r : runs) total_s += (*r)["elapsed_s"].get<double>();
  out << "OMPL version 1.5.2\n";
  out << "Experiment lcplan_" << config.name << "_" << map << "_" << robot << "\n";
  out << "2 experiment properties\n";
  out << "problems INTEGER = " << config.problems.at(map).size() << "\n";
  out << "seeds INTEGER = " << config.seeds.size() << "\n";
  out << "Running on " << host << "\n";
  out << "Starting at " << date << "\n";
  out << "<<<|\nlcplan experiment " << config.name << " map " << map << " robot " << robot
      << " budget_ms " << config.budget_ms << "\n|>>>\n";
  out << "<<<|\nrun through the lcplan.v1.Planner service\n|>>>\n";
  out << config.seeds.front() << " is the random seed\n";
  out << config.budget_ms / 1000.0 << " seconds per run\n";
  out << "4096 MB per run\n";
  out << config.problems.at(map).size() * config.seeds.size() << " runs per planner\n";
  out << total_s << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const char* s : kStatusNames) out << '|' << s;
  out << "\n" << labels.size() << " planners\n";
  for (const std::string& label : labels) {
    std::vector<const Json*> mine;
    for (const Json* r : runs) {
      if (PlannerLabel((*r)["planner"].get<std::string>(), (*r)["blossom"].get<uint32_t>()) ==
          label)
        mine.push_back(r);
    }
    out << label << "\n0 common properties\n";
    static const char* const kProps[] = {"approximate solution BOOLEAN",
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
    out << std::size(kProps) << " properties for each run\n";
    for (const char* name : kProps) out << name << "\n";
    out << mine.size() << " runs\n";
    for (const Json* rp : mine) {
      const Json& r = *rp;
      const std::string outcome = r["outcome"];
      const bool has_path = !r["cost_s"].is_null();
      out << (outcome == "approximate_solution" ? 1 : 0) << "; "
          << (has_path ? (r["check"]["verdict"] == "valid" ? "1" : "0") : "") << "; "
          << Num(r["first_solution_iteration"]) << "; " << Num(r["first_solution_s"]) << "; "
          << Num(r["iterations"]) << "; " << Num(r["lower_bound_s"]) << "; " << Num(r["problem"])
          << "; " << Num(r["seed"]) << "; " << Num(r["cost_s"]) << "; "
          << (r["solved"].get<bool>() ? 1 : 0) << "; " << StatusOf(outcome) << "; "
          << Num(r["elapsed_s"]) << "; \n";
    }
    out << "2 progress properties for each run\nbest cost REAL\ntime REAL\n";
    out << mine.size() << " runs\n";
    for (const Json* r : mine) {
      for (const Json& c : (*r)["cost_trace"]) out << c[2].dump() << "," << c[0].dump() << ",;";
      out << "\n";
    }
    out << ".\n";
  }
  return static_cast<bool>(out);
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
      std::string file = path;
      if (!single) {
        const std::filesystem::path p(path);
        file = (p.parent_path() /
                (p.stem().string() + "_" + robot + "_" + map + p.extension().string()))
                   .string();
      }
      if (!WriteOne(file, config, robot, map, runs)) {
        *error = "cannot write " + file;
        return false;
      }
    }
  }
  return true;
}

}  // namespace lcplan::client::experiment
