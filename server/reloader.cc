#include "server/reloader.h"

#include <chrono>
#include <utility>

#include "server/names.h"
#include "spdlog/spdlog.h"

namespace lcplan::server {
namespace {

void LogFailures(const char* what, const std::vector<absl::Status>& failures) {
  for (const absl::Status& s : failures) {
    spdlog::error("reload: {} skipped (the previous version, if any, keeps serving): {}", what,
                  LogEscape(s.ToString()));
  }
}

}  // namespace

CatalogReloader::CatalogReloader(std::string models_dir, std::string maps_dir, double interval_s,
                                 std::shared_ptr<const Catalog> initial, ServiceMetrics* metrics,
                                 PublishFn publish, CatalogOptions options)
    : models_dir_(std::move(models_dir)),
      maps_dir_(std::move(maps_dir)),
      interval_s_(interval_s),
      metrics_(metrics),
      publish_(std::move(publish)),
      options_(options),
      current_(std::move(initial)) {
  thread_ = std::thread([this] { Loop(); });
}

CatalogReloader::~CatalogReloader() { Stop(); }

void CatalogReloader::Stop() {
  {
    sync::MutexLock lock(&mu_);
    stop_ = true;
    wake_.SignalAll();
  }
  if (thread_.joinable()) thread_.join();
}

void CatalogReloader::Request() {
  sync::MutexLock lock(&mu_);
  requested_ = true;
  wake_.SignalAll();
}

std::shared_ptr<const Catalog> CatalogReloader::current() const {
  sync::MutexLock lock(&mu_);
  return current_;
}

RescanResult CatalogReloader::ReloadNow() {
  sync::MutexLock rescan(&rescan_mu_);
  const auto start = std::chrono::steady_clock::now();
  RescanResult result = Catalog::Rescan(*current(), models_dir_, maps_dir_, options_);
  for (const absl::Status& s : result.directory_failures) {
    spdlog::error("reload: {}; keeping every artifact loaded before", LogEscape(s.ToString()));
  }
  LogFailures("model", result.model_failures);
  LogFailures("map", result.map_failures);
  metrics_->ArtifactsReloaded(result.model_failures.size(), result.map_failures.size(),
                              result.directory_failures.size());
  if (result.catalog == nullptr) return result;
  {
    sync::MutexLock lock(&mu_);
    current_ = result.catalog;
  }
  publish_(result.catalog);
  metrics_->ArtifactsLoaded(result.catalog->models().size(), result.catalog->maps().size());
  spdlog::info(
      "reload: {} models, {} maps ({} loaded, {} unchanged, {} removed, {} failed) in {:.2f} s",
      result.catalog->models().size(), result.catalog->maps().size(), result.loaded,
      result.unchanged, result.removed, result.model_failures.size() + result.map_failures.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return result;
}

bool CatalogReloader::Woken() const { return requested_ || stop_; }

void CatalogReloader::Loop() {
  const std::chrono::duration<double> interval(interval_s_);
  for (;;) {
    {
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::duration_cast<std::chrono::steady_clock::duration>(interval);
      sync::MutexLock lock(&mu_);
      if (interval_s_ > 0.0) {
        while (!Woken() && wake_.WaitUntil(until)) {
        }
      } else {
        while (!Woken()) wake_.Wait();
      }
      if (stop_) return;
      requested_ = false;
    }
    ReloadNow();
  }
}

}  // namespace lcplan::server
