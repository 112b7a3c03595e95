// The experiment's output directory: config.json (the canonical config the runs were made with)
// and runs.jsonl (one JSON object per finished run, appended and flushed as each run ends).
//
// A line is written only once its run is complete, so an interrupted experiment leaves whole
// lines plus at most one partial last line, which ReadResults drops (and OpenForAppend cuts off).
// A key that appears twice counts once (the first line wins).
//
// Thread-safety: ResultWriter::Append may be called from any thread; the rest are plain functions.
#ifndef LCPLAN_CLIENT_EXPERIMENT_RESULTS_H_
#define LCPLAN_CLIENT_EXPERIMENT_RESULTS_H_

#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "lcplan/sync/mutex.h"
#include "nlohmann/json.hpp"

namespace lcplan::client::experiment {

inline constexpr const char* kConfigFile = "config.json";
inline constexpr const char* kRunsFile = "runs.jsonl";

// Creates dir (and parents) and its config.json holding canonical_json, or, when config.json is
// there, checks it holds exactly canonical_json. False with *error explaining a mismatch (the keys
// that differ) or an I/O failure.
bool PrepareOutputDir(const std::string& dir, const std::string& canonical_json,
                      std::string* error);

// Every complete, parseable line of dir/runs.jsonl with a "key", first occurrence of each key.
std::vector<nlohmann::json> ReadResults(const std::string& dir, std::string* error);

class ResultWriter {
 public:
  ResultWriter() = default;
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;
  // Opens dir/runs.jsonl for appending, first cutting off a partial last line.
  bool Open(const std::string& dir, std::string* error);
  // Appends one line and flushes it to the file (fflush + fsync). False on an I/O error.
  bool Append(const nlohmann::json& line);

 private:
  sync::Mutex mu_;
  std::FILE* file_ GUARDED_BY(mu_) = nullptr;
};

}  // namespace lcplan::client::experiment

#endif  // LCPLAN_CLIENT_EXPERIMENT_RESULTS_H_
