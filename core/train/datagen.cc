#include "lcplan/train/datagen.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>

#include "absl/strings/str_format.h"
#include "core/train/parallel.h"
#include "lcplan/learn/controller.h"
#include "lcplan/learn/random.h"
#include "lcplan/sync/mutex.h"

namespace lcplan::train {

using learn::MixSeed;
using learn::RobotToProto;
using learn::UniformIn;
using learn::UniformUnit;

namespace {

using dynamics::Control;
using dynamics::Robot;
using dynamics::State;

constexpr double kPi = std::numbers::pi;
// Random controls per chunk of the random phase (each chunk has its own seeded stream).
constexpr int kRandomChunk = 512;
// Rows of the control grid per generation task in the discretised phase.
constexpr int kGridRowsPerTask = 4;
// The grid search for min_neighbours widens to at most this ring.
constexpr int kMaxRing = 3;

struct Candidate {
  State end;
  Control u;
  int steps = 0;
};

// A grid hash on (x, y): dense cells of side cell_m over [-half, half]^2 (outside points go to
// the border cells, which keeps the 3x3 search exact).
class GridIndex {
 public:
  GridIndex(double cell_m, double half_m)
      : inv_cell_(1.0 / cell_m),
        half_(half_m),
        side_(static_cast<int>(std::ceil(2.0 * half_m / cell_m)) + 1),
        cells_(static_cast<size_t>(side_) * side_) {}

  void Insert(uint32_t id, const State& s) { cells_[Cell(s)].push_back(id); }
  void Remove(uint32_t id, const State& s) {
    std::vector<uint32_t>& c = cells_[Cell(s)];
    auto it = std::find(c.begin(), c.end(), id);
    if (it != c.end()) {
      *it = c.back();
      c.pop_back();
    }
  }
  // Calls fn(id) for every id in the cells of ring exactly `ring` around s's cell (ring 0: the
  // cell itself). Returns the number visited.
  template <typename F>
  int VisitRing(const State& s, int ring, F&& fn) const {
    const int cx = Coord(s.x), cy = Coord(s.y);
    int visited = 0;
    for (int y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= side_) continue;
      const bool edge_row = y == cy - ring || y == cy + ring;
      for (int x = cx - ring; x <= cx + ring; x += (edge_row || ring == 0) ? 1 : 2 * ring) {
        if (x < 0 || x >= side_) continue;
        for (uint32_t id : cells_[static_cast<size_t>(y) * side_ + x]) {
          fn(id);
          ++visited;
        }
      }
    }
    return visited;
  }

 private:
  int Coord(double v) const {
    const double c = std::floor((v + half_) * inv_cell_);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(side_ - 1)));
  }
  size_t Cell(const State& s) const { return static_cast<size_t>(Coord(s.y)) * side_ + Coord(s.x); }

  double inv_cell_;
  double half_;
  int side_;
  std::vector<std::vector<uint32_t>> cells_;
};

// dynamics::WithinEpsilon without square roots or wrapping calls (same result up to rounding at
// the boundary): the kept set and the candidates are compared tens of millions of times.
class FastEpsilon {
 public:
  explicit FastEpsilon(const dynamics::Epsilon& eps)
      : e2_(eps.e_m * eps.e_m), r_(eps.r_rad), v2_(eps.v_mps * eps.v_mps) {}
  bool Within(const State& a, const State& b) const {
    const double dx = a.x - b.x, dy = a.y - b.y;
    if (!(dx * dx + dy * dy < e2_)) return false;
    if (r_ > 0) {
      double d = std::abs(a.theta - b.theta);  // thetas in (-pi, pi]: d in [0, 2 pi)
      if (d > kPi) d = 2.0 * kPi - d;
      if (!(d < r_)) return false;
    }
    if (v2_ > 0) {
      const double dl = a.v_left - b.v_left, dr = a.v_right - b.v_right;
      if (!(dl * dl + dr * dr < v2_)) return false;
    }
    return true;
  }

 private:
  double e2_, r_, v2_;
};

// Per-part distances, with untested parts (eps <= 0) as 0.
struct PartDistances {
  double e, r, v;
};
PartDistances Distances(const State& a, const State& b, const dynamics::Epsilon& eps) {
  return {dynamics::DistanceE(a, b), eps.r_rad > 0 ? dynamics::DistanceR(a, b) : 0.0,
          eps.v_mps > 0 ? dynamics::DistanceV(a, b) : 0.0};
}

// The pruned set of one origin.
class OriginSet {
 public:
  OriginSet(const State& origin, const dynamics::Epsilon& eps, double half_m)
      : origin_(origin), eps_(eps), fast_(eps), grid_(eps.e_m, half_m) {}

  const State& origin() const { return origin_; }

  // PROPAGATE-AND-PRUNE rule (candidates arrive in increasing duration): keep iff no kept state
  // is within epsilon.
  void OfferDiscretized(const Candidate& c) {
    ++compared_;
    bool covered = false;
    for (int ring = 0; ring <= 1 && !covered; ++ring) {
      grid_.VisitRing(c.end, ring, [&](uint32_t id) {
        if (!covered && fast_.Within(c.end, kept_[id].end)) covered = true;
      });
    }
    if (!covered) Insert(c);
  }

  // SAMPLE-PROP-PRUNE rule: compared against >= min_neighbours kept states; rejected if a kept
  // state within epsilon is no slower, else replaces the (slower) kept states within epsilon.
  void OfferRandom(const Candidate& c, int min_neighbours) {
    ++compared_;
    within_.clear();
    bool dominated = false;
    int seen = 0;
    for (int ring = 0; ring <= 1; ++ring) {
      seen += grid_.VisitRing(c.end, ring, [&](uint32_t id) {
        if (fast_.Within(c.end, kept_[id].end)) {
          within_.push_back(id);
          if (kept_[id].steps <= c.steps) dominated = true;
        }
      });
    }
    for (int ring = 2; ring <= kMaxRing && seen < min_neighbours; ++ring) {
      seen += grid_.VisitRing(c.end, ring, [](uint32_t) {});
    }
    if (dominated) return;
    for (uint32_t id : within_) {
      alive_[id] = false;
      grid_.Remove(id, kept_[id].end);
      --alive_count_;
    }
    Insert(c);
  }

  // Probe: nearest distances (e: nearest kept state by d_E; r: by d_R among those within eps_E;
  // v: by d_V among those within eps_E and eps_R) and coverage (a kept state within epsilon).
  void Probe(const State& p, PartDistances* nearest, bool* covered) const {
    const double inf = std::numeric_limits<double>::infinity();
    *nearest = {inf, inf, inf};
    *covered = false;
    for (int ring = 0; ring <= kMaxRing; ++ring) {
      grid_.VisitRing(p, ring, [&](uint32_t id) {
        const PartDistances d = Distances(p, kept_[id].end, eps_);
        const bool e_ok = d.e < eps_.e_m;
        const bool r_ok = eps_.r_rad <= 0 || d.r < eps_.r_rad;
        const bool v_ok = eps_.v_mps <= 0 || d.v < eps_.v_mps;
        nearest->e = std::min(nearest->e, d.e);
        if (e_ok) nearest->r = std::min(nearest->r, d.r);
        if (e_ok && r_ok) nearest->v = std::min(nearest->v, d.v);
        if (e_ok && r_ok && v_ok) *covered = true;
      });
    }
    // Not found within the searched rings: the distance is at least the searched radius.
    if (!std::isfinite(nearest->e)) nearest->e = kMaxRing * eps_.e_m;
    if (!std::isfinite(nearest->r)) nearest->r = kPi;
    if (!std::isfinite(nearest->v)) nearest->v = eps_.v_mps;
  }

  // Alive kept states, in insertion order.
  std::vector<Candidate> Kept() const {
    std::vector<Candidate> out;
    out.reserve(alive_count_);
    for (size_t i = 0; i < kept_.size(); ++i) {
      if (alive_[i]) out.push_back(kept_[i]);
    }
    return out;
  }
  uint64_t compared() const { return compared_; }

 private:
  void Insert(const Candidate& c) {
    const uint32_t id = static_cast<uint32_t>(kept_.size());
    kept_.push_back(c);
    alive_.push_back(true);
    ++alive_count_;
    grid_.Insert(id, c.end);
  }

  State origin_;
  dynamics::Epsilon eps_;
  FastEpsilon fast_;
  GridIndex grid_;
  std::vector<Candidate> kept_;
  std::vector<bool> alive_;
  size_t alive_count_ = 0;
  uint64_t compared_ = 0;
  std::vector<uint32_t> within_;
};

int CeilLog2(int n) {
  int k = 0;
  while ((1 << k) < n) ++k;
  return k;
}

// Propagates `u` from `origin` step by step, calling emit(end, steps) for every steps in
// [min_steps, last] where member(steps) holds.
template <typename Member, typename Emit>
void Sweep(const Robot& robot, const State& origin, const Control& u, int last, Member&& member,
           Emit&& emit) {
  State s = origin;
  for (int k = 1; k <= last; ++k) {
    s = robot.Step(s, u);
    if (k >= robot.timing().min_steps && member(k)) emit(s, k);
  }
}

// DISCRETIZE-CTRLS + PROPAGATE-AND-PRUNE for one origin. Returns candidates generated.
uint64_t DiscretizedPhase(const Robot& robot, const DatagenOptions& o, const dynamics::Epsilon& eps,
                          int threads, OriginSet* set) {
  const int t_min = robot.timing().min_steps, t_max = robot.timing().max_steps;
  const int durations = t_max - t_min + 1;
  // Alg. 1 per duration and axis, as powers of two so the grids nest.
  std::vector<int> level_l(durations), level_r(durations);
  int max_l = 0, max_r = 0;
  for (int t = t_min; t <= t_max; ++t) {
    const int i = t - t_min;
    level_l[i] = CeilLog2(
        CtrlResolution(robot, set->origin(), 0, t, eps.e_m, o.resolution_min, o.resolution_max));
    level_r[i] = CeilLog2(
        CtrlResolution(robot, set->origin(), 1, t, eps.e_m, o.resolution_min, o.resolution_max));
    max_l = std::max(max_l, level_l[i]);
    max_r = std::max(max_r, level_r[i]);
  }
  const int n_l = (1 << max_l) + 1, n_r = (1 << max_r) + 1;
  const double m = robot.control_max();
  const auto member = [&](int a, int b, int t) {
    const int i = t - t_min;
    return a % (1 << (max_l - level_l[i])) == 0 && b % (1 << (max_r - level_r[i])) == 0;
  };
  // Generate per task (rows of the grid), bucketed by duration; merge in task order.
  const int tasks = (n_l + kGridRowsPerTask - 1) / kGridRowsPerTask;
  std::vector<std::vector<std::vector<Candidate>>> buckets(
      tasks, std::vector<std::vector<Candidate>>(durations));
  ParallelFor(tasks, threads, [&](int task) {
    for (int a = task * kGridRowsPerTask; a < std::min(n_l, (task + 1) * kGridRowsPerTask); ++a) {
      for (int b = 0; b < n_r; ++b) {
        int last = 0;
        for (int t = t_min; t <= t_max; ++t) {
          if (member(a, b, t)) last = t;
        }
        if (last == 0) continue;
        const Control u{-m + 2.0 * m * a / (n_l - 1), -m + 2.0 * m * b / (n_r - 1)};
        Sweep(
            robot, set->origin(), u, last, [&](int t) { return member(a, b, t); },
            [&](const State& s, int t) {
              buckets[task][t - t_min].push_back({s, u, t});
            });
      }
    }
  });
  uint64_t generated = 0;
  for (int i = 0; i < durations; ++i) {
    for (int task = 0; task < tasks; ++task) {
      for (const Candidate& c : buckets[task][i]) set->OfferDiscretized(c);
      generated += buckets[task][i].size();
    }
  }
  return generated;
}

// SAMPLE-PROP-PRUNE for one origin: `propagations` random controls, each swept through every
// duration. Returns candidates generated.
uint64_t RandomPhase(const Robot& robot, const DatagenOptions& o, uint64_t propagations,
                     uint64_t stream, int threads, OriginSet* set) {
  const double m = robot.control_max();
  const int t_max = robot.timing().max_steps;
  const int chunks = static_cast<int>((propagations + kRandomChunk - 1) / kRandomChunk);
  // Chunks are generated in parallel in waves and pruned in chunk order.
  const int wave = std::max(1, threads) * 4;
  uint64_t generated = 0;
  for (int first = 0; first < chunks; first += wave) {
    const int count = std::min(wave, chunks - first);
    std::vector<std::vector<Candidate>> out(count);
    ParallelFor(count, threads, [&](int k) {
      const int chunk = first + k;
      std::mt19937_64 rng(MixSeed(o.seed, (stream << 24) + static_cast<uint64_t>(chunk)));
      const uint64_t begin = static_cast<uint64_t>(chunk) * kRandomChunk;
      const uint64_t end = std::min<uint64_t>(propagations, begin + kRandomChunk);
      for (uint64_t p = begin; p < end; ++p) {
        const Control u{UniformIn(rng, -m, m), UniformIn(rng, -m, m)};
        Sweep(
            robot, set->origin(), u, t_max, [](int) { return true; },
            [&](const State& s, int t) {
              out[k].push_back({s, u, t});
            });
      }
    });
    for (const std::vector<Candidate>& chunk : out) {
      for (const Candidate& c : chunk) set->OfferRandom(c, o.min_neighbours);
      generated += chunk.size();
    }
  }
  return generated;
}

struct ProbeResult {
  PartDistances worst{0, 0, 0};
  uint64_t covered = 0;
  uint64_t probes = 0;
};

ProbeResult ProbeOrigin(const Robot& robot, const OriginSet& set, int probes, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double m = robot.control_max();
  const int t_min = robot.timing().min_steps, t_max = robot.timing().max_steps;
  ProbeResult r;
  for (int i = 0; i < probes; ++i) {
    const Control u{UniformIn(rng, -m, m), UniformIn(rng, -m, m)};
    const int steps = t_min + static_cast<int>(UniformUnit(rng) * (t_max - t_min + 1));
    const State p = robot.Propagate(set.origin(), u, steps);
    PartDistances d;
    bool covered;
    set.Probe(p, &d, &covered);
    r.worst.e = std::max(r.worst.e, d.e);
    r.worst.r = std::max(r.worst.r, d.r);
    r.worst.v = std::max(r.worst.v, d.v);
    r.covered += covered ? 1 : 0;
    ++r.probes;
  }
  return r;
}

std::vector<State> SampleOrigins(const Robot& robot, int origins, uint64_t seed) {
  if (robot.system() == dynamics::System::kFirstOrder) return {State{}};
  const int k = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(origins)))));
  const double v = robot.wheel_speed_max_mps(), cell = 2.0 * v / k;
  std::mt19937_64 rng(MixSeed(seed, 0xB0B));
  std::vector<State> out;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      State s;
      s.v_left = -v + (i + UniformUnit(rng)) * cell;
      s.v_right = -v + (j + UniformUnit(rng)) * cell;
      out.push_back(s);
    }
  }
  return out;
}

void FillHistogramAndRegion(const Robot& robot, const DatagenOptions& o, v1::ControlDataset* d) {
  const int n = d->steps_size();
  v1::VelocityHistogram* h = d->mutable_velocity_histogram();
  const double v = robot.wheel_speed_max_mps();
  h->set_bins(static_cast<uint32_t>(o.velocity_bins));
  h->set_v_min_mps(-v);
  h->set_v_max_mps(v);
  std::vector<uint64_t> counts(static_cast<size_t>(o.velocity_bins) * o.velocity_bins, 0);
  const auto bin = [&](double x) {
    return std::clamp(static_cast<int>(std::floor((x + v) / (2 * v) * o.velocity_bins)), 0,
                      o.velocity_bins - 1);
  };
  double r_max = 0.0;
  for (int i = 0; i < n; ++i) {
    r_max = std::max(r_max, std::hypot(d->end_x_m(i), d->end_y_m(i)));
    if (robot.system() == dynamics::System::kSecondOrder) {
      ++counts[static_cast<size_t>(bin(d->end_v_left_mps(i))) * o.velocity_bins +
               bin(d->end_v_right_mps(i))];
    }
  }
  for (uint64_t c : counts) h->add_counts(c);

  v1::ReachableRegion* r = d->mutable_reachable();
  r->set_bins_r(static_cast<uint32_t>(o.region_bins_r));
  r->set_bins_phi(static_cast<uint32_t>(o.region_bins_phi));
  r->set_bins_theta(static_cast<uint32_t>(o.region_bins_theta));
  r->set_r_max_m(std::max(r_max, 1e-6) * (1.0 + 1e-9));
  std::vector<bool> occupied(static_cast<size_t>(o.region_bins_r) * o.region_bins_phi *
                             o.region_bins_theta);
  const auto angle_bin = [](double a, int bins) {
    return std::clamp(static_cast<int>(std::floor((a + kPi) / (2 * kPi) * bins)), 0, bins - 1);
  };
  for (int i = 0; i < n; ++i) {
    const double rr = std::hypot(d->end_x_m(i), d->end_y_m(i));
    const int ir =
        std::clamp(static_cast<int>(rr / r->r_max_m() * o.region_bins_r), 0, o.region_bins_r - 1);
    const int ip = angle_bin(std::atan2(d->end_y_m(i), d->end_x_m(i)), o.region_bins_phi);
    const int it = angle_bin(d->end_theta_rad(i), o.region_bins_theta);
    occupied[(static_cast<size_t>(ir) * o.region_bins_phi + ip) * o.region_bins_theta + it] = true;
  }
  for (size_t c = 0; c < occupied.size(); ++c) {
    if (occupied[c]) r->add_occupied(static_cast<uint32_t>(c));
  }
}

absl::Status CheckOptions(const DatagenOptions& o) {
  const auto bad = [](std::string_view what) {
    return absl::InvalidArgumentError(absl::StrFormat("datagen options: %s", what));
  };
  if (o.min_neighbours < 0) return bad("min_neighbours must be >= 0");
  if (o.origins < 1 || o.origins > 4096) return bad("origins must be in [1, 4096]");
  if (o.resolution_min < 1 || o.resolution_max < o.resolution_min || o.resolution_max > 4096) {
    return bad("need 1 <= resolution_min <= resolution_max <= 4096");
  }
  if (!(o.random_share_min >= 0 && o.random_share_min <= 1)) {
    return bad("random_share_min must be in [0, 1]");
  }
  if (o.probes < 0 || o.velocity_bins < 1 || o.velocity_bins > 1024) {
    return bad("probes must be >= 0 and velocity_bins in [1, 1024]");
  }
  if (o.region_bins_r < 1 || o.region_bins_phi < 1 || o.region_bins_theta < 1 ||
      static_cast<int64_t>(o.region_bins_r) * o.region_bins_phi * o.region_bins_theta > (1 << 22)) {
    return bad("region bins must be >= 1 with at most 2^22 cells");
  }
  if (o.controls > (uint64_t{1} << 36)) return bad("controls must be <= 2^36");
  return absl::OkStatus();
}

// How a run is laid out: the origins and their kept sets, the control budget and the threads.
struct DatagenLayout {
  dynamics::Epsilon eps;
  uint64_t controls = 0;  // candidates to compare, both phases
  int threads = 1;
  std::vector<State> origins;
  int outer = 1;                                 // threads over origins
  int inner = 1;                                 // threads inside one origin
  std::vector<std::unique_ptr<OriginSet>> sets;  // one per origin
};

DatagenLayout LayOut(const Robot& robot, const DatagenOptions& options,
                     const dynamics::Epsilon& eps) {
  DatagenLayout l;
  l.eps = eps;
  const bool first = robot.system() == dynamics::System::kFirstOrder;
  l.controls = options.controls > 0 ? options.controls : (first ? 600000 : 2400000);
  l.threads = ResolveThreads(options.threads);
  l.origins = SampleOrigins(robot, options.origins, options.seed);
  // Parallel over origins when there are several, else inside the one origin.
  const bool several = l.origins.size() > 1;
  l.outer = several ? l.threads : 1;
  l.inner = several ? 1 : l.threads;
  const double half_m =
      robot.wheel_speed_max_mps() * robot.timing().max_steps * robot.step_s() + eps.e_m;
  for (const State& o : l.origins) l.sets.push_back(std::make_unique<OriginSet>(o, eps, half_m));
  return l;
}

// Counts finished phase tasks (two per origin) for options.progress; called from worker threads.
class PhaseProgress {
 public:
  PhaseProgress(const std::function<void(double)>& progress, int origins)
      : progress_(progress), tasks_(2.0 * origins) {}
  void TaskDone() {
    if (!progress_) return;
    sync::MutexLock lock(&mu_);
    ++done_;
    progress_(static_cast<double>(done_) / tasks_);
  }

 private:
  const std::function<void(double)>& progress_;
  const double tasks_;
  sync::Mutex mu_;
  int done_ GUARDED_BY(mu_) = 0;
};

// What each origin's two phases produced.
struct PhaseResults {
  std::vector<uint64_t> discretized, random;  // controls tried, per origin
  std::vector<ProbeResult> probes;
};

// The discretized phase on every origin, then the random phase with the rest of the budget (at
// least random_share_min of it) and the dispersion probes.
PhaseResults RunPhases(const Robot& robot, const DatagenOptions& options, DatagenLayout* l) {
  const int n_origins = static_cast<int>(l->origins.size());
  PhaseResults r;
  r.discretized.assign(n_origins, 0);
  r.random.assign(n_origins, 0);
  r.probes.resize(n_origins);
  PhaseProgress progress(options.progress, n_origins);
  ParallelFor(n_origins, l->outer, [&](int i) {
    r.discretized[i] = DiscretizedPhase(robot, options, l->eps, l->inner, l->sets[i].get());
    progress.TaskDone();
  });
  uint64_t discretized_total = 0;
  for (uint64_t d : r.discretized) discretized_total += d;
  const uint64_t random_budget =
      std::max<uint64_t>(l->controls > discretized_total ? l->controls - discretized_total : 0,
                         static_cast<uint64_t>(options.random_share_min * l->controls));
  const int durations = robot.timing().max_steps - robot.timing().min_steps + 1;
  const uint64_t propagations_per_origin =
      (random_budget + static_cast<uint64_t>(durations) * n_origins - 1) /
      (static_cast<uint64_t>(durations) * n_origins);
  const int probes_per_origin = (options.probes + n_origins - 1) / n_origins;
  ParallelFor(n_origins, l->outer, [&](int i) {
    r.random[i] = RandomPhase(robot, options, propagations_per_origin, static_cast<uint64_t>(i) + 1,
                              l->inner, l->sets[i].get());
    r.probes[i] = ProbeOrigin(robot, *l->sets[i], probes_per_origin,
                              MixSeed(options.seed, 0x9000000ULL + static_cast<uint64_t>(i)));
    progress.TaskDone();
  });
  return r;
}

// The kept controls of every origin, in origin order, into *d; the counts and the probes' worst
// distances and coverage into *st (all but kept, kept_fraction and elapsed_s).
void CollectKept(const Robot& robot, const DatagenLayout& l, const PhaseResults& r,
                 v1::ControlDataset* d, DatagenStats* st) {
  ProbeResult probes;
  for (size_t i = 0; i < l.origins.size(); ++i) {
    for (const Candidate& c : l.sets[i]->Kept()) {
      d->add_init_v_left_mps(l.origins[i].v_left);
      d->add_init_v_right_mps(l.origins[i].v_right);
      d->add_control_left(c.u.left);
      d->add_control_right(c.u.right);
      d->add_steps(static_cast<uint32_t>(c.steps));
      d->add_end_x_m(c.end.x);
      d->add_end_y_m(c.end.y);
      d->add_end_theta_rad(c.end.theta);
      d->add_end_v_left_mps(c.end.v_left);
      d->add_end_v_right_mps(c.end.v_right);
    }
    st->controls_compared += l.sets[i]->compared();
    st->discretized_controls += r.discretized[i];
    st->random_controls += r.random[i];
    probes.worst.e = std::max(probes.worst.e, r.probes[i].worst.e);
    probes.worst.r = std::max(probes.worst.r, r.probes[i].worst.r);
    probes.worst.v = std::max(probes.worst.v, r.probes[i].worst.v);
    probes.covered += r.probes[i].covered;
    probes.probes += r.probes[i].probes;
  }
  st->dispersion_e_m = probes.worst.e;
  st->dispersion_r_rad = probes.worst.r;
  st->dispersion_v_mps = robot.system() == dynamics::System::kFirstOrder ? 0.0 : probes.worst.v;
  st->probe_coverage = probes.probes > 0 ? static_cast<double>(probes.covered) / probes.probes : 0;
}

void FillInfo(const DatagenOptions& options, const DatagenLayout& l, const DatagenStats& st,
              v1::DatagenInfo* info) {
  info->set_seed(options.seed);
  info->set_epsilon_e_m(l.eps.e_m);
  info->set_epsilon_r_rad(l.eps.r_rad);
  info->set_epsilon_v_mps(l.eps.v_mps);
  info->set_controls_compared(st.controls_compared);
  info->set_kept(st.kept);
  info->set_min_neighbours(static_cast<uint32_t>(options.min_neighbours));
  info->set_elapsed_s(st.elapsed_s);
  info->set_discretized_controls(st.discretized_controls);
  info->set_random_controls(st.random_controls);
  info->set_origins(static_cast<uint32_t>(l.origins.size()));
  info->set_dispersion_e_m(st.dispersion_e_m);
  info->set_dispersion_r_rad(st.dispersion_r_rad);
  info->set_dispersion_v_mps(st.dispersion_v_mps);
  info->set_probe_coverage(st.probe_coverage);
  info->set_threads(static_cast<uint32_t>(l.threads));
}

}  // namespace

dynamics::Epsilon EffectiveEpsilon(const Robot& robot, const DatagenOptions& options) {
  dynamics::Epsilon eps = dynamics::PaperEpsilon(robot);
  if (options.epsilon.e_m > 0) eps.e_m = options.epsilon.e_m;
  if (options.epsilon.r_rad > 0) eps.r_rad = options.epsilon.r_rad;
  if (options.epsilon.v_mps > 0) eps.v_mps = options.epsilon.v_mps;
  if (robot.system() == dynamics::System::kFirstOrder) eps.v_mps = 0.0;
  return eps;
}

int CtrlResolution(const Robot& robot, const State& start, int axis, int steps, double epsilon_e_m,
                   int n_min, int n_max) {
  const double lo = -robot.control_max(), hi = robot.control_max();
  Control u{lo, lo};
  const State x1 = robot.Propagate(start, u, steps);
  for (int n = std::max(1, n_min); n < n_max; ++n) {
    Control v = u;
    (axis == 0 ? v.left : v.right) = lo + (hi - lo) / n;
    const State x2 = robot.Propagate(start, v, steps);
    if (dynamics::DistanceE(x1, x2) < epsilon_e_m) return n;
  }
  return n_max;
}

absl::StatusOr<v1::ControlDataset> GenerateDataset(const Robot& robot,
                                                   const DatagenOptions& options,
                                                   DatagenStats* stats) {
  if (absl::Status s = CheckOptions(options); !s.ok()) return s;
  const auto start_time = std::chrono::steady_clock::now();
  const dynamics::Epsilon eps = EffectiveEpsilon(robot, options);
  if (!(eps.e_m > 0)) return absl::InvalidArgumentError("datagen options: epsilon.e_m must be > 0");
  DatagenLayout layout = LayOut(robot, options, eps);
  const PhaseResults phases = RunPhases(robot, options, &layout);

  v1::ControlDataset d;
  *d.mutable_robot() = RobotToProto(robot);
  DatagenStats st;
  st.threads = layout.threads;
  CollectKept(robot, layout, phases, &d, &st);
  FillHistogramAndRegion(robot, options, &d);
  st.kept = static_cast<uint64_t>(d.steps_size());
  st.kept_fraction =
      st.controls_compared > 0 ? static_cast<double>(st.kept) / st.controls_compared : 0.0;
  st.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  FillInfo(options, layout, st, d.mutable_info());
  if (stats != nullptr) *stats = st;
  return d;
}

}  // namespace lcplan::train
