// lcplan: the thin command-line client of lcplan-server. `lcplan --help`, `lcplan plan --help`.
#include <string>

#include "CLI/CLI.hpp"
#include "client/commands.h"
#include "client/drive/command.h"
#include "client/experiment/report.h"
#include "client/experiment/run.h"
#include "client/web/web.h"

namespace {

using lcplan::client::CommonFlags;

void AddCommon(CLI::App* cmd, CommonFlags* common) {
  cmd->add_option("--server", common->server,
                  "server address; a comma-separated IP:port list balances round_robin")
      ->capture_default_str();
  cmd->add_flag("--json", common->json, "one JSON object per line on stdout");
  cmd->add_option("--deadline-ms", common->deadline_ms,
                  "RPC deadline, ms (default: 10000; plans: budget + 10000)");
  cmd->add_option("--service-config", common->channel.service_config,
                  "gRPC service config JSON file (default: deploy/service-config.json as built "
                  "in: round_robin, retries; none: no service config)");
  cmd->add_option("--tls-ca", common->channel.tls_ca,
                  "TLS: PEM CA that signed the server's certificate (default: plaintext)");
  cmd->add_option("--tls-cert", common->channel.tls_cert,
                  "mutual TLS: PEM client certificate chain (with --tls-key)");
  cmd->add_option("--tls-key", common->channel.tls_key, "mutual TLS: PEM client private key");
}

void AddPlanFlags(CLI::App* cmd, lcplan::client::PlanFlags* p) {
  cmd->add_option("--map", p->map, "map name (lcplan maps)")->required();
  cmd->add_option("--model", p->model, "controller model name (lcplan models)")->required();
  cmd->add_option("--planner", p->planner, "dirt_rand, dirt_lc, dirt_ma, rrt_lc, sst or rrt")
      ->capture_default_str();
  cmd->add_option("--blossom", p->blossom, "blossom size 1..64 (0: planner default)");
  cmd->add_option("--param", p->params, "planner parameter name=value (repeatable)");
  cmd->add_option("--start", p->start, "x,y,theta[,v_l,v_r] (metres, radians, m/s)")->required();
  cmd->add_option("--goal", p->goal, "x,y[,theta]")->required();
  cmd->add_option("--tolerance-m", p->tolerance_m, "goal position tolerance, m")
      ->capture_default_str();
  cmd->add_option("--budget-ms", p->budget_ms, "planning time budget, ms")->capture_default_str();
  cmd->add_option("--max-iterations", p->max_iterations, "iteration cap (0: none)");
  cmd->add_option("--seed", p->seed, "random seed (default: the server picks one)");
  cmd->add_flag("--stop-at-first-solution", p->stop_at_first_solution,
                "stop at the first exact solution");
  cmd->add_option("--target-cost-ratio", p->target_cost_ratio,
                  "DIRT planners: stop at the first exact solution within this ratio (>= 1) of "
                  "the answer's lower bound (0: off)")
      ->capture_default_str();
  cmd->add_option("--request-id", p->request_id, "id echoed in the response and server logs");
  cmd->add_option("--sample-period-s", p->sample_period_s,
                  "also answer the states every this many seconds (a multiple of the model's "
                  "step; 0: off)");
}

void AddDrawFlags(CLI::App* cmd, lcplan::client::PlanCommandFlags* f) {
  cmd->add_option("--png", f->png,
                  "draw the map and the path into this PNG (SVG if it ends in .svg); asks for "
                  "samples every model step unless --sample-period-s is given");
  cmd->add_option("--csv", f->csv,
                  "write the samples (--sample-period-s) as CSV with a header naming the units");
  cmd->add_option("--map-file", f->map_file,
                  "the map file to draw and check: the .map, ROS map .yaml or .png/.pgm the "
                  "map's bundle was made from (default: <map-dir>/<map>.map, .yaml, .yml, .png "
                  "or .pgm, the first that exists)");
  cmd->add_option("--map-dir", f->map_dir, "where the map files are (see --map-file)")
      ->capture_default_str();
  cmd->add_option("--obstacles", f->obstacles,
                  "request obstacles: a YAML or JSON file with `obstacles: [...]` (discs, "
                  "polygons; static, `velocity` or timed `path`) and optionally "
                  "`safety_margin_m`, in planner.proto's field names (examples/obstacles/)");
  cmd->add_option("--occupancy", f->occupancy,
                  "a local occupancy patch: a map_server YAML (+ PGM/PNG) in the map's frame, "
                  "merged with the map for this request (unknown counts as blocked)");
  cmd->add_flag("--check", f->check,
                "check the answer with the independent checker (map or --map-file, obstacles, "
                "patch, start, goal); exit 3 if it rejects it");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lcplan: client of lcplan-server (lcplan.v1.Planner over gRPC)"};
  app.require_subcommand(1);
  CommonFlags common;
  int code = 0;

  lcplan::client::HealthFlags health;
  CLI::App* h = app.add_subcommand("health", "exit 0 iff the planner service is SERVING");
  AddCommon(h, &common);
  h->add_option("--service", health.service, "health-check service name")->capture_default_str();
  h->add_option("--wait-ms", health.wait_ms, "keep asking until SERVING or this much time passed");
  h->callback([&] { code = lcplan::client::RunHealth(common, health); });

  CLI::App* maps = app.add_subcommand("maps", "the map bundles the server has loaded");
  AddCommon(maps, &common);
  maps->callback([&] { code = lcplan::client::RunMaps(common); });

  CLI::App* models = app.add_subcommand("models", "the controller models (and robots) loaded");
  AddCommon(models, &common);
  models->callback([&] { code = lcplan::client::RunModels(common); });

  lcplan::client::PlanCommandFlags plan;
  CLI::App* p = app.add_subcommand("plan", "plan one trajectory");
  AddCommon(p, &common);
  AddPlanFlags(p, &plan.plan);
  AddDrawFlags(p, &plan);
  p->callback([&] { code = lcplan::client::RunPlan(common, plan); });

  CLI::App* s = app.add_subcommand("stream", "plan, printing every improved solution");
  AddCommon(s, &common);
  AddPlanFlags(s, &plan.plan);
  AddDrawFlags(s, &plan);
  s->callback([&] { code = lcplan::client::RunStream(common, plan); });

  lcplan::client::PredictFlags predict;
  CLI::App* pr = app.add_subcommand("predict", "ask the learned controller (a batch of queries)");
  AddCommon(pr, &common);
  pr->add_option("--model", predict.model, "controller model name")->required();
  pr->add_option("--state", predict.states, "x,y,theta[,v_l,v_r] (repeatable)")->required();
  pr->add_option("--waypoint", predict.waypoints, "x,y,theta[,v_l,v_r] (repeatable)")->required();
  pr->callback([&] { code = lcplan::client::RunPredict(common, predict); });

  lcplan::client::LoadFlags load;
  CLI::App* l = app.add_subcommand("load", "load-test the server (bounded in time and count)");
  AddCommon(l, &common);
  l->add_option("--rpc", load.rpc, "predict, plan or list_models")->capture_default_str();
  auto* conc = l->add_option("--concurrency", load.concurrency, "closed loop: calls in flight")
                   ->capture_default_str();
  l->add_option("--rate", load.rate_rps, "open loop: calls per second")->excludes(conc);
  l->add_option("--duration-s", load.duration_s, "stop issuing after this long");
  l->add_option("--count", load.count, "stop issuing after this many calls");
  l->add_option("--batch", load.batch, "predict: queries per request")->capture_default_str();
  l->add_option("--max-attempts", load.max_attempts,
                "attempts per call: UNAVAILABLE and RESOURCE_EXHAUSTED are retried with backoff "
                "within the call's deadline (the report's retries; the service config's own "
                "retries happen inside each attempt and are not counted)")
      ->capture_default_str();
  l->add_flag("--allow-failures", load.allow_failures,
              "exit 0 even when calls failed (default: exit 1 when any call is not OK)");
  l->add_option("--model", load.predict.model, "predict/plan: model name");
  l->add_option("--state", load.predict.states, "predict: state");
  l->add_option("--waypoint", load.predict.waypoints, "predict: waypoint");
  l->add_option("--map", load.plan.map, "plan: map name");
  l->add_option("--planner", load.plan.planner, "plan: planner")->capture_default_str();
  l->add_option("--blossom", load.plan.blossom, "plan: blossom size");
  l->add_option("--param", load.plan.params, "plan: planner parameter name=value");
  l->add_option("--start", load.plan.start, "plan: start state");
  l->add_option("--goal", load.plan.goal, "plan: goal x,y[,theta]");
  l->add_option("--tolerance-m", load.plan.tolerance_m, "plan: goal tolerance, m")
      ->capture_default_str();
  l->add_option("--budget-ms", load.plan.budget_ms, "plan: budget, ms")->capture_default_str();
  l->add_option("--max-iterations", load.plan.max_iterations, "plan: iteration cap");
  l->add_option("--seed", load.plan.seed, "plan: seed");
  l->callback([&] {
    load.plan.model = load.predict.model;
    code = lcplan::client::RunLoad(common, load);
  });

  lcplan::client::drive::DriveFlags drive;
  CLI::App* dr = app.add_subcommand(
      "drive", "closed loop: drive a scenario, replanning every period; report as JSON");
  AddCommon(dr, &common);
  dr->add_option("scenario", drive.scenario, "scenario YAML (bench/scenarios/)")->required();
  dr->add_flag("--realtime", drive.realtime,
               "pace the loop to the wall clock (default: as fast as the server answers)");
  dr->add_option("--svg", drive.svg, "write the run as an animated SVG (SMIL) here");
  dr->add_option("--svg-still-at-s", drive.svg_still_at_s,
                 "with --svg: a still frame at this time instead of the animation");
  dr->add_option("--prediction", drive.prediction,
                 "perfect | constant_velocity: what the robot assumes of obstacles' motion "
                 "(default: the scenario's)");
  dr->add_option("--switch-margin", drive.switch_margin,
                 "PlanRequest.switch_margin of every replan, in [0, 1) (default: the scenario's)");
  dr->add_option("--noise", drive.noise,
                 "actuation noise: std-dev as a fraction of the control bound (default: the "
                 "scenario's actuation_noise)");
  dr->add_option("--noise-seed", drive.noise_seed, "seed of the actuation noise")
      ->capture_default_str();
  dr->add_option("--map-dir", drive.map_dir,
                 "where <map>.map is (when the scenario has no map_file)")
      ->capture_default_str();
  dr->callback([&] { code = lcplan::client::drive::RunDrive(common, drive); });

  lcplan::client::drive::GenerateFlags gen;
  CLI::App* dg = app.add_subcommand(
      "drive-scenarios", "generate seeded drive scenarios: people crossing an obstacle-free route");
  AddCommon(dg, &common);
  dg->add_option("--map", gen.map, "map name (lcplan maps)")->required();
  dg->add_option("--model", gen.model, "model name (lcplan models)")->capture_default_str();
  dg->add_option("--count", gen.count, "scenarios to write")->capture_default_str();
  dg->add_option("--seed", gen.seed, "generator seed")->capture_default_str();
  dg->add_option("--out", gen.out_dir, "output directory")->required();
  dg->add_option("--map-dir", gen.map_dir, "where <map>.map is")->capture_default_str();
  dg->add_option("--people-min", gen.people_min, "fewest people a scenario")->capture_default_str();
  dg->add_option("--people-max", gen.people_max, "most people a scenario")->capture_default_str();
  dg->add_option("--turn-share", gen.turn_share,
                 "share of people who walk along the street first and turn to cross the route")
      ->capture_default_str();
  dg->add_option("--min-distance-m", gen.min_distance_m, "shortest start-goal distance, m")
      ->capture_default_str();
  dg->add_option("--max-distance-m", gen.max_distance_m, "longest start-goal distance, m")
      ->capture_default_str();
  dg->add_option("--route-budget-ms", gen.route_budget_ms, "the obstacle-free plan's budget, ms")
      ->capture_default_str();
  dg->add_option("--replan-period-s", gen.replan_period_s, "the scenarios' replan period, s")
      ->capture_default_str();
  dg->add_option("--budget-ms", gen.budget_ms, "the scenarios' replan budget, ms")
      ->capture_default_str();
  dg->callback([&] { code = lcplan::client::drive::RunDriveScenarios(common, gen); });

  CLI::App* exp = app.add_subcommand("experiment", "run the paper's comparison; report on it");
  exp->require_subcommand(1);
  lcplan::client::experiment::RunFlags run;
  CLI::App* er = exp->add_subcommand("run", "make every run of a config (resumes into --out)");
  AddCommon(er, &common);
  er->add_option("--config", run.config, "experiment config (YAML or JSON)")->required();
  er->add_option("--out", run.out_dir, "output directory (config.json, runs.jsonl)")->required();
  er->add_option("--ompl-log", run.ompl_log,
                 "also write OMPL benchmark logs (FILE, or FILE_<robot>_<map> per pair)");
  er->add_option("--inflight", run.inflight,
                 "runs in flight (default: the config's inflight, else one per listed server)");
  bool no_progress = false;
  er->add_flag("--no-progress", no_progress, "no progress output on stderr");
  er->callback([&] {
    run.server = common.server;
    run.channel = common.channel;
    run.json = common.json;
    run.progress = !no_progress;
    code = lcplan::client::experiment::RunExperiment(run);
  });
  lcplan::client::experiment::ReportFlags report;
  CLI::App* ep = exp->add_subcommand("report", "tables and figures of an experiment directory");
  ep->add_option("--in", report.in_dir, "the experiment's --out directory")->required();
  ep->add_option("--out", report.out_dir, "where to write (default: --in)");
  ep->add_option("--map-dir", report.map_dir, "the .map files, for the path figure")
      ->capture_default_str();
  ep->add_option("--python", report.python, "python with matplotlib")->capture_default_str();
  ep->add_option(
      "--plot-script", report.plot_script,
      "the plot script (default: plot_experiment.py next to lcplan, else the source tree's)");
  bool no_figures = false;
  ep->add_flag("--no-figures", no_figures, "tables and curve data only");
  ep->callback([&] {
    report.figures = !no_figures;
    code = lcplan::client::experiment::RunReport(report);
  });

  lcplan::client::web::WebFlags web;
  CLI::App* w = app.add_subcommand(
      "web", "serve a page that plans on the server's maps and shows experiments (Ctrl-C stops)");
  AddCommon(w, &common);
  w->add_option("--listen", web.listen, "HOST:PORT of the page (loopback unless --allow-remote)")
      ->capture_default_str();
  w->add_flag("--allow-remote", web.allow_remote,
              "allow a --listen address that is not loopback (the page has no authentication)");
  w->add_option("--map-dir", web.map_dir,
                "the map files the server's bundles were made from (<map>.map, .yaml, .png, ...)")
      ->capture_default_str();
  w->add_option("--experiments", web.experiments,
                "an `lcplan experiment run --out` directory, or a directory of them: the results "
                "view");
  w->callback([&] { code = lcplan::client::web::RunWeb(common, web); });

  CLI11_PARSE(app, argc, argv);
  return code;
}
