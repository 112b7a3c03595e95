// Training-data generation for the learned controller (the paper's "Dataset construction":
// Alg. 2 GENERATE-CTRL-DATA with DISCRETIZE-CTRLS, PROPAGATE-AND-PRUNE and SAMPLE-PROP-PRUNE, and
// Alg. 1 CTRL-RESOLUTION).
//
// From an origin (0, 0, 0) (second order: with sampled initial wheel speeds, each pair a separate
// origin with its own pruned set), constant controls are propagated for every whole number of
// steps in the robot's duration range, and among end states within epsilon of each other (the
// paper's d < eps: every part under its own epsilon) only the shortest-duration one is kept:
//   1. DISCRETIZE-CTRLS: per duration t, the resolution N_i(t) of each control axis is Alg. 1
//      (the smallest N >= n_min such that a step of range/N on axis i, the other axis at its
//      minimum, moves the end state less than eps_E), rounded up to a power of two so the grids
//      nest and one propagation to t_max serves every duration.
//   2. PROPAGATE-AND-PRUNE: candidates in order of increasing duration; one is kept iff no kept
//      state lies within epsilon (so the kept set is epsilon-separated and each kept state is the
//      shortest-duration one of its epsilon-ball).
//   3. SAMPLE-PROP-PRUNE: random controls (uniform over the control box, each propagated through
//      every duration) fill the gaps; a candidate is compared against at least min_neighbours kept
//      states (the grid search widens until it has), rejected if a kept state within epsilon is no
//      slower, else it replaces every (slower) kept state within epsilon.
// Nearest-neighbour queries use a grid hash on (x, y) with eps_E cells, never a linear scan.
//
// Determinism: the result depends only on the robot, the options and the seed, never on the
// thread count (work is split into fixed chunks with their own seeded streams; pruning runs in a
// fixed order). Thread-safety: GenerateDataset keeps no shared state; concurrent calls are safe.
#ifndef LCPLAN_TRAIN_DATAGEN_H_
#define LCPLAN_TRAIN_DATAGEN_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lcplan/dynamics/dynamics.h"
#include "lcplan/v1/artifacts.pb.h"

namespace lcplan::train {

struct DatagenOptions {
  // Pruning thresholds. A part <= 0 here means "use the paper's value" (dynamics::PaperEpsilon).
  dynamics::Epsilon epsilon{0.0, 0.0, 0.0};
  // Total candidates (control, duration pairs) to compare, both phases together; the random phase
  // gets what the discretised phase leaves (at least random_share_min of it). 0: 600,000 first
  // order, 2,400,000 second order.
  uint64_t controls = 0;
  uint64_t seed = 1;
  // Worker threads; 0 = std::thread::hardware_concurrency().
  int threads = 0;
  // Random phase: each candidate is compared against at least this many kept states.
  int min_neighbours = 8;
  // Second order: initial wheel-speed pairs, stratified over [-v_max, v_max]^2 (a jittered
  // sqrt(origins) x sqrt(origins) grid; rounded to a square). First order always uses 1.
  int origins = 64;
  // Alg. 1 bounds: N starts at n_min; N is capped at n_max.
  int resolution_min = 2;
  int resolution_max = 256;
  // Least share of `controls` given to the random phase.
  double random_share_min = 0.25;
  // Probe states (random reachable states) used to measure the dispersion.
  int probes = 20000;
  // Velocity histogram bins per axis (second order).
  int velocity_bins = 14;
  // Reachable-region grid over (delta_r, delta_phi, delta_theta).
  int region_bins_r = 24;
  int region_bins_phi = 48;
  int region_bins_theta = 24;
  // Called now and then with the fraction done, in [0, 1] (from worker threads, one call at a
  // time). May be empty.
  std::function<void(double)> progress;
};

// Statistics of a run (also stored in the dataset's DatagenInfo).
struct DatagenStats {
  uint64_t controls_compared = 0;  // candidates checked against the kept set, both phases
  uint64_t discretized_controls = 0;
  uint64_t random_controls = 0;
  uint64_t kept = 0;
  double kept_fraction = 0.0;
  double elapsed_s = 0.0;
  // Dispersion over the probe set: largest nearest-kept distance per part (see the proto).
  double dispersion_e_m = 0.0;
  double dispersion_r_rad = 0.0;
  double dispersion_v_mps = 0.0;
  // Share of probes with a kept state within epsilon.
  double probe_coverage = 0.0;
  int threads = 1;
};

// Runs Alg. 2 for `robot`. Errors: kInvalidArgument for bad options (naming the option).
absl::StatusOr<v1::ControlDataset> GenerateDataset(const dynamics::Robot& robot,
                                                   const DatagenOptions& options,
                                                   DatagenStats* stats = nullptr);

// Alg. 1 CTRL-RESOLUTION: the control resolution of axis `axis` (0 left, 1 right) for a
// duration of `steps` steps from `start`; see the file comment. In [n_min, n_max].
int CtrlResolution(const dynamics::Robot& robot, const dynamics::State& start, int axis, int steps,
                   double epsilon_e_m, int n_min, int n_max);

// The epsilon actually used for `options` (paper values filled in).
dynamics::Epsilon EffectiveEpsilon(const dynamics::Robot& robot, const DatagenOptions& options);

}  // namespace lcplan::train

#endif  // LCPLAN_TRAIN_DATAGEN_H_
