// The client's subcommands, callable from main.cc and from tests. Each returns the process exit
// code: 0 success, 1 an RPC failed (one stderr line "CODE: message", and a "hint: " line when it
// looks like a TLS mismatch) or health is not SERVING or, for load, any call failed (unless
// --allow-failures), 2 bad usage (a bad --obstacles or --occupancy file included, found before
// any request is sent; for --png and --check a map file that cannot be found or read or is not
// the server's map, found before the plan is sent), 3 plan|stream --check: the independent
// checker rejected the answer.
#ifndef LCPLAN_CLIENT_COMMANDS_H_
#define LCPLAN_CLIENT_COMMANDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "client/channel.h"
#include "client/load.h"
#include "client/requests.h"
#include "lcplan/map/map_dir.h"

namespace lcplan::client {

struct CommonFlags {
  std::string server = "127.0.0.1:50051";  // see channel.h
  bool json = false;                       // one JSON object per line on stdout
  double deadline_ms = 0.0;                // 0: a per-command default
  ChannelOptions channel;                  // service config and TLS, see channel.h
};

// A call's deadline: --deadline-ms when given, else fallback_ms.
double DeadlineMs(const CommonFlags& common, double fallback_ms);

// The first readable <map_dir>/<map>.map, .yaml, .yml, .png or .pgm (the files a map's bundle is
// made from); "" when none is, with the paths tried appended to *tried (", "-separated).
std::string FindMapFileInDir(const std::string& map_dir, const std::string& map,
                             std::string* tried);

struct HealthFlags {
  std::string service = "lcplan.v1.Planner";
  double wait_ms = 0.0;  // keep asking until SERVING or this much time passed
};

struct PlanCommandFlags {
  PlanFlags plan;
  std::string png;  // write a picture here (PNG; SVG when it ends in .svg)
  std::string csv;  // write the answer's samples here (needs plan.sample_period_s > 0)
  // The map file to draw and check (.map, ROS .yaml, .png/.pgm); default: the first of
  // <map_dir>/<map>.map, .yaml, .yml, .png, .pgm that exists.
  std::string map_file;
  std::string map_dir = map::kDefaultMapDir;
  std::string obstacles;  // request obstacles and safety margin, YAML or JSON (client/scene.h)
  std::string occupancy;  // a map_server YAML + PGM/PNG occupancy patch (client/scene.h)
  bool check = false;     // check the answer with the independent checker (client/plan_check.h)
};

struct PredictFlags {
  std::string model;
  std::vector<std::string> states;     // "x,y,theta[,v_l,v_r]", one per query
  std::vector<std::string> waypoints;  // same count
};

struct LoadFlags {
  std::string rpc = "predict";  // predict | plan | list_models
  int concurrency = 1;
  double rate_rps = 0.0;
  double duration_s = 0.0;
  uint64_t count = 0;
  int batch = 1;                // predict: queries per request
  int max_attempts = 1;         // > 1: refusals retried with backoff (client/load.h)
  bool allow_failures = false;  // exit 0 even when calls failed (else 1)
  PredictFlags predict;
  PlanFlags plan;
};

int RunHealth(const CommonFlags& common, const HealthFlags& flags);
int RunMaps(const CommonFlags& common);
int RunModels(const CommonFlags& common);
int RunPlan(const CommonFlags& common, const PlanCommandFlags& flags);
int RunStream(const CommonFlags& common, const PlanCommandFlags& flags);
int RunPredict(const CommonFlags& common, const PredictFlags& flags);
int RunLoad(const CommonFlags& common, const LoadFlags& flags);

}  // namespace lcplan::client

#endif  // LCPLAN_CLIENT_COMMANDS_H_
