#include "server/server.h"

#include <chrono>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/security/tls_certificate_provider.h"
#include "grpcpp/security/tls_credentials_options.h"
#include "grpcpp/server_builder.h"
#include "prometheus/exposer.h"
#include "server/names.h"
#include "spdlog/spdlog.h"

namespace lcplan::server {
namespace {

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

void ApplyChannelArgs(const ServerOptions& o, grpc::ServerBuilder* b) {
  b->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, o.keepalive_time_ms);
  b->AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, o.keepalive_timeout_ms);
  b->AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  b->AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
                        o.min_client_ping_interval_ms);
  b->AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, 2);
  b->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS, o.max_connection_age_ms);
  b->AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS, o.max_connection_age_grace_ms);
  b->SetMaxReceiveMessageSize(o.max_receive_message_bytes);
}

absl::StatusOr<std::string> ReadPem(const char* flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in || text.str().empty()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s %s: cannot read the file (or it is empty)", flag, path));
  }
  return text.str();
}

// Plaintext, TLS (certificate + key) or mutual TLS (and a client CA that must have signed the
// client's certificate). The files are read here once, so that a missing or empty one is refused
// at start-up naming the flag and the file; gRPC's file-watcher provider then re-reads them every
// tls_refresh_s, so rotated certificates take effect for new connections without a restart.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(const ServerOptions& o) {
  if (o.tls_cert_file.empty() && o.tls_key_file.empty()) {
    if (!o.tls_client_ca_file.empty()) {
      return absl::InvalidArgumentError("--tls-client-ca needs --tls-cert and --tls-key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (o.tls_cert_file.empty() || o.tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together");
  }
  for (const auto& [flag, path] :
       {std::pair{"--tls-cert", o.tls_cert_file}, std::pair{"--tls-key", o.tls_key_file},
        std::pair{"--tls-client-ca", o.tls_client_ca_file}}) {
    if (path.empty()) continue;
    if (absl::StatusOr<std::string> pem = ReadPem(flag, path); !pem.ok()) return pem.status();
  }
  auto provider = std::make_shared<grpc::experimental::FileWatcherCertificateProvider>(
      o.tls_key_file, o.tls_cert_file, o.tls_client_ca_file,
      static_cast<unsigned int>(std::max(1, o.tls_refresh_s)));
  grpc::experimental::TlsServerCredentialsOptions tls(provider);
  tls.watch_identity_key_cert_pairs();
  if (!o.tls_client_ca_file.empty()) {
    tls.watch_root_certs();
    tls.set_cert_request_type(GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  }
  return grpc::experimental::TlsServerCredentials(tls);
}

}  // namespace

LcplanServer::LcplanServer(const ServerOptions& options) : options_(options) {}

absl::StatusOr<std::unique_ptr<LcplanServer>> LcplanServer::Start(const ServerOptions& options) {
  std::unique_ptr<LcplanServer> server(new LcplanServer(options));
  absl::Status status = server->Init();
  if (!status.ok()) {
    server->Shutdown();
    return status;
  }
  return server;
}

absl::Status LcplanServer::Init() {
  const int workers = options_.max_inflight > 0 ? options_.max_inflight : HardwareThreads();
  metrics_ = std::make_unique<ServiceMetrics>();
  pool_ = std::make_unique<WorkerPool>(workers);
  service_ = std::make_unique<PlannerService>(options_, metrics_.get(), pool_.get());

  if (!options_.metrics_listen.empty()) {
    try {
      // civetweb's options (civetweb 1.15 docs/UserManual.md); keep-alive stays off (its
      // default), so a scraper's idle connection never keeps a thread.
      exposer_ = std::make_unique<prometheus::Exposer>(std::vector<std::string>{
          "listening_ports", options_.metrics_listen, "num_threads",
          std::to_string(std::max(1, options_.metrics_threads)), "request_timeout_ms",
          std::to_string(std::max(1, options_.metrics_request_timeout_ms))});
    } catch (const std::exception& e) {
      return absl::UnavailableError(absl::StrFormat("--metrics-listen %s: cannot listen: %s",
                                                    options_.metrics_listen, e.what()));
    }
    exposer_->RegisterCollectable(metrics_->registry());
    metrics_port_ = exposer_->GetListeningPorts().empty() ? 0 : exposer_->GetListeningPorts()[0];
  }

  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = Credentials(options_);
  if (!credentials.ok()) return credentials.status();

  grpc::EnableDefaultHealthCheckService(true);
  // The plugin is process-wide once initialised: a server built after one with reflection in the
  // same process serves it too (tests only; the program builds one server).
  if (options_.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options_.listen, *credentials, &port_);
  ApplyChannelArgs(options_, &builder);
  builder.RegisterService(service_.get());
  server_ = builder.BuildAndStart();
  if (server_ == nullptr || port_ == 0) {
    server_.reset();
    return absl::UnavailableError(
        absl::StrFormat("--listen %s: cannot bind the gRPC port", options_.listen));
  }
  grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService();
  health->SetServingStatus(kServiceName, false);
  spdlog::info(
      "listening on port {} ({}, {} planner workers), loading models from {} and maps from {}",
      port_,
      options_.tls_cert_file.empty()        ? "plaintext"
      : options_.tls_client_ca_file.empty() ? "TLS"
                                            : "mutual TLS",
      workers, options_.models_dir, options_.maps_dir);

  const auto load_start = std::chrono::steady_clock::now();
  CatalogOptions catalog_options;
  catalog_options.max_artifact_bytes =
      static_cast<std::uint64_t>(std::max(0.0, options_.max_artifact_mb) * 1024.0 * 1024.0);
  catalog_options.allow_links_outside = options_.allow_artifact_links_outside;
  std::shared_ptr<const Catalog> loaded;
  if (options_.strict_artifacts) {
    absl::StatusOr<std::unique_ptr<const Catalog>> catalog =
        Catalog::Load(options_.models_dir, options_.maps_dir, catalog_options);
    if (!catalog.ok()) return catalog.status();
    loaded = *std::move(catalog);
  } else {
    // As a reload does: a bad file is skipped (and remembered), the rest is served. An unreadable
    // directory is a configuration error.
    RescanResult result =
        Catalog::Rescan(*Catalog::Empty(), options_.models_dir, options_.maps_dir, catalog_options);
    if (!result.directory_failures.empty()) return result.directory_failures.front();
    for (const auto& [what, failures] :
         {std::pair{"model", &result.model_failures}, std::pair{"map", &result.map_failures}}) {
      for (const absl::Status& s : *failures) {
        spdlog::error("start-up: {} skipped (--strict-artifacts makes this fatal): {}", what,
                      LogEscape(s.ToString()));
      }
    }
    loaded = std::move(result.catalog);
  }
  service_->SetCatalog(loaded);
  metrics_->ArtifactsLoaded(loaded->models().size(), loaded->maps().size());
  reloader_ = std::make_unique<CatalogReloader>(
      options_.models_dir, options_.maps_dir, options_.reload_interval_s, loaded, metrics_.get(),
      [service = service_.get(), health](std::shared_ptr<const Catalog> next) {
        const bool serving = next->serving();
        service->SetCatalog(std::move(next));
        health->SetServingStatus(kServiceName, serving);
      },
      catalog_options);
  health->SetServingStatus(kServiceName, loaded->serving());
  spdlog::info("{}: {} models, {} maps loaded in {:.2f} s; {}",
               loaded->serving() ? "SERVING" : "NOT_SERVING (no model or no map; reload to serve)",
               loaded->models().size(), loaded->maps().size(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count(),
               exposer_ != nullptr ? absl::StrCat("metrics on port ", metrics_port_)
                                   : std::string("metrics off (no --metrics-listen)"));
  return absl::OkStatus();
}

void LcplanServer::Shutdown() {
  sync::MutexLock lock(&shutdown_mu_);
  if (shut_down_) return;
  shut_down_ = true;
  if (reloader_ != nullptr) reloader_->Stop();  // no rescan from here on
  if (server_ != nullptr) {
    server_->GetHealthCheckService()->Shutdown();  // every name NOT_SERVING, at once
    service_->StartDrain();
    pool_->Close();
    const int busy = pool_->busy();
    if (busy > 0)
      spdlog::info("draining: waiting up to {} ms for {} plans", options_.shutdown_grace_ms, busy);
    if (!pool_->WaitIdle(options_.shutdown_grace_ms)) {
      spdlog::warn("grace period over: cancelling {} running plans", pool_->busy());
    }
    service_->CancelAll();
    pool_->WaitIdle(60000);
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
    server_->Wait();
    spdlog::info("stopped");
  }
  exposer_.reset();
}

LcplanServer::~LcplanServer() {
  Shutdown();
  // Members go in reverse order: the gRPC server before the service, the pool after both.
  server_.reset();
}

}  // namespace lcplan::server
