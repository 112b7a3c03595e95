#include "client/web/web.h"

#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "client/json.h"
#include "client/requests.h"
#include "client/web/api.h"
#include "client/web/assets.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "httplib.h"
#include "lcplan/sync/mutex.h"
#include "lcplan/v1/planner.grpc.pb.h"

namespace lcplan::client::web {
namespace {

namespace fs = std::filesystem;
using grpc::health::v1::Health;
using grpc::health::v1::HealthCheckRequest;
using grpc::health::v1::HealthCheckResponse;

constexpr double kListDeadlineMs = 5000.0;
constexpr double kHealthDeadlineMs = 2000.0;
// A plan's deadline is its budget plus this (the server's answer arrives at the budget).
constexpr double kPlanDeadlineSlackMs = 10000.0;
// The largest request body (the planner service's own message limit).
constexpr size_t kMaxBodyBytes = 8u << 20;
// Messages relayed from one PlanStream at most (improvements are coalesced by the server).
constexpr int kMaxStreamMessages = 100000;
constexpr const char* kHealthService = "lcplan.v1.Planner";

void ReplyJson(httplib::Response& res, int http_status, const std::string& json_text) {
  res.status = http_status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(json_text, "application/json");
}
void ReplyJson(httplib::Response& res, int http_status, const Json& json) {
  ReplyJson(res, http_status, json.dump());
}
void ReplyWebError(httplib::Response& res, int http_status, const std::string& code_name,
                   const std::string& message) {
  ReplyJson(res, http_status, ErrorJson(0, code_name, message, "web"));
}

// The readable map file of `map` in map_dir ("" when there is none; `tried` lists the paths).
std::string FindMapFile(const std::string& map_dir, const std::string& map, std::string* tried) {
  return IsSafeName(map) ? FindMapFileInDir(map_dir, map, tried) : "";
}

}  // namespace

absl::StatusOr<ListenAddress> ParseListen(const std::string& listen, bool allow_remote) {
  const size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size()) {
    return absl::InvalidArgumentError("--listen " + listen + ": want HOST:PORT");
  }
  ListenAddress out;
  out.host = listen.substr(0, colon);
  if (out.host.size() > 2 && out.host.front() == '[' && out.host.back() == ']') {
    out.host = out.host.substr(1, out.host.size() - 2);
  }
  const std::string port = listen.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) > 65535) {
    return absl::InvalidArgumentError("--listen " + listen + ": the port is not 0..65535");
  }
  out.port = std::stoi(port);
  out.loopback = out.host == "localhost" || out.host == "::1" || out.host.rfind("127.", 0) == 0;
  if (out.host == "localhost") out.host = "127.0.0.1";
  if (!out.loopback && !allow_remote) {
    return absl::InvalidArgumentError(
        "--listen " + listen +
        " is not a loopback address: the page has no authentication; pass --allow-remote to "
        "serve it to the network anyway");
  }
  return out;
}

// Everything the server holds. The stubs are thread-safe; the cell cache is guarded by mu.
struct WebServer::Impl {
  CommonFlags common;
  WebFlags flags;
  ListenAddress address;
  int port = 0;
  std::unique_ptr<v1::Planner::Stub> planner;
  std::unique_ptr<Health::Stub> health;
  httplib::Server http;
  sync::Mutex mu;
  std::map<std::string, std::shared_ptr<const std::string>> cells GUARDED_BY(mu);
  // Serve and Stop may race (Stop before the library listens would be lost): see Stop.
  std::atomic<bool> serve_called{false}, serve_returned{false}, stop_requested{false};

  void Routes();
  httplib::Server::HandlerResponse Guard(const httplib::Request& req, httplib::Response& res);
  void GetHealth(httplib::Response& res);
  bool ListMaps(v1::ListMapsResponse* maps, httplib::Response& res);
  void GetMaps(httplib::Response& res);
  void GetModels(httplib::Response& res);
  void GetMapCells(const httplib::Request& req, httplib::Response& res);
  // The cells of the server's map `name` from its map file, cached; null (replied) on failure.
  std::shared_ptr<const std::string> LoadMapCells(const std::string& name, httplib::Response& res);
  void PostPlan(const httplib::Request& req, httplib::Response& res);
  bool StreamPlan(const v1::PlanRequest& request, httplib::DataSink& sink);
  void GetExperiments(httplib::Response& res);
  void GetExperiment(const httplib::Request& req, httplib::Response& res);
};

httplib::Server::HandlerResponse WebServer::Impl::Guard(const httplib::Request& req,
                                                        httplib::Response& res) {
  const std::string host = req.get_header_value("Host");
  if (address.loopback && !IsLoopbackHost(host, address.host, port)) {
    ReplyWebError(res, 403, "PERMISSION_DENIED",
                  "Host \"" + host + "\" is not this loopback server's address");
    return httplib::Server::HandlerResponse::Handled;
  }
  if (req.method == "POST" && req.has_header("Origin") &&
      req.get_header_value("Origin") != "http://" + host) {
    ReplyWebError(res, 403, "PERMISSION_DENIED",
                  "Origin \"" + req.get_header_value("Origin") + "\" is not this page's");
    return httplib::Server::HandlerResponse::Handled;
  }
  return httplib::Server::HandlerResponse::Unhandled;
}

void WebServer::Impl::GetHealth(httplib::Response& res) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, DeadlineMs(common, kHealthDeadlineMs));
  HealthCheckRequest request;
  request.set_service(kHealthService);
  HealthCheckResponse response;
  const grpc::Status status = health->Check(&ctx, request, &response);
  Json out = {{"server", common.server}};
  if (status.ok()) {
    out["status"] = HealthCheckResponse::ServingStatus_Name(response.status());
  } else {
    out["status"] = status.error_code() == grpc::StatusCode::UNAVAILABLE ||
                            status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED
                        ? "UNREACHABLE"
                        : "ERROR";
    out.update(StatusErrorJson(status));
  }
  ReplyJson(res, 200, out);
}

bool WebServer::Impl::ListMaps(v1::ListMapsResponse* maps, httplib::Response& res) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, DeadlineMs(common, kListDeadlineMs));
  const grpc::Status status = planner->ListMaps(&ctx, v1::ListMapsRequest(), maps);
  if (!status.ok()) ReplyJson(res, 502, StatusErrorJson(status));
  return status.ok();
}

void WebServer::Impl::GetMaps(httplib::Response& res) {
  v1::ListMapsResponse maps;
  if (!ListMaps(&maps, res)) return;
  Json out = Json::parse(MapsJson(maps));
  for (Json& m : out["maps"]) {
    std::string tried;
    m["map_file"] = FindMapFile(flags.map_dir, m.value("name", ""), &tried);
  }
  ReplyJson(res, 200, out);
}

void WebServer::Impl::GetModels(httplib::Response& res) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx, DeadlineMs(common, kListDeadlineMs));
  v1::ListModelsResponse models;
  const grpc::Status status = planner->ListModels(&ctx, v1::ListModelsRequest(), &models);
  if (!status.ok()) return ReplyJson(res, 502, StatusErrorJson(status));
  ReplyJson(res, 200, ModelsJson(models));
}

void WebServer::Impl::GetMapCells(const httplib::Request& req, httplib::Response& res) {
  const std::string name = req.get_param_value("name");
  std::shared_ptr<const std::string> bytes;
  {
    sync::MutexLock lock(&mu);
    if (auto it = cells.find(name); it != cells.end()) bytes = it->second;
  }
  if (!bytes) bytes = LoadMapCells(name, res);  // a cached name was checked when it was loaded
  if (bytes) res.set_content(*bytes, "application/octet-stream");
}

std::shared_ptr<const std::string> WebServer::Impl::LoadMapCells(const std::string& name,
                                                                 httplib::Response& res) {
  v1::ListMapsResponse maps;
  if (!ListMaps(&maps, res)) return nullptr;
  const v1::MapInfo* info = nullptr;
  for (const v1::MapInfo& m : maps.maps()) {
    if (m.name() == name) info = &m;
  }
  if (info == nullptr) {
    ReplyWebError(res, 404, "NOT_FOUND", "the server has no map \"" + name + "\"");
    return nullptr;
  }
  std::string tried;
  const std::string file = FindMapFile(flags.map_dir, name, &tried);
  if (file.empty()) {
    ReplyWebError(res, 404, "NOT_FOUND",
                  "no map file of \"" + name + "\" (tried " + tried +
                      "); start lcplan web with --map-dir DIR, the directory of the files the "
                      "server's bundles were made from");
    return nullptr;
  }
  absl::StatusOr<DrawnMap> drawn = LoadDrawnMap(file, *info);
  if (!drawn.ok()) {
    ReplyWebError(res, 500, "INTERNAL", drawn.status().ToString());
    return nullptr;
  }
  auto bytes = std::make_shared<const std::string>(MapCellBytes(*drawn));
  sync::MutexLock lock(&mu);
  cells[name] = bytes;
  return bytes;
}

void WebServer::Impl::PostPlan(const httplib::Request& req, httplib::Response& res) {
  absl::StatusOr<v1::PlanRequest> request = ParsePlanRequest(req.body);
  if (!request.ok()) {
    return ReplyWebError(res, 400, "INVALID_ARGUMENT", std::string(request.status().message()));
  }
  auto shared = std::make_shared<const v1::PlanRequest>(*std::move(request));
  res.set_header("Cache-Control", "no-store");
  res.set_chunked_content_provider("text/event-stream",
                                   [this, shared](size_t /*offset*/, httplib::DataSink& sink) {
                                     return StreamPlan(*shared, sink);
                                   });
}

// Relays one PlanStream as events; false (the stream cancelled) when the page has gone.
bool WebServer::Impl::StreamPlan(const v1::PlanRequest& request, httplib::DataSink& sink) {
  grpc::ClientContext ctx;
  SetDeadlineMs(&ctx,
                DeadlineMs(common, std::max(0.0, request.budget_ms()) + kPlanDeadlineSlackMs));
  const auto t0 = std::chrono::steady_clock::now();
  auto reader = planner->PlanStream(&ctx, request);
  v1::PlanProgress progress;
  bool gone = false, have_final = false;
  for (int n = 0; n < kMaxStreamMessages && reader->Read(&progress); ++n) {
    if (gone) continue;  // drain what is in flight after the cancel
    const double at_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::string event;
    if (progress.has_improvement()) {
      event = SseEvent("improvement", ImprovementJson(progress.improvement(), at_ms));
    } else if (progress.has_final()) {
      have_final = true;
      event = SseEvent("final", FinalJson(progress.final(), at_ms));
    }
    if (!event.empty() && !sink.write(event.data(), event.size())) {
      ctx.TryCancel();
      gone = true;
    }
  }
  grpc::Status status = reader->Finish();
  if (gone) return false;
  if (status.ok() && !have_final) {
    status = grpc::Status(grpc::StatusCode::INTERNAL, "the stream ended without a final answer");
  }
  if (!status.ok()) {
    const std::string event = SseEvent("error", StatusErrorJson(status).dump());
    sink.write(event.data(), event.size());
  }
  sink.done();
  return true;
}

void WebServer::Impl::GetExperiments(httplib::Response& res) {
  Json out = ExperimentsJson(flags.experiments);
  out["configured"] = !flags.experiments.empty();
  ReplyJson(res, 200, out);
}

void WebServer::Impl::GetExperiment(const httplib::Request& req, httplib::Response& res) {
  if (flags.experiments.empty()) {
    return ReplyWebError(res, 404, "NOT_FOUND",
                         "no experiments: start lcplan web with --experiments DIR");
  }
  absl::StatusOr<Json> curves =
      ExperimentCurvesJson(flags.experiments, req.get_param_value("name"),
                           req.get_param_value("robot"), req.get_param_value("map"));
  if (!curves.ok()) {
    return ReplyWebError(res, 404, "NOT_FOUND", std::string(curves.status().message()));
  }
  ReplyJson(res, 200, *curves);
}

void WebServer::Impl::Routes() {
  // SO_REUSEADDR only: the library's default adds SO_REUSEPORT, which would let a second process
  // bind the same port and take part of this page's connections.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  http.set_payload_max_length(kMaxBodyBytes);
  http.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                            {"Content-Security-Policy",
                             "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'"}});
  http.set_pre_routing_handler(
      [this](const httplib::Request& req, httplib::Response& res) { return Guard(req, res); });
  for (const Asset& asset : Assets()) {
    // The route is a regular expression: the path's dots escaped ("/app.js" only, not "/appXjs").
    std::string pattern;
    for (const char* c = asset.path; *c != '\0'; ++c)
      pattern += *c == '.' ? "\\." : std::string(1, *c);
    http.Get(pattern, [&asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset.body.data(), asset.body.size(), asset.content_type);
    });
  }
  using Req = const httplib::Request&;
  using Res = httplib::Response&;
  http.Get("/api/health", [this](Req, Res res) { GetHealth(res); });
  http.Get("/api/maps", [this](Req, Res res) { GetMaps(res); });
  http.Get("/api/models", [this](Req, Res res) { GetModels(res); });
  http.Get("/api/planners", [](Req, Res res) { ReplyJson(res, 200, PlannersJson()); });
  http.Get("/api/map-cells", [this](Req req, Res res) { GetMapCells(req, res); });
  http.Post("/api/plan", [this](Req req, Res res) { PostPlan(req, res); });
  http.Get("/api/experiments", [this](Req, Res res) { GetExperiments(res); });
  http.Get("/api/experiment", [this](Req req, Res res) { GetExperiment(req, res); });
  http.set_error_handler([](Req req, Res res) {
    if (!res.body.empty()) return;  // a handler's own error answer
    ReplyWebError(res, res.status, res.status == 404 ? "NOT_FOUND" : "ERROR",
                  "no such page or API: " + req.method + " " + req.path);
  });
}

absl::StatusOr<std::unique_ptr<WebServer>> WebServer::Create(const CommonFlags& common,
                                                             const WebFlags& flags) {
  absl::StatusOr<ListenAddress> address = ParseListen(flags.listen, flags.allow_remote);
  if (!address.ok()) return address.status();
  std::error_code ec;
  if (!flags.experiments.empty() && !fs::is_directory(flags.experiments, ec)) {
    return absl::InvalidArgumentError("--experiments " + flags.experiments + " is not a directory");
  }
  auto impl = std::make_unique<Impl>();
  impl->common = common;
  impl->flags = flags;
  impl->address = *address;
  std::string error;
  std::shared_ptr<grpc::Channel> channel = MakeChannel(common.server, common.channel, &error);
  // Health asks the server itself (no service config: its health checking must not hide a
  // NOT_SERVING answer), as `lcplan health` does.
  ChannelOptions direct = common.channel;
  direct.service_config = "none";
  std::shared_ptr<grpc::Channel> health =
      channel ? MakeChannel(common.server, direct, &error) : nullptr;
  if (!channel || !health) return absl::InvalidArgumentError(error);
  impl->planner = v1::Planner::NewStub(channel);
  impl->health = Health::NewStub(health);
  impl->Routes();
  return std::unique_ptr<WebServer>(new WebServer(std::move(impl)));
}

WebServer::WebServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WebServer::~WebServer() { Stop(); }

absl::StatusOr<int> WebServer::Bind() {
  const ListenAddress& a = impl_->address;
  const int port = a.port == 0 ? impl_->http.bind_to_any_port(a.host)
                               : (impl_->http.bind_to_port(a.host, a.port) ? a.port : -1);
  if (port <= 0) {
    return absl::UnavailableError("cannot listen on " + impl_->flags.listen +
                                  " (in use, or not an address of this machine)");
  }
  impl_->port = port;
  return port;
}

bool WebServer::Serve() {
  impl_->serve_called = true;
  const bool ok = impl_->stop_requested || impl_->http.listen_after_bind();
  impl_->serve_returned = true;
  return ok;
}

void WebServer::Stop() {
  impl_->stop_requested = true;
  // Serve may have been called and not be listening yet: the library's stop() would then be
  // lost, so wait (at most 5 s) until it listens or has returned.
  for (int i = 0;
       i < 500 && impl_->serve_called && !impl_->serve_returned && !impl_->http.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  impl_->http.stop();
}

int RunWeb(const CommonFlags& common, const WebFlags& flags) {
  // SIGINT and SIGTERM are taken by one thread (sigwait), blocked everywhere else (the mask is
  // inherited by every thread started from here on).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  absl::StatusOr<std::unique_ptr<WebServer>> server = WebServer::Create(common, flags);
  absl::StatusOr<int> port = server.ok() ? (*server)->Bind() : server.status();
  if (!port.ok()) {
    std::cerr << "usage: lcplan web: " << port.status().message() << "\n";
    return 2;
  }
  const ListenAddress address = *ParseListen(flags.listen, flags.allow_remote);
  const std::string host =
      address.host.find(':') != std::string::npos ? "[" + address.host + "]" : address.host;
  std::cout << "lcplan web: http://" << host << ":" << *port << "/ (planner service "
            << common.server << ")\n"
            << std::flush;
  std::atomic<bool> signalled{false};
  std::thread waiter([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    signalled = true;
    (*server)->Stop();
  });
  const bool served = (*server)->Serve();
  // Serving ended by itself: wake the waiter with a signal to it alone (a process-directed one
  // could reach a thread that does not block it and end the process).
  if (!signalled) pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  return served ? 0 : 1;
}

}  // namespace lcplan::client::web
