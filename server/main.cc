// lcplan-server: the planning service. See server/server.h and `lcplan-server --help`.
//
// Signals: SIGTERM, SIGINT and SIGHUP are blocked in every thread and taken by sigwait on the main
// thread: SIGHUP asks for an artifact reload (run on the reload thread), SIGTERM / SIGINT run the
// graceful drain (LcplanServer::Shutdown); nothing ever runs in a signal handler.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

#include <ompl/util/Console.h>

#include "CLI/CLI.hpp"
#include "server/options.h"
#include "server/server.h"
#include "spdlog/sinks/stdout_color_sinks.h"
#include "spdlog/spdlog.h"

namespace {

void AddFlags(CLI::App& app, lcplan::server::ServerOptions& o) {
  app.add_option("--listen", o.listen, "gRPC listen address (port 0 picks a free port)")
      ->capture_default_str();
  app.add_option("--metrics-listen", o.metrics_listen,
                 "Prometheus /metrics address, e.g. 0.0.0.0:9464 (empty: off)")
      ->capture_default_str();
  app.add_option("--metrics-threads", o.metrics_threads,
                 "HTTP threads of /metrics (a connection holds one while it sends its request)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--metrics-request-timeout-ms", o.metrics_request_timeout_ms,
                 "a /metrics connection that has not sent its request within this is closed, ms")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--models", o.models_dir, "directory of controller models (*.lcm)")
      ->capture_default_str();
  app.add_option("--maps", o.maps_dir, "directory of map bundles (*.lcmap)")->capture_default_str();
  app.add_option("--max-artifact-mb", o.max_artifact_mb,
                 "artifact files larger than this are skipped unread, MiB")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--allow-artifact-links-outside", o.allow_artifact_links_outside,
               "follow symbolic links in --models/--maps whose target is outside the directory "
               "(default: refused)");
  app.add_flag("--strict-artifacts", o.strict_artifacts,
               "exit at start-up when an artifact fails to load (default: skip it, as reload "
               "does; NOT_SERVING until a model and a map are loaded)");
  app.add_option("--reload-interval-s", o.reload_interval_s,
                 "also re-scan --models and --maps every this many seconds (0: only on SIGHUP)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-inflight", o.max_inflight,
                 "plans at once (= planner worker threads); more get RESOURCE_EXHAUSTED. "
                 "0: hardware threads")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--admission-wait-ms", o.admission_wait_ms,
                 "a plan that finds every slot taken waits this long for one (at most half its "
                 "budget, at most --max-inflight waiting) before RESOURCE_EXHAUSTED, ms")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-plan-memory-mb", o.max_plan_memory_mb,
                 "memory one plan's tree may take, MiB (a node cap per planner and blossom); a "
                 "plan that reaches it ends with its best solution. 0: no cap")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-budget-ms", o.max_budget_ms, "upper bound on any plan's budget, ms")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--deadline-margin-ms", o.deadline_margin_ms,
                 "kept back from the client deadline for sending the answer, ms")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--deadline-margin-fraction", o.deadline_margin_fraction,
                 "and this share of the time left, also kept back")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  app.add_option("--deadline-lateness-max-ms", o.deadline_lateness_max_ms,
                 "and how late recent plans answered (the largest of the last 32 in 10 s), at "
                 "most this much, also kept back, ms; 0: off")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--keepalive-time-ms", o.keepalive_time_ms,
                 "keepalive ping interval to idle clients, ms")
      ->capture_default_str();
  app.add_option("--keepalive-timeout-ms", o.keepalive_timeout_ms, "wait for the ping's ack, ms")
      ->capture_default_str();
  app.add_option("--min-client-ping-interval-ms", o.min_client_ping_interval_ms,
                 "shortest client ping interval tolerated, ms")
      ->capture_default_str();
  app.add_option("--max-connection-age-ms", o.max_connection_age_ms,
                 "connections are recycled after this age so clients re-resolve")
      ->capture_default_str();
  app.add_option("--max-connection-age-grace-ms", o.max_connection_age_grace_ms,
                 "calls on a recycled connection may finish for this long, ms")
      ->capture_default_str();
  app.add_option("--max-inflight-predicts", o.max_inflight_predicts,
                 "Predict calls at once; more get RESOURCE_EXHAUSTED. 0: hardware threads less "
                 "--max-inflight, at least 1")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-predict-queries", o.max_predict_queries, "largest Predict batch")
      ->capture_default_str();
  app.add_option("--max-sample-period-s", o.max_sample_period_s,
                 "longest PlanRequest.sample_period_s, seconds")
      ->capture_default_str();
  app.add_option("--max-samples", o.max_samples,
                 "most samples one trajectory of an answer carries (PlanRequest.sample_period_s)")
      ->capture_default_str();
  app.add_option("--max-obstacles", o.max_obstacles,
                 "most PlanRequest.obstacles one request may carry")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--max-occupancy-cells", o.max_occupancy_cells,
                 "most cells of one request's occupancy patch (PlanRequest.occupancy)")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 26));
  app.add_option("--shutdown-grace-ms", o.shutdown_grace_ms,
                 "on SIGTERM/SIGINT, time running plans get to finish before they are cancelled")
      ->capture_default_str();
  app.add_option("--tls-cert", o.tls_cert_file,
                 "TLS on the gRPC port: PEM certificate chain file (with --tls-key; default: "
                 "plaintext; metrics stay plaintext HTTP)");
  app.add_option("--tls-key", o.tls_key_file, "TLS: PEM private key file of --tls-cert");
  app.add_option("--tls-client-ca", o.tls_client_ca_file,
                 "mutual TLS: PEM CA file; clients must present a certificate it signed");
  app.add_option("--tls-refresh-s", o.tls_refresh_s,
                 "TLS: re-read the certificate, key and client CA files this often, so rotated "
                 "certificates serve new connections without a restart")
      ->capture_default_str()
      ->check(CLI::Range(1, 86400));
  app.add_option("--reflection", o.reflection,
                 "serve gRPC reflection on --listen (true/false; off where the port faces "
                 "clients you do not run)")
      ->capture_default_str();
  app.add_flag("!--no-request-log", o.log_requests, "do not log one line per request");
}

// Every option taking a value also reads LCPLAN_<NAME> (--max-inflight: LCPLAN_MAX_INFLIGHT) when
// it is not on the command line, so a container image sets its defaults in the environment and
// any flag given to it still wins.
void AddEnvironmentNames(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_expected_min() == 0 || opt->get_lnames().empty()) continue;  // flags, --help
    std::string name = "LCPLAN_" + opt->get_lnames().front();
    for (char& c : name) c = c == '-' ? '_' : static_cast<char>(std::toupper(c));
    opt->envname(name);
  }
}

// OMPL's messages join the server's log, warnings and errors only: its per-plan info lines would
// drown the one line per request. Installed for the object's lifetime (RAII).
class OmplToSpdlog : public ompl::msg::OutputHandler {
 public:
  OmplToSpdlog() {
    ompl::msg::useOutputHandler(this);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  }
  ~OmplToSpdlog() override { ompl::msg::restorePreviousOutputHandler(); }
  OmplToSpdlog(const OmplToSpdlog&) = delete;
  OmplToSpdlog& operator=(const OmplToSpdlog&) = delete;

  void log(const std::string& text, ompl::msg::LogLevel level, const char* filename,
           int line) override {
    if (level >= ompl::msg::LOG_ERROR) {
      spdlog::error("ompl: {} ({}:{})", text, filename, line);
    } else if (level == ompl::msg::LOG_WARN) {
      spdlog::warn("ompl: {}", text);
    }
  }
};

// The server's process id in a file for as long as it runs (`kill -HUP "$(cat FILE)"` names this
// server when several run); written after start-up succeeded, removed at exit (RAII).
class PidFile {
 public:
  // False (with *error) when `path` cannot be written.
  bool Write(const std::string& path, std::string* error) {
    std::ofstream out(path, std::ios::trunc);
    out << getpid() << "\n";
    out.close();
    if (!out) {
      *error = "--pid-file " + path + ": cannot write: " + std::strerror(errno);
      return false;
    }
    path_ = path;
    return true;
  }
  ~PidFile() {
    if (!path_.empty()) std::remove(path_.c_str());
  }

 private:
  std::string path_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lcplan-server: kinodynamic planning over gRPC (lcplan.v1.Planner)"};
  lcplan::server::ServerOptions options;
  AddFlags(app, options);
  std::string pid_file;
  app.add_option("--pid-file", pid_file,
                 "write the server's process id to this file once it serves (removed at exit)");
  AddEnvironmentNames(app);
  CLI11_PARSE(app, argc, argv);
  // Logs go to stderr; stdout stays free for results.
  spdlog::set_default_logger(spdlog::stderr_color_mt("lcplan-server"));
  const OmplToSpdlog ompl_log;

  // Block the handled signals before any thread exists, so every thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto server = lcplan::server::LcplanServer::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "lcplan-server: %s\n", std::string(server.status().ToString()).c_str());
    return 1;
  }
  PidFile pid;
  if (std::string error; !pid_file.empty() && !pid.Write(pid_file, &error)) {
    std::fprintf(stderr, "lcplan-server: %s\n", error.c_str());
    (*server)->Shutdown();
    return 1;
  }
  int signal_number = 0;
  while (sigwait(&signals, &signal_number) != 0 || signal_number == SIGHUP) {
    if (signal_number != SIGHUP) continue;
    spdlog::info("SIGHUP: reloading models and maps");
    (*server)->RequestReload();
  }
  spdlog::info("{}: draining", signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
  (*server)->Shutdown();
  return 0;
}
