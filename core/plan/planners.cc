#include "core/plan/planners.h"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <utility>

#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/plan/dirt.h"
#include "core/plan/expanders/expander.h"
#include "core/plan/expanders/learned_control_sampler.h"
#include "core/plan/expanders/learned_expanders.h"
#include "core/plan/refine.h"
#include "lcplan/medial/vector_field.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {
namespace ob = ompl::base;
namespace oc = ompl::control;

double ParamValues::Double(std::string_view name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? 0.0 : it->second;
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

// A parameter as OMPL's declareParam takes it: name, type, default, range string, description.
ParamSpec Param(std::string name, Type type, double default_value, std::string range,
                std::string description) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = type;
  p.default_value = default_value;
  p.range = std::move(range);
  p.description = std::move(description);
  if (type == Type::kBool) return p;
  const std::size_t first = p.range.find(':');
  const std::size_t last = p.range.rfind(':');
  const bool parsed = first != std::string::npos &&
                      absl::SimpleAtod(p.range.substr(0, first), &p.lo) &&
                      absl::SimpleAtod(p.range.substr(last + 1), &p.hi);
  if (!parsed) std::abort();  // a typo in the table below
  return p;
}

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

// DIRT with an expander made by `expander` for the query.
using ExpanderFactory = std::function<absl::StatusOr<std::unique_ptr<Expander>>(
    const PlanWorld&, const PlanQuery&, const ParamValues&)>;
PlannerFactory DirtFactory(std::string name, ExpanderFactory expander) {
  return [name = std::move(name), expander = std::move(expander)](
             const PlanWorld& world, const PlanQuery& query, const ParamValues& params,
             const oc::SpaceInformationPtr& si) -> absl::StatusOr<ob::PlannerPtr> {
    absl::StatusOr<std::unique_ptr<Expander>> e = expander(world, query, params);
    if (!e.ok()) return e.status();
    DirtParams p;
    p.blossom = query.blossom;
    p.use_pruning = params.Bool("use_pruning");
    p.add_random_control = params.Bool("add_random_control");
    p.random_fraction = params.Double("random_fraction");
    p.refine_random_fraction = params.Double("refine_random_fraction");  // 0 for dirt_rand
    p.stop_at_first_solution = query.stop_at_first_solution;
    p.max_tree_nodes = query.max_tree_nodes;
    p.retire_after_failures = static_cast<int>(params.Double("retire_after_failures"));
    p.world_moves = world.scene != nullptr && world.scene->has_moving();
    p.refine_every = static_cast<int>(params.Double("refine_every"));
    auto dirt = std::make_shared<Dirt>(si, world.robot, *std::move(e), query.seed, p);
    dirt->setName(name);
    if (p.refine_every > 0) dirt->SetRefiner(std::make_unique<Refiner>(world.robot));
    return dirt;
  };
}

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

// The DIRT parameters; the learned planners also take add_random_control, random_fraction and
// refine_random_fraction (defaults `random_fraction`, `refine_random_fraction`).
std::vector<ParamSpec> DirtParamSpecs(bool learned, double random_fraction = 0.0,
                                      double refine_random_fraction = 0.0) {
  std::vector<ParamSpec> p = {
      Param("use_pruning", Type::kBool, 1, "0,1",
            "drop / prune nodes whose dominance region lies inside a better node's"),
      // Off by default: on the city maps (60 runs a robot, 50,000 iterations) it changed the
      // problems solved by -2..+2 and the paired costs by 1-4 %, helping random controls more than
      // learned ones; in a dead end it finds first solutions in 14-24 % fewer iterations.
      Param(std::string(kMapHeuristicParam), Type::kBool, 0, "0,1",
            "bound the heuristic by the map's shortest way to the goal around obstacles (a "
            "per-goal search over the map's cells before planning, about 13 ms on a 1024 x 1024 "
            "map); 0: the straight line (the paper's)"),
  };
  // 4: among people crossing (the obstacles bench, second order, 19 problems a map at 2 s), dirt_ma
  // solved 19/19 on Berlin_1_512 and Boston_1_512 instead of 15/19 and 14/19 (2 and 8: the same
  // problems, at a paired cost 1-3 % apart); it costs a static world nothing, where it is off.
  // 16: Berlin_1_512's blocking and crossing scenes, 10 problems each at 2 s (the obstacles
  // bench), paired cost with / without: dirt_ma first order 0.94 / 0.98, second order 0.98 /
  // 0.95; dirt_rand first order 0.80 / 0.86, second order 0.90 / 1.07; 32 was about the same for
  // dirt_ma and less for dirt_rand, 8 spent too much of the budget (an attempt costs about as much
  // as ten iterations).
  p.push_back(Param("refine_every", Type::kInt, 16, "0:1:64",
                    "once a solution exists, every this many iterations one is a refinement "
                    "attempt on it (a few edges made faster and re-shot onto their old end) "
                    "instead of an expansion (0: never)"));
  p.push_back(Param("retire_after_failures", Type::kInt, 4, "0:1:64",
                    "with moving request obstacles: retire a node after this many expansions in a "
                    "row whose every edge was invalid (one they will run into; 0: never)"));
  if (learned) {
    p.push_back(Param("add_random_control", Type::kBool, 0, "0,1",
                      "add one uniform random edge to every expansion batch (probabilistic "
                      "completeness)"));
    p.push_back(Param("random_fraction", Type::kDouble, random_fraction, "0.:0.05:1.",
                      "share of edges drawn as uniform random edges instead of learned ones "
                      "(same number of propagations) until the first exact solution"));
    p.push_back(Param("refine_random_fraction", Type::kDouble, refine_random_fraction, "0.:0.05:1.",
                      "random_fraction once an exact solution exists, while refining it"));
  }
  return p;
}

ParamSpec GoalBias(const char* planner) {
  return Param("goal_bias", Type::kDouble, 0.05, "0.:.05:1.",
               absl::StrCat("OMPL ", planner, " goal bias"));
}

absl::Status NeedsController(const PlanWorld& world, const char* what) {
  if (world.controller != nullptr) return absl::OkStatus();
  return absl::FailedPreconditionError(absl::StrCat(what, " needs a learned controller"));
}

PlannerEntry Entry(std::string name, std::string description, bool needs_controller,
                   std::vector<ParamSpec> params, PlannerFactory make) {
  PlannerEntry e;
  e.info.name = std::move(name);
  e.info.description = std::move(description);
  e.info.needs_controller = needs_controller;
  for (const ParamSpec& p : params) {
    e.info.params.push_back({p.name, TypeName(p.type), DefaultText(p), p.range, p.description});
  }
  e.params = std::move(params);
  e.make = std::move(make);
  return e;
}

// A DIRT planner's entry: it plans in time (PlannerInfo::timed).
PlannerEntry DirtEntry(std::string name, std::string description, bool needs_controller,
                       std::vector<ParamSpec> params, ExpanderFactory expander) {
  PlannerEntry e = Entry(name, std::move(description), needs_controller, std::move(params),
                         DirtFactory(name, std::move(expander)));
  e.info.timed = true;
  return e;
}

std::vector<PlannerEntry> BuildRegistry() {
  std::vector<PlannerEntry> list;
  list.push_back(DirtEntry("dirt_rand", "DIRT with blossom, random controls and durations", false,
                           DirtParamSpecs(false),
                           [](const PlanWorld& world, const PlanQuery&,
                              const ParamValues&) -> absl::StatusOr<std::unique_ptr<Expander>> {
                             return std::make_unique<RandomExpander>(world.robot);
                           }));
  list.push_back(DirtEntry("dirt_lc",
                           "DIRT with blossom, learned controls towards waypoints sampled in the "
                           "reachable set",
                           true, DirtParamSpecs(true, kLcRandomFraction, kLcRefineRandomFraction),
                           [](const PlanWorld& world, const PlanQuery&,
                              const ParamValues&) -> absl::StatusOr<std::unique_ptr<Expander>> {
                             if (absl::Status s = NeedsController(world, "expansion 'lc_sample'");
                                 !s.ok())
                               return s;
                             return std::make_unique<LcSampleExpander>(world.controller);
                           }));
  std::vector<ParamSpec> ma = DirtParamSpecs(true, kMaRandomFraction, kMaRefineRandomFraction);
  ma.push_back(Param("medial_weight", Type::kDouble, medial::VectorFieldOptions{}.w, "0.:0.05:1.",
                     "w of U_int = w U_rep + (1 - w) U_att for the medial-axis waypoint"));
  ma.push_back(Param("medial_forward_speed", Type::kBool, 1, "0,1",
                     "second order: the medial-axis waypoint asks for top forward wheel speeds "
                     "instead of a sample of the dataset's velocity histogram"));
  ma.push_back(Param("medial_reachable", Type::kBool, 1, "0,1",
                     "second order: aim at the state nearest to the medial-axis waypoint that the "
                     "robot reaches from its current wheel speeds (the model's waypoint groups), "
                     "with that state's wheel speeds; 0: the waypoint itself"));
  ma.push_back(Param("medial_avoid_obstacles", Type::kBool, 1, "0,1",
                     "cut the medial axis where the request's static obstacles and occupancy "
                     "patch block it, and follow the cost-to-go around them (0: the map's)"));
  list.push_back(DirtEntry(
      "dirt_ma",
      "DIRT with blossom, first blossom edge towards the medial-axis waypoint, the "
      "rest as dirt_lc",
      true, std::move(ma),
      [](const PlanWorld& world, const PlanQuery& query, const ParamValues& params) {
        return MakeMedialExpander(
            world, query.goal, params.Double("medial_weight"), params.Bool("medial_forward_speed"),
            params.Bool("medial_reachable"), params.Bool("medial_avoid_obstacles"));
      }));
  list.push_back(
      Entry("rrt_lc", "OMPL control RRT with the learned DirectedControlSampler", true,
            {GoalBias("RRT"),
             Param("random_fraction", Type::kDouble, 0, "0.:0.05:1.",
                   "share of sampleTo calls using a random control instead of the learned one")},
            [](const PlanWorld& world, const PlanQuery& query, const ParamValues& params,
               const oc::SpaceInformationPtr& si) -> absl::StatusOr<ob::PlannerPtr> {
              if (absl::Status s = NeedsController(world, "planner rrt_lc"); !s.ok()) return s;
              LearnedDirectedControlSampler::Options options;
              options.seed = query.seed;
              options.random_fraction = params.Double("random_fraction");
              si->setDirectedControlSamplerAllocator(
                  MakeLearnedSamplerAllocator(world.controller, options));
              auto rrt = std::make_shared<oc::RRT>(si);
              rrt->setName("rrt_lc");
              rrt->setGoalBias(params.Double("goal_bias"));
              return rrt;
            }));
  list.push_back(Entry(
      "sst", "OMPL 1.5.2 control SST, untouched (random controls, optimises path length)", false,
      {GoalBias("SST"),
       Param("selection_radius", Type::kDouble, 0.2, "0.:.1:100.",
             "OMPL SST delta_BN, metres of the state-space distance"),
       Param("pruning_radius", Type::kDouble, 0.1, "0.:.1:100.",
             "OMPL SST delta_s, metres of the state-space distance")},
      [](const PlanWorld&, const PlanQuery&, const ParamValues& params,
         const oc::SpaceInformationPtr& si) -> absl::StatusOr<ob::PlannerPtr> {
        auto sst = std::make_shared<Sst>(si);
        sst->setName("sst");
        sst->setGoalBias(params.Double("goal_bias"));
        sst->setSelectionRadius(params.Double("selection_radius"));
        sst->setPruningRadius(params.Double("pruning_radius"));
        return sst;
      }));
  list.push_back(Entry("rrt",
                       "OMPL control RRT with SimpleDirectedControlSampler(k = blossom), untouched",
                       false, {GoalBias("RRT")},
                       [](const PlanWorld&, const PlanQuery& query, const ParamValues& params,
                          const oc::SpaceInformationPtr& si) -> absl::StatusOr<ob::PlannerPtr> {
                         const unsigned k = static_cast<unsigned>(query.blossom);
                         si->setDirectedControlSamplerAllocator([k](const oc::SpaceInformation* s) {
                           return std::make_shared<oc::SimpleDirectedControlSampler>(s, k);
                         });
                         auto rrt = std::make_shared<oc::RRT>(si);
                         rrt->setName("rrt");
                         rrt->setGoalBias(params.Double("goal_bias"));
                         return rrt;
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

absl::StatusOr<ob::PlannerPtr> MakePlanner(const PlanWorld& world, const ValidQuery& query,
                                           const oc::SpaceInformationPtr& si) {
  const PlannerEntry* entry = FindPlannerEntry(query.query().planner);
  if (entry == nullptr) {  // not for a ValidQuery
    return absl::InvalidArgumentError(
        absl::StrCat("planner: unknown '", query.query().planner, "'"));
  }
  return entry->make(world, query.query(), query.params(), si);
}

}  // namespace lcplan::plan
