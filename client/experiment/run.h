// `lcplan experiment run`: every run of a config through the Planner service, spread over the
// servers (one round_robin channel), results appended to DIR/runs.jsonl as each run ends.
//
// Resume: runs whose key is already in DIR/runs.jsonl are not made again; DIR/config.json must
// hold the same canonical config (else nothing runs and the error says which keys differ).
// Failures: UNAVAILABLE (a server down or draining, a lost connection) and RESOURCE_EXHAUSTED (a
// server full) are retried with exponential backoff, the channel's round_robin choosing the next
// ready server, up to kMaxAttemptsPerRun attempts; any other status ends the experiment (runs
// finished so far stay written). A run is written once, with its final answer, so nothing is
// counted twice.
// Every returned trajectory is re-checked against the map's .map file with the independent
// checker (client/check/trajectory_check.h); the line carries its verdict.
#ifndef LCPLAN_CLIENT_EXPERIMENT_RUN_H_
#define LCPLAN_CLIENT_EXPERIMENT_RUN_H_

#include <string>

#include "client/channel.h"

namespace lcplan::client::experiment {

inline constexpr int kMaxAttemptsPerRun = 30;
inline constexpr double kFirstBackoffMs = 100.0;
inline constexpr double kMaxBackoffMs = 2000.0;
// Each Plan call's deadline is its budget plus this, ms.
inline constexpr double kPlanDeadlineSlackMs = 10000.0;

struct RunFlags {
  std::string server = "127.0.0.1:50051";
  ChannelOptions channel;
  std::string config;
  std::string out_dir;
  std::string ompl_log;  // also write OMPL benchmark logs (one per robot and map)
  int inflight = 0;      // 0: the config's, else one per listed server
  bool json = false;     // a JSON summary line on stdout
  bool progress = true;  // a progress bar on a terminal, plain lines otherwise
};

// The process exit code: 0 all runs done and every trajectory passed the check, 1 an RPC or I/O
// failure stopped the experiment, 2 bad usage or config, 3 done but some trajectory failed the
// independent check.
int RunExperiment(const RunFlags& flags);

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_RUN_H_
