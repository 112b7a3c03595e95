#include <cstdio>
#include <optional>
#include <string>

#include "absl/strings/str_format.h"
#include "commands.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/train/datagen.h"
#include "progress.h"

namespace lcplan::train {

void AddDatagenCommand(CLI::App& app, DatagenArgs& a) {
  CLI::App* cmd = app.add_subcommand("datagen", "Generate the pruned control dataset (Alg. 2)");
  CLI::Option* system = cmd->add_option(
      "--system", a.system, "first_order | second_order: a shipped robot (robots/<system>.yaml)");
  CLI::Option* robot =
      cmd->add_option("--robot", a.robot_file, "robot file (YAML or JSON, see robots/)");
  system->excludes(robot);
  robot->excludes(system);
  cmd->add_option("--controls", a.options.controls,
                  "candidates to compare, both phases (0: 600k first order, 2.4M second order)");
  cmd->add_option("--seed", a.options.seed, "random seed");
  cmd->add_option("--threads", a.options.threads, "worker threads (0: all cores)");
  cmd->add_option("--origins", a.options.origins, "second order: initial wheel-speed samples");
  cmd->add_option("--min-neighbours", a.options.min_neighbours,
                  "random phase: compare each candidate against at least this many");
  cmd->add_option("--eps-e", a.options.epsilon.e_m, "epsilon_E, m (0: paper value)");
  cmd->add_option("--eps-r", a.options.epsilon.r_rad, "epsilon_R, rad (0: paper value)");
  cmd->add_option("--eps-v", a.options.epsilon.v_mps, "epsilon_V, m/s (0: paper value)");
  cmd->add_option("--probes", a.options.probes, "probe states for the dispersion");
  cmd->add_option("-o,--output", a.output, "dataset file to write (*.lcd)")->required();
  cmd->add_flag("--json", a.json, "print one JSON line of results");
}

namespace {

// The robot of --robot FILE, or the shipped robot of --system; nullopt (after printing why) when
// neither or a bad one is given.
std::optional<RobotDescription> ChooseRobot(const DatagenArgs& a) {
  if (!a.robot_file.empty()) {
    absl::StatusOr<RobotDescription> d = LoadRobotFile(a.robot_file);
    if (d.ok()) return *d;
    std::fprintf(stderr, "lcplan-train datagen: %s\n", std::string(d.status().message()).c_str());
    return std::nullopt;
  }
  dynamics::System system;
  if (!dynamics::ParseSystem(a.system, &system)) {
    std::fprintf(stderr,
                 "lcplan-train datagen: give --robot FILE, or --system first_order or "
                 "second_order (not '%s')\n",
                 a.system.c_str());
    return std::nullopt;
  }
  return DefaultRobotDescription(system);
}

}  // namespace

int RunDatagen(DatagenArgs& a) {
  const std::optional<RobotDescription> description = ChooseRobot(a);
  if (!description) return 2;
  const dynamics::Robot& robot = description->robot;
  a.system = std::string(dynamics::SystemName(robot.system()));
  ProgressBar bar("datagen");
  a.options.progress = [&](double f) { bar.Update(f); };
  train::DatagenStats stats;
  absl::StatusOr<v1::ControlDataset> d = train::GenerateDataset(robot, a.options, &stats);
  bar.Finish();
  if (!d.ok()) {
    std::fprintf(stderr, "lcplan-train datagen: %s\n", std::string(d.status().message()).c_str());
    return 1;
  }
  *d->mutable_robot() = ToProto(*description);  // the dynamics plus footprint and name
  if (absl::Status s = artifact::WriteArtifact(a.output, *d); !s.ok()) {
    std::fprintf(stderr, "lcplan-train datagen: %s\n", std::string(s.message()).c_str());
    return 1;
  }
  const v1::VelocityHistogram& h = d->velocity_histogram();
  std::string counts;
  for (int i = 0; i < h.counts_size(); ++i) {
    counts += absl::StrFormat("%s%d", i ? "," : "", h.counts(i));
  }
  const dynamics::Epsilon eps = train::EffectiveEpsilon(robot, a.options);
  if (a.json) {
    absl::PrintF(
        "{\"system\":\"%s\",\"output\":\"%s\",\"seed\":%d,\"threads\":%d,\"controls_compared\":%d,"
        "\"discretized_controls\":%d,\"random_controls\":%d,\"kept\":%d,\"kept_fraction\":%.6f,"
        "\"elapsed_s\":%.3f,\"epsilon\":{\"e_m\":%.6g,\"r_rad\":%.6g,\"v_mps\":%.6g},"
        "\"dispersion\":{\"e_m\":%.6g,\"r_rad\":%.6g,\"v_mps\":%.6g,\"probe_coverage\":%.6f},"
        "\"origins\":%d,\"velocity_histogram\":{\"bins\":%d,\"v_min_mps\":%.6g,\"v_max_mps\":%.6g,"
        "\"counts\":[%s]}}\n",
        a.system, a.output, a.options.seed, stats.threads, stats.controls_compared,
        stats.discretized_controls, stats.random_controls, stats.kept, stats.kept_fraction,
        stats.elapsed_s, eps.e_m, eps.r_rad, eps.v_mps, stats.dispersion_e_m,
        stats.dispersion_r_rad, stats.dispersion_v_mps, stats.probe_coverage, d->info().origins(),
        h.bins(), h.v_min_mps(), h.v_max_mps(), counts);
  } else {
    std::printf("datagen %s: %llu controls compared, %llu kept (%.2f%%) in %.2f s -> %s\n",
                a.system.c_str(), static_cast<unsigned long long>(stats.controls_compared),
                static_cast<unsigned long long>(stats.kept), 100.0 * stats.kept_fraction,
                stats.elapsed_s, a.output.c_str());
  }
  return 0;
}

}  // namespace lcplan::train
