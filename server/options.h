// Every tunable of lcplan-server, declared once with its default. main.cc maps each to a flag;
// tests fill the struct directly.
#ifndef LCPLAN_SERVER_OPTIONS_H_
#define LCPLAN_SERVER_OPTIONS_H_

#include <cstdint>
#include <string>

#include "lcplan/bundle/bundle.h"

namespace lcplan::server {

struct ServerOptions {
  // gRPC listen address. Port 0 picks a free port (LcplanServer::port() reports it).
  std::string listen = "0.0.0.0:50051";
  // Prometheus /metrics listen address; empty disables the HTTP exposer (the registry still
  // exists, so tests can serialise it).
  std::string metrics_listen = "";
  // The exposer's HTTP threads: each connection holds one while it sends its request, so one
  // slow or idle client can take at most one of them.
  int metrics_threads = 4;
  // A metrics connection that has not sent its whole request within this long is closed,
  // milliseconds (civetweb's request_timeout_ms; its default is 30 s): idle sockets cannot keep
  // every thread, and so every scrape, for longer than this.
  int metrics_request_timeout_ms = 2000;
  // Directories scanned (non-recursively) at start-up (and on reload) for *.lcm models and *.lcmap
  // bundles.
  std::string models_dir = "models";
  std::string maps_dir = bundle::kDefaultBundleDir;
  // Artifact files larger than this are skipped unread, MiB (a 512 x 512 map's bundle is 3.9 MB,
  // so a 1024 x 1024 map's about 16 MB; the shipped models are a few kB).
  double max_artifact_mb = 256.0;
  // Follow a symbolic link in --models / --maps whose target lies outside that directory; off:
  // such links are refused (skipped with an error naming the link). Links within the directory
  // (a Kubernetes ConfigMap's ..data) are always followed.
  bool allow_artifact_links_outside = false;
  // Start-up: exit with an error when any artifact fails to load or a directory has none. Off:
  // bad files are skipped as a reload skips them, and health stays NOT_SERVING until at least
  // one model and one map are loaded.
  bool strict_artifacts = false;
  // Both directories are re-scanned on SIGHUP and, when this is > 0, every reload_interval_s
  // seconds: new and changed artifacts are loaded, removed ones dropped (CatalogReloader).
  double reload_interval_s = 0.0;
  // Admission control: at most this many Plan/PlanStream calls at once; the worker pool has
  // exactly this many threads, so an admitted plan never waits for a thread. 0 = the number of
  // hardware threads.
  int max_inflight = 0;
  // A plan that finds every slot taken waits this long for one to free before it is refused with
  // RESOURCE_EXHAUSTED, milliseconds; never longer than half its effective budget (so that it
  // keeps most of its client's deadline), and with at most max_inflight plans waiting (the rest
  // are refused at once). Covers a slot held a few milliseconds past the answer's deadline by a
  // plan on a descheduled worker, which the same client's next call would otherwise find taken.
  // 0 refuses at once.
  double admission_wait_ms = 50.0;
  // Memory one plan's tree may take, MiB (server/plan_memory.h turns it into a node cap per
  // planner and blossom); a plan that reaches it ends with its best solution and says so in its
  // message. 0: no cap. 256 MiB: --max-inflight 4 plans and the nine shipped bundles (151 MB)
  // fit the Deployment's 2 GiB limit with room to spare (README "Capacity").
  double max_plan_memory_mb = 256.0;
  // Upper bound on any plan's budget, milliseconds.
  double max_budget_ms = 60000.0;
  // Time kept back from the client's deadline for validation, serialisation and the network,
  // milliseconds.
  double deadline_margin_ms = 10.0;
  // And this share of the time left at arrival, kept back as well: the answer's tail (tree
  // teardown, serialisation, a descheduled worker on a busy machine) grows with the plan.
  // lcplan-bench-deadline measures what is needed.
  double deadline_margin_fraction = 0.02;
  // And how late this server's recent plans answered (LatenessTracker in budget.h: the largest
  // lateness of the last 32 plans that ran to their budget, over the last 10 s), at most this
  // much, milliseconds, and never more than half of what the margins above leave. Near 0 on an
  // idle machine; with every core busy it keeps a plan's deadline from being eaten by the
  // milliseconds its worker waits to be scheduled. 0 turns it off.
  double deadline_lateness_max_ms = 100.0;
  // Keepalive pings to idle clients, and how long to wait for the ack (gRFC A8 / keepalive.md).
  int keepalive_time_ms = 60000;
  int keepalive_timeout_ms = 20000;
  // The shortest client ping interval tolerated without data (keep <= clients' keepalive time).
  int min_client_ping_interval_ms = 30000;
  // Connections are closed (GOAWAY) after this age, plus a grace for in-flight calls, so clients
  // re-resolve and spread over new replicas (gRFC A9). 30 s: a replica the autoscaler adds gets
  // traffic within about one scaling period. The grace outlasts max_budget_ms, so recycling a
  // connection never cuts an admitted plan short.
  int max_connection_age_ms = 30000;
  int max_connection_age_grace_ms = 70000;
  // Largest request accepted, bytes (a 4096-query Predict is ~0.5 MB).
  int max_receive_message_bytes = 8 * 1024 * 1024;
  // Predict calls answered at once; more are refused with RESOURCE_EXHAUSTED
  // (lcplan_rejected_total{reason="predict_capacity"}). Predict runs on gRPC's threads, outside
  // the plan slots: this keeps a flood of batches from taking the cores the plans run on. 0: the
  // hardware threads less max_inflight's, at least 1.
  int max_inflight_predicts = 0;
  // Largest Predict batch.
  int max_predict_queries = 4096;
  // PlanRequest.sample_period_s: the longest period, seconds, and the most samples one
  // trajectory of an answer carries (20000 states of 5 values are about 1.4 MB).
  double max_sample_period_s = 60.0;
  int max_samples = 20000;
  // PlanRequest.obstacles and .occupancy: the most obstacles, and the most cells of the patch, one
  // request may carry (INVALID_ARGUMENT past them). 4 Mi cells is a 100 m local costmap at 5 cm.
  int max_obstacles = 1024;
  std::int64_t max_occupancy_cells = std::int64_t{1} << 22;
  // Graceful drain on SIGTERM/SIGINT: in-flight plans may finish for this long, then they are
  // cancelled and the server stops, milliseconds.
  int shutdown_grace_ms = 10000;
  // TLS on the gRPC port: PEM certificate chain and private key files (both or neither; neither
  // is plaintext). With tls_client_ca as well, clients must present a certificate that CA signed
  // (mutual TLS). The metrics port stays plaintext HTTP.
  std::string tls_cert_file;
  std::string tls_key_file;
  std::string tls_client_ca_file;
  // How often the TLS files are re-read (gRPC's FileWatcherCertificateProvider), seconds: a
  // rotated certificate (a Kubernetes Secret updated in place) serves new connections within this
  // long, without a restart; connections already open keep theirs.
  int tls_refresh_s = 60;
  // Serve gRPC server reflection (grpc.reflection.v1alpha) on the gRPC port, so grpcurl and other
  // generic clients can discover the API. On by default, in the image too: the API is public
  // (planner.proto) and the port is meant to stay inside the cluster (deploy/k8s's
  // NetworkPolicy); turn it off where the port faces clients you do not run.
  bool reflection = true;
  // Log one line per request (spdlog, info level).
  bool log_requests = true;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_OPTIONS_H_
