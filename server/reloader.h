// Reloading artifacts without a restart: re-scans the --models and --maps directories
// (Catalog::Rescan) when asked (SIGHUP) and, optionally, every interval, on its own thread, so
// loading never runs on the request path; each new catalog is published as a whole (the service
// swaps it in atomically). Logs every artifact that failed (the previous version keeps serving)
// and counts reloads and failures in the metrics.
//
// Ownership: borrows `metrics`, which must outlive the reloader. Thread-safety: every method may
// be called from any thread; rescans never overlap. The destructor calls Stop().
#ifndef LCPLAN_SERVER_RELOADER_H_
#define LCPLAN_SERVER_RELOADER_H_

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "lcplan/sync/mutex.h"
#include "server/catalog.h"
#include "server/metrics.h"

namespace lcplan::server {

class CatalogReloader {
 public:
  using PublishFn = std::function<void(std::shared_ptr<const Catalog>)>;
  // `initial` is the catalog loaded at start-up (already published). `interval_s` <= 0: rescans
  // only on Request() / ReloadNow().
  CatalogReloader(std::string models_dir, std::string maps_dir, double interval_s,
                  std::shared_ptr<const Catalog> initial, ServiceMetrics* metrics,
                  PublishFn publish, CatalogOptions options = {});
  ~CatalogReloader();
  CatalogReloader(const CatalogReloader&) = delete;
  CatalogReloader& operator=(const CatalogReloader&) = delete;

  // Asks the reload thread for a rescan and returns at once (requests made while one is pending
  // coalesce into one rescan).
  void Request();
  // Rescans on the calling thread and publishes the result; returns what it found.
  RescanResult ReloadNow();
  // Stops the reload thread (waiting for a rescan in progress); idempotent. Request() does
  // nothing afterwards; ReloadNow() and current() still work.
  void Stop();
  // The catalog published last.
  std::shared_ptr<const Catalog> current() const;

 private:
  void Loop();
  bool Woken() const REQUIRES(mu_);

  const std::string models_dir_;
  const std::string maps_dir_;
  const double interval_s_;
  ServiceMetrics* const metrics_;
  const PublishFn publish_;
  const CatalogOptions options_;
  sync::Mutex rescan_mu_;  // held for a whole rescan: rescans never overlap
  // wake_ is signalled when requested_ or stop_ is set.
  mutable sync::Mutex mu_;
  sync::CondVar wake_{&mu_};
  std::shared_ptr<const Catalog> current_ GUARDED_BY(mu_);
  bool requested_ GUARDED_BY(mu_) = false;
  bool stop_ GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace lcplan::server

#endif  // LCPLAN_SERVER_RELOADER_H_
