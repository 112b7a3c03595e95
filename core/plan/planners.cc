#include "core/plan/planners.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <set>
#include <utility>

#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/plan/dirt.h"
#include "core/plan/expanders/learned_control_sampler.h"
#include "core/plan/expanders/learned_expanders.h"
#include "core/plan/goal.h"
#include "core/plan/refine.h"
#include "lcplan/medial/vector_field.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {
namespace ob = ompl::base;
namespace oc = ompl::control;

double ParamValues::Double(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) {
    // A name no planner declares: a programming error (a misspelt key), never a default.
    std::fprintf(stderr, "lcplan: ParamValues::Double: no parameter '%.*s' is declared\n",
                 static_cast<int>(name.size()), name.data());
    std::abort();
  }
  return it->second;
}

void PlannerAdapter::SetWarmStart(std::vector<Edge>) {
  assert(false && "a warm start needs a timed planner (ValidQuery::Create refuses it)");
}

namespace {

using Type = ParamSpec::Type;

// OMPL 1.5.2's control SST, with its witnesses' memory released. SST::findClosestWitness gives
// every witness a state and a control, and SST::freeMemory deletes the witnesses without freeing
// them (Motion's destructor is defaulted), so each SST plan would leak them. This frees them
// first, in clear() and on destruction; the algorithm is OMPL's, unchanged.
class Sst final : public oc::SST {
 public:
  using oc::SST::SST;
  ~Sst() override { FreeWitnessMemory(); }
  void clear() override {
    FreeWitnessMemory();
    oc::SST::clear();
  }

 private:
  void FreeWitnessMemory() {
    if (!witnesses_) return;
    std::vector<Motion*> witnesses;
    witnesses_->list(witnesses);
    for (Motion* w : witnesses) {
      if (w->state_ != nullptr) si_->freeState(w->state_);
      if (w->control_ != nullptr) siC_->freeControl(w->control_);
      w->state_ = nullptr;
      w->control_ = nullptr;
    }
  }
};

// DIRT: it checks its edges with the world's rule, reports every improvement and stops at the
// node cap itself.
class DirtAdapter final : public PlannerAdapter {
 public:
  DirtAdapter(std::shared_ptr<Dirt> dirt, bool map_heuristic)
      : PlannerAdapter(dirt), dirt_(dirt.get()), map_heuristic_(map_heuristic) {}

  bool map_heuristic() const override { return map_heuristic_; }
  void Attach(SpecGoal* /*goal*/, RunHooks hooks) override {
    dirt_->SetEdgeValidator(std::move(hooks.edge_valid));
    dirt_->SetImprovementCallback(
        [improved = std::move(hooks.improved)](const oc::PathControl& path, double /*cost_s*/,
                                               std::uint64_t /*iteration*/) { improved(path); });
  }
  void SetWarmStart(std::vector<Edge> edges) override { dirt_->SetWarmStart(std::move(edges)); }
  std::uint64_t tree_size() const override { return dirt_->tree_size(); }
  bool hit_node_cap() const override { return dirt_->hit_node_cap(); }
  bool reports_improvements() const override { return true; }
  void AddStats(PlanStats* stats) const override {
    stats->refine_attempts = dirt_->refine_attempts();
    stats->refine_accepted = dirt_->refine_accepted();
    stats->refine_saved_s = dirt_->refine_saved_s();
    stats->refine_time_s = dirt_->refine_time_s();
    if (const ModelHealthStats* health = dirt_->expander().health()) {
      stats->model_health = *health;
    }
  }

 private:
  Dirt* const dirt_;  // owned by the base's planner()
  const bool map_heuristic_;
};

// OMPL's control RRT and SST: each state validated by the SpaceInformation, no improvements
// reported, so the goal's tests mark the first solution and count the tree. Each node they add is
// goal-tested once, before the next ptc evaluation (and 1.5.2 SST never deletes nodes, see
// plan.h), so 1 + tests is their tree without the cost of getPlannerData.
class OmplAdapter final : public PlannerAdapter {
 public:
  OmplAdapter(ob::PlannerPtr planner, std::uint64_t max_tree_nodes)
      : PlannerAdapter(std::move(planner)), max_tree_nodes_(max_tree_nodes) {}

  void Attach(SpecGoal* goal, RunHooks hooks) override {
    goal_ = goal;
    goal_->SetObserver(std::move(hooks.goal_reached));
  }
  bool AtNodeCap() override {
    if (max_tree_nodes_ == 0 || tree_size() < max_tree_nodes_) return false;
    hit_node_cap_ = true;
    return true;
  }
  std::uint64_t tree_size() const override { return 1 + goal_->tests(); }
  bool hit_node_cap() const override { return hit_node_cap_; }
  bool reports_improvements() const override { return false; }

 private:
  const std::uint64_t max_tree_nodes_;  // 0: no cap
  SpecGoal* goal_ = nullptr;            // borrowed, set by Attach
  bool hit_node_cap_ = false;
};

const char* TypeName(Type type) {
  switch (type) {
    case Type::kBool:
      return "bool";
    case Type::kInt:
      return "int";
    case Type::kDouble:
      return "double";
  }
  return "double";
}

std::string DefaultText(const ParamSpec& p) {
  if (p.type == Type::kBool) return p.default_value != 0.0 ? "1" : "0";
  return absl::StrCat(p.default_value);
}

// Builds a planner from its options, set from a query's parsed parameters.
template <typename Options>
using OptionsFactory = std::function<absl::StatusOr<std::unique_ptr<PlannerAdapter>>(
    const PlanWorld& world, const PlanQuery& query, const Options& options,
    const oc::SpaceInformationPtr& si)>;

// An entry whose parameters are `fields` of Options, listed with the values of `defaults`: its
// factory starts from `defaults`, sets every field from the query's parsed values and hands the
// options to `make`. Aborts on a name declared twice (a typo in the table below).
template <typename Options>
PlannerEntry Entry(std::string name, std::string description, bool needs_controller,
                   const Options& defaults, std::vector<ParamField<Options>> fields,
                   OptionsFactory<Options> make) {
  PlannerEntry e;
  e.info.name = std::move(name);
  e.info.description = std::move(description);
  e.info.needs_controller = needs_controller;
  std::set<std::string> names;
  for (const ParamField<Options>& f : fields) {
    if (!names.insert(f.spec.name).second) std::abort();
    ParamSpec p = f.spec;
    p.default_value = f.get(defaults);
    e.info.params.push_back({p.name, TypeName(p.type), DefaultText(p), p.range, p.description});
    e.params.push_back(std::move(p));
  }
  e.make = [defaults, fields = std::move(fields), make = std::move(make)](
               const PlanWorld& world, const PlanQuery& query, const ParamValues& values,
               const oc::SpaceInformationPtr& si) {
    Options options = defaults;
    for (const ParamField<Options>& f : fields) f.set(options, values.Double(f.spec.name));
    return make(world, query, options, si);
  };
  return e;
}

// dirt_ma's medial-axis waypoint (MakeMedialExpander).
struct MedialOptions {
  double weight = medial::VectorFieldOptions{}.w;  // one owner: the vector fields'
  bool forward_speed = true;
  bool reachable = true;
  bool avoid_obstacles = true;
};

// What a DIRT entry's parameters set: DIRT's own, the goal's heuristic, dirt_ma's waypoint.
struct DirtOptions {
  DirtParams dirt;
  // Off by default: on the city maps (60 runs a robot, 50,000 iterations) it changed the
  // problems solved by -2..+2 and the paired costs by 1-4 %, helping random controls more than
  // learned ones; in a dead end it finds first solutions in 14-24 % fewer iterations.
  bool map_heuristic = false;
  MedialOptions medial;
};

// The learned planners' default shares of random edges, before the first solution (finding one)
// and after it (refining it). Measured on the city maps (second order, blossom 8, 50,000
// iterations, 60 runs; paired cost against dirt_rand):
// - dirt_lc 0.125 throughout: more problems solved (55 -> 57 of 60) and a lower cost (0.952 ->
//   0.939) at no extra propagation; 0.25 while refining cost more (0.958).
// - dirt_ma 0 while finding a solution: its random edges dilute the medial-axis guidance (on a hard
//   problem, Boston_0_256, 10 seeds, 100,000 iterations, 0.125 solved 5 instead of 9); 0.125 while
//   refining, where the learned edges alone, drawn from a finite set of dataset states, run out of
//   improvements: 0.928 -> 0.899 (0.0625: 0.888, 0.25: 0.895, 0.5: 0.912), and at 400,000
//   iterations 1.261 -> 1.185 x the lower bound; first order 0.420 -> 0.408. The same trees until
//   the first solution, so the same problems solved.
// Both 0 give the paper's learned-only variants.
constexpr double kLcRandomFraction = 0.125;
constexpr double kLcRefineRandomFraction = 0.125;
constexpr double kMaRandomFraction = 0.0;
constexpr double kMaRefineRandomFraction = 0.125;

DirtOptions DirtDefaults(double random_fraction = 0.0, double refine_random_fraction = -1.0) {
  DirtOptions o;
  o.dirt.random_fraction = random_fraction;
  o.dirt.refine_random_fraction = refine_random_fraction;
  return o;
}

// The DIRT parameters; the learned planners also take add_random_control, random_fraction and
// refine_random_fraction.
std::vector<ParamField<DirtOptions>> DirtOptionFields(bool learned) {
  const DirtParamFields& dirt = DirtFields();
  std::vector<ParamField<DirtOptions>> f = {
      Within(&DirtOptions::dirt, dirt.use_pruning),
      Field("map_heuristic", &DirtOptions::map_heuristic, "0,1",
            "bound the heuristic by the map's shortest way to the goal around obstacles (a "
            "per-goal search over the map's cells before planning, about 13 ms on a 1024 x 1024 "
            "map); 0: the straight line (the paper's)"),
      Within(&DirtOptions::dirt, dirt.retire_after_failures),
      Within(&DirtOptions::dirt, dirt.refine_every),
      Within(&DirtOptions::dirt, dirt.refine_backoff),
  };
  if (learned) {
    f.push_back(Within(&DirtOptions::dirt, dirt.add_random_control));
    f.push_back(Within(&DirtOptions::dirt, dirt.random_fraction));
    f.push_back(Within(&DirtOptions::dirt, dirt.refine_random_fraction));
  }
  return f;
}

// dirt_ma's: the DIRT parameters and its medial-axis waypoint's.
std::vector<ParamField<DirtOptions>> MedialOptionFields() {
  std::vector<ParamField<DirtOptions>> f = DirtOptionFields(true);
  const auto medial = [](ParamField<MedialOptions> field) {
    return Within(&DirtOptions::medial, field);
  };
  f.push_back(medial(Field("medial_weight", &MedialOptions::weight, "0.:0.05:1.",
                           "w of U_int = w U_rep + (1 - w) U_att for the medial-axis waypoint")));
  f.push_back(medial(Field("medial_forward_speed", &MedialOptions::forward_speed, "0,1",
                           "second order: the medial-axis waypoint asks for top forward wheel "
                           "speeds instead of a sample of the dataset's velocity histogram")));
  f.push_back(medial(Field("medial_reachable", &MedialOptions::reachable, "0,1",
                           "second order: aim at the state nearest to the medial-axis waypoint "
                           "that the robot reaches from its current wheel speeds (the model's "
                           "waypoint groups), with that state's wheel speeds; 0: the waypoint "
                           "itself")));
  f.push_back(medial(Field("medial_avoid_obstacles", &MedialOptions::avoid_obstacles, "0,1",
                           "cut the medial axis where the request's static obstacles and "
                           "occupancy patch block it, and follow the cost-to-go around them (0: "
                           "the map's)")));
  return f;
}

absl::Status NeedsController(const PlanWorld& world, const char* what) {
  if (world.controller != nullptr) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(what, " needs a learned controller"));
}

// DIRT with an expander made by `expander` for the query.
using ExpanderFactory = std::function<absl::StatusOr<std::unique_ptr<Expander>>(
    const PlanWorld&, const PlanQuery&, const DirtOptions&)>;
OptionsFactory<DirtOptions> DirtFactory(std::string name, ExpanderFactory expander) {
  return [name = std::move(name), expander = std::move(expander)](
             const PlanWorld& world, const PlanQuery& query, const DirtOptions& options,
             const oc::SpaceInformationPtr& si) -> absl::StatusOr<std::unique_ptr<PlannerAdapter>> {
    absl::StatusOr<std::unique_ptr<Expander>> e = expander(world, query, options);
    if (!e.ok()) return e.status();
    DirtParams p = options.dirt;
    p.blossom = query.blossom;
    p.stop_at_first_solution = query.stop_at_first_solution;
    p.max_tree_nodes = query.max_tree_nodes;
    p.world_moves = world.scene != nullptr && world.scene->has_moving();
    auto dirt = std::make_shared<Dirt>(si, world.robot, *std::move(e), query.seed, p);
    dirt->setName(name);
    if (p.refine_every > 0) dirt->SetRefiner(std::make_unique<Refiner>(world.robot));
    return std::make_unique<DirtAdapter>(std::move(dirt), options.map_heuristic);
  };
}

// A DIRT planner's entry: it plans in time (PlannerInfo::timed).
PlannerEntry DirtEntry(std::string name, std::string description, bool needs_controller,
                       const DirtOptions& defaults, std::vector<ParamField<DirtOptions>> fields,
                       ExpanderFactory expander) {
  PlannerEntry e = Entry<DirtOptions>(name, std::move(description), needs_controller, defaults,
                                      std::move(fields), DirtFactory(name, std::move(expander)));
  e.info.timed = true;
  return e;
}

// OMPL's control RRT (rrt, rrt_lc) and SST.
struct RrtOptions {
  double goal_bias = 0.05;       // OMPL's default
  double random_fraction = 0.0;  // rrt_lc
};
struct SstOptions {
  double goal_bias = 0.05;  // OMPL's defaults
  double selection_radius = 0.2;
  double pruning_radius = 0.1;
};

template <typename Options>
ParamField<Options> GoalBias(const char* planner) {
  return Field("goal_bias", &Options::goal_bias, "0.:.05:1.",
               absl::StrCat("OMPL ", planner, " goal bias"));
}

std::unique_ptr<PlannerAdapter> Rrt(const char* name, const oc::SpaceInformationPtr& si,
                                    const PlanQuery& query, double goal_bias) {
  auto rrt = std::make_shared<oc::RRT>(si);
  rrt->setName(name);
  rrt->setGoalBias(goal_bias);
  return std::make_unique<OmplAdapter>(std::move(rrt), query.max_tree_nodes);
}

std::vector<PlannerEntry> BuildRegistry() {
  std::vector<PlannerEntry> list;
  list.push_back(DirtEntry("dirt_rand", "DIRT with blossom, random controls and durations", false,
                           DirtDefaults(), DirtOptionFields(false),
                           [](const PlanWorld& world, const PlanQuery&,
                              const DirtOptions&) -> absl::StatusOr<std::unique_ptr<Expander>> {
                             return std::make_unique<RandomExpander>(world.robot);
                           }));
  list.push_back(DirtEntry(
      "dirt_lc",
      "DIRT with blossom, learned controls towards waypoints sampled in the "
      "reachable set",
      true, DirtDefaults(kLcRandomFraction, kLcRefineRandomFraction), DirtOptionFields(true),
      [](const PlanWorld& world, const PlanQuery&,
         const DirtOptions&) -> absl::StatusOr<std::unique_ptr<Expander>> {
        if (absl::Status s = NeedsController(world, "expansion 'lc_sample'"); !s.ok()) return s;
        return std::make_unique<LcSampleExpander>(world.controller);
      }));
  list.push_back(DirtEntry(
      "dirt_ma",
      "DIRT with blossom, first blossom edge towards the medial-axis waypoint, the "
      "rest as dirt_lc",
      true, DirtDefaults(kMaRandomFraction, kMaRefineRandomFraction), MedialOptionFields(),
      [](const PlanWorld& world, const PlanQuery& query, const DirtOptions& options) {
        const MedialOptions& m = options.medial;
        return MakeMedialExpander(world, query.goal, m.weight, m.forward_speed, m.reachable,
                                  m.avoid_obstacles);
      }));
  list.push_back(Entry<RrtOptions>(
      "rrt_lc", "OMPL control RRT with the learned DirectedControlSampler", true, {},
      {GoalBias<RrtOptions>("RRT"),
       Field("random_fraction", &RrtOptions::random_fraction, "0.:0.05:1.",
             "share of sampleTo calls using a random control instead of the learned one")},
      [](const PlanWorld& world, const PlanQuery& query, const RrtOptions& options,
         const oc::SpaceInformationPtr& si) -> absl::StatusOr<std::unique_ptr<PlannerAdapter>> {
        if (absl::Status s = NeedsController(world, "planner rrt_lc"); !s.ok()) return s;
        LearnedDirectedControlSampler::Options sampler;
        sampler.seed = query.seed;
        sampler.random_fraction = options.random_fraction;
        si->setDirectedControlSamplerAllocator(
            MakeLearnedSamplerAllocator(world.controller, sampler));
        return Rrt("rrt_lc", si, query, options.goal_bias);
      }));
  list.push_back(Entry<SstOptions>(
      "sst", "OMPL 1.5.2 control SST, untouched (random controls, optimises path length)", false,
      {},
      {GoalBias<SstOptions>("SST"),
       Field("selection_radius", &SstOptions::selection_radius, "0.:.1:100.",
             "OMPL SST delta_BN, metres of the state-space distance"),
       Field("pruning_radius", &SstOptions::pruning_radius, "0.:.1:100.",
             "OMPL SST delta_s, metres of the state-space distance")},
      [](const PlanWorld&, const PlanQuery& query, const SstOptions& options,
         const oc::SpaceInformationPtr& si) -> absl::StatusOr<std::unique_ptr<PlannerAdapter>> {
        auto sst = std::make_shared<Sst>(si);
        sst->setName("sst");
        sst->setGoalBias(options.goal_bias);
        sst->setSelectionRadius(options.selection_radius);
        sst->setPruningRadius(options.pruning_radius);
        return std::make_unique<OmplAdapter>(std::move(sst), query.max_tree_nodes);
      }));
  list.push_back(Entry<RrtOptions>(
      "rrt", "OMPL control RRT with SimpleDirectedControlSampler(k = blossom), untouched", false,
      {}, {GoalBias<RrtOptions>("RRT")},
      [](const PlanWorld&, const PlanQuery& query, const RrtOptions& options,
         const oc::SpaceInformationPtr& si) -> absl::StatusOr<std::unique_ptr<PlannerAdapter>> {
        const unsigned k = static_cast<unsigned>(query.blossom);
        si->setDirectedControlSamplerAllocator([k](const oc::SpaceInformation* s) {
          return std::make_shared<oc::SimpleDirectedControlSampler>(s, k);
        });
        return Rrt("rrt", si, query, options.goal_bias);
      }));
  return list;
}

bool ParseBool(const std::string& v, double* out) {
  if (v == "1" || v == "true") {
    *out = 1.0;
    return true;
  }
  if (v == "0" || v == "false") {
    *out = 0.0;
    return true;
  }
  return false;
}

absl::StatusOr<double> ParseValue(const ParamSpec& spec, const std::string& value) {
  const std::string field = absl::StrCat("params[", spec.name, "]");
  double v = 0.0;
  if (spec.type == Type::kBool) {
    if (!ParseBool(value, &v)) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": '", value, "' is not a boolean (0, 1, true, false)"));
    }
    return v;
  }
  if (!absl::SimpleAtod(value, &v) || !std::isfinite(v)) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": '", value, "' is not a number"));
  }
  if (spec.type == Type::kInt && v != std::floor(v)) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": '", value, "' is not an integer"));
  }
  if (v < spec.lo || v > spec.hi) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": ", value, " is outside [", spec.lo, ", ", spec.hi, "]"));
  }
  return v;
}

}  // namespace

const std::vector<PlannerEntry>& PlannerRegistry() {
  static const std::vector<PlannerEntry>* const kRegistry =
      new std::vector<PlannerEntry>(BuildRegistry());
  return *kRegistry;
}

const PlannerEntry* FindPlannerEntry(std::string_view name) {
  for (const PlannerEntry& e : PlannerRegistry()) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

const std::vector<PlannerInfo>& ListPlanners() {
  static const std::vector<PlannerInfo>* const kList = [] {
    auto* list = new std::vector<PlannerInfo>;
    for (const PlannerEntry& e : PlannerRegistry()) list->push_back(e.info);
    return list;
  }();
  return *kList;
}

const PlannerInfo* FindPlanner(const std::string& name) {
  const PlannerEntry* entry = FindPlannerEntry(name);
  return entry == nullptr ? nullptr : &entry->info;
}

absl::StatusOr<ParamValues> ParseParams(const PlannerEntry& entry,
                                        const std::map<std::string, std::string>& given) {
  ParamValues values;
  for (const ParamSpec& p : entry.params) values.Set(p.name, p.default_value);
  for (const auto& [key, value] : given) {
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& p : entry.params) {
      if (p.name == key) spec = &p;
    }
    if (spec == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("params: unknown parameter '", key, "' for planner ", entry.info.name));
    }
    absl::StatusOr<double> v = ParseValue(*spec, value);
    if (!v.ok()) return v.status();
    values.Set(key, *v);
  }
  return values;
}

absl::StatusOr<std::unique_ptr<PlannerAdapter>> MakePlanner(const PlanWorld& world,
                                                            const ValidQuery& query,
                                                            const oc::SpaceInformationPtr& si) {
  const PlannerEntry* entry = FindPlannerEntry(query.query().planner);
  if (entry == nullptr) {  // not for a ValidQuery
    return absl::InvalidArgumentError(
        absl::StrCat("planner: unknown '", query.query().planner, "'"));
  }
  return entry->make(world, query.query(), query.params(), si);
}

}  // namespace lcplan::plan
