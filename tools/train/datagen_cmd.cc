#include <cstdio>
#include <optional>
#include <string>

#include "commands.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/train/datagen.h"
#include "progress.h"

namespace lcplan::train {

void AddDatagenCommand(CLI::App& app, DatagenArgs& a) {
  CLI::App* cmd = app.add_subcommand("datagen", "Generate the pruned control dataset (Alg. 2)");
  AddRobotChoice(cmd, &a.system, &a.robot_file);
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

int RunDatagen(DatagenArgs& a) {
  const absl::StatusOr<RobotDescription> description = ChooseRobot(a.system, a.robot_file);
  if (!description.ok()) {
    return Fail("datagen", description.status(), 2);
  }
  const dynamics::Robot& robot = description->robot;
  a.system = std::string(dynamics::SystemName(robot.system()));
  ProgressBar bar("datagen");
  a.options.progress = [&](double f) { bar.Update(f); };
  train::DatagenStats stats;
  absl::StatusOr<v1::ControlDataset> d = train::GenerateDataset(robot, a.options, &stats);
  bar.Finish();
  if (!d.ok()) {
    return Fail("datagen", d.status());
  }
  *d->mutable_robot() = ToProto(*description);  // the dynamics plus footprint and name
  if (absl::Status s = artifact::WriteArtifact(a.output, *d); !s.ok()) {
    return Fail("datagen", s);
  }
  const v1::VelocityHistogram& h = d->velocity_histogram();
  const dynamics::Epsilon eps = train::EffectiveEpsilon(robot, a.options);
  if (a.json) {
    Json j;
    j["system"] = a.system;
    j["output"] = a.output;
    j["seed"] = a.options.seed;
    j["threads"] = stats.threads;
    j["controls_compared"] = stats.controls_compared;
    j["discretized_controls"] = stats.discretized_controls;
    j["random_controls"] = stats.random_controls;
    j["kept"] = stats.kept;
    j["kept_fraction"] = stats.kept_fraction;
    j["elapsed_s"] = stats.elapsed_s;
    j["epsilon"] = {{"e_m", eps.e_m}, {"r_rad", eps.r_rad}, {"v_mps", eps.v_mps}};
    j["dispersion"] = {{"e_m", stats.dispersion_e_m},
                       {"r_rad", stats.dispersion_r_rad},
                       {"v_mps", stats.dispersion_v_mps},
                       {"probe_coverage", stats.probe_coverage}};
    j["origins"] = d->info().origins();
    j["velocity_histogram"] = {
        {"bins", h.bins()},
        {"v_min_mps", h.v_min_mps()},
        {"v_max_mps", h.v_max_mps()},
        {"counts", std::vector<int64_t>(h.counts().begin(), h.counts().end())}};
    PrintJsonLine(j);
  } else {
    std::printf("datagen %s: %llu controls compared, %llu kept (%.2f%%) in %.2f s -> %s\n",
                a.system.c_str(), static_cast<unsigned long long>(stats.controls_compared),
                static_cast<unsigned long long>(stats.kept), 100.0 * stats.kept_fraction,
                stats.elapsed_s, a.output.c_str());
  }
  return 0;
}

}  // namespace lcplan::train
