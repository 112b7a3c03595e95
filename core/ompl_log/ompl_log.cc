#include "lcplan/ompl_log/ompl_log.h"

#include <unistd.h>

#include <charconv>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lcplan::ompl_log {

int StatusOf(std::string_view outcome) {
  if (outcome == "exact_solution") return 6;
  if (outcome == "approximate_solution") return 5;
  if (outcome == "no_solution") return 4;
  if (outcome == "start_invalid") return 1;
  if (outcome == "goal_invalid") return 2;
  if (outcome == "cancelled") return 8;
  return 0;
}

std::string Number(double value) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, r.ptr);
}

std::string HostName() {
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) != 0 || host[0] == '\0') return "unknown";
  return host;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", &utc);
  return date;
}

std::string Format(const Log& log) {
  std::ostringstream out;
  out << "OMPL version 1.5.2\n";
  out << "Experiment " << log.experiment << "\n";
  out << log.experiment_properties.size() << " experiment properties\n";
  for (const std::string& p : log.experiment_properties) out << p << "\n";
  out << "Running on " << log.host << "\n";
  out << "Starting at " << log.start_date << "\n";
  out << "<<<|\n" << log.setup << "\n|>>>\n";
  out << "<<<|\n" << log.machine << "\n|>>>\n";
  out << log.random_seed << " is the random seed\n";
  out << Number(log.time_limit_s) << " seconds per run\n";
  out << Number(log.memory_limit_mb) << " MB per run\n";
  out << log.runs_per_planner << " runs per planner\n";
  out << Number(log.total_s) << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (std::string_view s : kStatusNames) out << '|' << s;
  out << "\n" << log.planners.size() << " planners\n";
  for (const Planner& p : log.planners) {
    out << p.name << "\n" << p.common_properties.size() << " common properties\n";
    for (const std::string& c : p.common_properties) out << c << "\n";
    out << log.run_properties.size() << " properties for each run\n";
    for (const std::string& name : log.run_properties) out << name << "\n";
    out << p.runs.size() << " runs\n";
    for (const std::vector<std::string>& run : p.runs) {
      for (const std::string& v : run) out << v << "; ";
      out << "\n";
    }
    out << "2 progress properties for each run\nbest cost REAL\ntime REAL\n";
    out << p.progress.size() << " runs\n";
    for (const auto& samples : p.progress) {
      for (const auto& [cost, time_s] : samples)
        out << Number(cost) << "," << Number(time_s) << ",;";
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

absl::Status Write(const std::string& path, const Log& log) {
  std::ofstream out(path);
  out << Format(log);
  out.close();
  if (!out) return absl::InternalError("cannot write the OMPL benchmark log " + path);
  return absl::OkStatus();
}

std::string PathFor(const std::string& path, bool single, const std::string& suffix) {
  if (single) return path;
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "_" + suffix + p.extension().string())).string();
}

}  // namespace lcplan::ompl_log
