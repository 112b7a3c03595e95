// lcplan-server as a library: loads the catalog, serves lcplan.v1.Planner with health checking,
// reflection, keepalive / max-connection-age, Prometheus metrics, reloads artifacts on request
// without a restart (health stays SERVING), and drains gracefully.
// main.cc adds flags and signal handling; tests start it in-process on 127.0.0.1:0.
//
// Thread-safety: Shutdown() may be called from any thread, once or more (later calls wait for
// the first). The destructor shuts down.
#ifndef LCPLAN_SERVER_SERVER_H_
#define LCPLAN_SERVER_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/server.h"
#include "lcplan/sync/mutex.h"
#include "server/catalog.h"
#include "server/metrics.h"
#include "server/options.h"
#include "server/reloader.h"
#include "server/service.h"
#include "server/worker_pool.h"

namespace prometheus {
class Exposer;
}

namespace lcplan::server {

// The health-check name of the planning service (readiness); "" answers liveness.
inline constexpr char kServiceName[] = "lcplan.v1.Planner";

class LcplanServer {
 public:
  // Binds the gRPC port (health "" SERVING, kServiceName NOT_SERVING), loads every artifact,
  // then reports kServiceName SERVING. Errors: a port or metrics address that cannot be bound
  // (kUnavailable naming it), an artifact that fails to load (its message names the file).
  static absl::StatusOr<std::unique_ptr<LcplanServer>> Start(const ServerOptions& options);
  ~LcplanServer();
  LcplanServer(const LcplanServer&) = delete;
  LcplanServer& operator=(const LcplanServer&) = delete;

  // The bound gRPC port, and the metrics port (0 when --metrics-listen is empty).
  int port() const { return port_; }
  int metrics_port() const { return metrics_port_; }
  ServiceMetrics& metrics() { return *metrics_; }
  // The catalog being served now (a snapshot: it stays valid while held, across reloads).
  std::shared_ptr<const Catalog> catalog() const { return reloader_->current(); }
  // Re-scans --models and --maps now, on the calling thread, and swaps the result in (see
  // CatalogReloader); returns what the rescan found. RequestReload() does the same on the
  // reload thread and returns at once (what SIGHUP does).
  RescanResult Reload() { return reloader_->ReloadNow(); }
  void RequestReload() { reloader_->Request(); }
  const ServerOptions& options() const { return options_; }

  // Graceful stop: NOT_SERVING at once, new plans refused (UNAVAILABLE), running plans get up
  // to options.shutdown_grace_ms to finish, then they are cancelled (outcome CANCELLED) and the
  // server stops. Blocks until stopped.
  void Shutdown();

 private:
  explicit LcplanServer(const ServerOptions& options);
  absl::Status Init();

  const ServerOptions options_;
  std::unique_ptr<ServiceMetrics> metrics_;
  std::unique_ptr<WorkerPool> pool_;
  std::unique_ptr<PlannerService> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  std::unique_ptr<CatalogReloader> reloader_;  // set once the first catalog has loaded
  int port_ = 0;
  int metrics_port_ = 0;
  sync::Mutex shutdown_mu_;  // held for a whole Shutdown()
  bool shut_down_ GUARDED_BY(shutdown_mu_) = false;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_SERVER_H_
