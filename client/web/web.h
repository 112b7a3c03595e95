// `lcplan web`: a page that shows the planner at work, served on the client side (the planner
// service stays gRPC-only). It serves the page's own files (compiled into the program: nothing
// else of the file system is served) and a small JSON API it translates to gRPC calls to the one
// configured --server:
//
//   GET  /api/health        {"server", "status": "SERVING" | "NOT_SERVING" | ..., "error"?}
//   GET  /api/maps          ListMaps (as `lcplan maps --json`), each with "map_file" (found or "")
//   GET  /api/models        ListModels (as `lcplan models --json`)
//   GET  /api/planners      the planners PlanRequest.planner accepts
//   GET  /api/map-cells?name=MAP   the map file's cells, one byte each (web/api.h MapCellBytes)
//   POST /api/plan          body: a PlanRequest in JSON; answer: server-sent events, one
//                           "improvement" per PlanStream improvement as it arrives (as `lcplan
//                           stream --json` prints it), then "final" (the final answer with its
//                           samples), or "error" ({"error": {code, code_name, message}})
//   GET  /api/experiments   the experiments under --experiments (web/api.h ExperimentsJson)
//   GET  /api/experiment?name=N&robot=R[&map=M]   one experiment's curves
//
// Errors are JSON {"error": {...}} with an HTTP status (400 bad request, 403 refused host or
// origin, 404 unknown name, 502 the planner service failed: its gRPC status and message).
//
// Security: it binds loopback unless --allow-remote is given (the page has no authentication);
// bound to loopback it answers only requests whose Host is a loopback name (no DNS rebinding) and
// refuses a POST whose Origin is another site's; map files are read only from --map-dir by the
// names the server lists, experiments only from --experiments by the names listed there.
#ifndef LCPLAN_CLIENT_WEB_WEB_H_
#define LCPLAN_CLIENT_WEB_WEB_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/commands.h"
#include "lcplan/map/map_dir.h"

namespace lcplan::client::web {

struct WebFlags {
  std::string listen = "127.0.0.1:8080";      // HOST:PORT; port 0: one the kernel picks
  bool allow_remote = false;                  // allow a non-loopback --listen
  std::string map_dir = map::kDefaultMapDir;  // the map files the server's bundles come from
  std::string experiments;                    // "" : no results view
};

// "127.0.0.1:8080" -> host and port; "[::1]:8080" -> "::1". kInvalidArgument naming --listen on
// anything else, and on a host that is not loopback unless allow_remote.
struct ListenAddress {
  std::string host;
  int port = 0;
  bool loopback = false;
};
absl::StatusOr<ListenAddress> ParseListen(const std::string& listen, bool allow_remote);

class WebServer {
 public:
  // Checks the flags and makes the channel to common.server (nothing is sent yet). Errors:
  // kInvalidArgument naming the flag.
  static absl::StatusOr<std::unique_ptr<WebServer>> Create(const CommonFlags& common,
                                                           const WebFlags& flags);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds the listening socket; returns the port (the kernel's choice for port 0). Call once.
  absl::StatusOr<int> Bind();
  // Serves on the bound socket until Stop; each request on one of the HTTP library's pool
  // threads. Returns false when serving failed.
  bool Serve();
  // Stops serving (any thread); Serve returns once open requests end (a streamed plan ends at its
  // budget, or at once when its page has gone).
  void Stop();

 private:
  struct Impl;
  explicit WebServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// `lcplan web`: serves until SIGINT or SIGTERM; exit 0 then, 2 on bad flags or a failed bind.
int RunWeb(const CommonFlags& common, const WebFlags& flags);

}  // namespace lcplan::client::web

#endif  // LCPLAN_CLIENT_WEB_WEB_H_
