#include "core/plan/planners.h"

#include <memory>
#include <utility>

#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/plan/dirt.h"
#include "core/plan/expanders/learned_control_sampler.h"
#include "core/plan/expanders/learned_expanders.h"
#include "lcplan/learn/controller.h"

namespace lcplan::plan {
namespace ob = ompl::base;
namespace oc = ompl::control;

namespace {

std::vector<ParamInfo> DirtParamsInfo(bool learned) {
  std::vector<ParamInfo> p = {
      {"use_pruning", "bool", "1", "0,1",
       "drop / prune nodes whose dominance region lies inside a better node's"},
  };
  if (learned) {
    p.push_back({"add_random_control", "bool", "0", "0,1",
                 "add one uniform random edge to every expansion batch (probabilistic "
                 "completeness)"});
  }
  return p;
}

std::vector<PlannerInfo> BuildPlannerList() {
  std::vector<PlannerInfo> list;
  list.push_back({"dirt_rand", "DIRT with blossom, random controls and durations", false,
                  DirtParamsInfo(false)});
  list.push_back({"dirt_lc",
                  "DIRT with blossom, learned controls towards waypoints sampled in the "
                  "reachable set",
                  true, DirtParamsInfo(true)});
  auto ma = DirtParamsInfo(true);
  ma.push_back({"medial_weight", "double", "0.3", "0.:0.05:1.",
                "w of U_int = w U_rep + (1 - w) U_att for the medial-axis waypoint (default: "
                "the bundle's, 0.3)"});
  ma.push_back({"medial_forward_speed", "bool", "1", "0,1",
                "second order: the medial-axis waypoint asks for top forward wheel speeds "
                "instead of a sample of the dataset's velocity histogram"});
  list.push_back({"dirt_ma",
                  "DIRT with blossom, first blossom edge towards the medial-axis waypoint, the "
                  "rest as dirt_lc",
                  true, std::move(ma)});
  list.push_back({"rrt_lc",
                  "OMPL control RRT with the learned DirectedControlSampler",
                  true,
                  {{"goal_bias", "double", "0.05", "0.:.05:1.", "OMPL RRT goal bias"},
                   {"random_fraction", "double", "0", "0.:0.05:1.",
                    "share of sampleTo calls using a random control instead of the learned one"}}});
  list.push_back({"sst",
                  "OMPL 1.5.2 control SST, untouched (random controls, optimises path length)",
                  false,
                  {{"goal_bias", "double", "0.05", "0.:.05:1.", "OMPL SST goal bias"},
                   {"selection_radius", "double", "0.2", "0.:.1:100.",
                    "OMPL SST delta_BN, metres of the state-space distance"},
                   {"pruning_radius", "double", "0.1", "0.:.1:100.",
                    "OMPL SST delta_s, metres of the state-space distance"}}});
  list.push_back({"rrt",
                  "OMPL control RRT with SimpleDirectedControlSampler(k = blossom), untouched",
                  false,
                  {{"goal_bias", "double", "0.05", "0.:.05:1.", "OMPL RRT goal bias"}}});
  return list;
}

}  // namespace

const std::vector<PlannerInfo>& ListPlanners() {
  static const std::vector<PlannerInfo>* const kList =
      new std::vector<PlannerInfo>(BuildPlannerList());
  return *kList;
}

const PlannerInfo* FindPlanner(const std::string& name) {
  for (const PlannerInfo& p : ListPlanners()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

absl::StatusOr<std::unique_ptr<Expander>> MakeExpander(const std::string& name,
                                                       const PlanWorld& world, const GoalSpec& goal,
                                                       const PlanQuery& query) {
  if (name == "random") return std::unique_ptr<Expander>(new RandomExpander(world.robot));
  if (name != "lc_sample" && name != "lc_ma") {
    return absl::InvalidArgumentError(absl::StrCat("unknown expansion function '", name, "'"));
  }
  if (world.controller == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat("expansion '", name, "' needs a learned controller"));
  }
  if (name == "lc_sample") {
    return std::unique_ptr<Expander>(new LcSampleExpander(world.controller));
  }
  return MakeMedialExpander(world, goal, query);
}

namespace {

absl::Status ApplyParams(ob::Planner* planner, const PlanQuery& query, const PlannerInfo& info) {
  for (const auto& [key, value] : query.params) {
    bool known = false;
    for (const ParamInfo& p : info.params) known = known || p.name == key;
    if (!known) continue;  // consumed elsewhere (e.g. medial_weight, random_fraction)
    if (!planner->params().hasParam(key)) continue;
    if (!planner->params().setParam(key, value)) {
      return absl::InvalidArgumentError(absl::StrCat("params[", key, "]: bad value '", value, "'"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<ob::PlannerPtr> MakePlanner(const PlanWorld& world, const PlanQuery& query,
                                           const oc::SpaceInformationPtr& si) {
  const PlannerInfo* info = FindPlanner(query.planner);
  if (info == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("planner: unknown '", query.planner, "'"));
  }
  ob::PlannerPtr planner;
  const std::string& name = query.planner;
  if (name == "dirt_rand" || name == "dirt_lc" || name == "dirt_ma") {
    const std::string expansion =
        name == "dirt_rand" ? "random" : (name == "dirt_lc" ? "lc_sample" : "lc_ma");
    absl::StatusOr<std::unique_ptr<Expander>> expander =
        MakeExpander(expansion, world, query.goal, query);
    if (!expander.ok()) return expander.status();
    DirtParams params;
    params.blossom = query.blossom;
    params.stop_at_first_solution = query.stop_at_first_solution;
    auto dirt = std::make_shared<Dirt>(si, world.robot, *std::move(expander), query.seed, params);
    dirt->setName(name);
    planner = dirt;
  } else if (name == "rrt_lc") {
    if (world.controller == nullptr) {
      return absl::FailedPreconditionError("planner rrt_lc needs a learned controller");
    }
    LearnedDirectedControlSampler::Options options;
    options.seed = query.seed;
    if (auto it = query.params.find("random_fraction"); it != query.params.end()) {
      if (!absl::SimpleAtod(it->second, &options.random_fraction) ||
          !(options.random_fraction >= 0.0 && options.random_fraction <= 1.0)) {
        return absl::InvalidArgumentError(
            absl::StrCat("params[random_fraction]: '", it->second, "' is not in [0, 1]"));
      }
    }
    si->setDirectedControlSamplerAllocator(MakeLearnedSamplerAllocator(world.controller, options));
    planner = std::make_shared<oc::RRT>(si);
    planner->setName(name);
  } else if (name == "rrt") {
    const unsigned k = static_cast<unsigned>(query.blossom);
    si->setDirectedControlSamplerAllocator([k](const oc::SpaceInformation* s) {
      return std::make_shared<oc::SimpleDirectedControlSampler>(s, k);
    });
    planner = std::make_shared<oc::RRT>(si);
    planner->setName(name);
  } else if (name == "sst") {
    planner = std::make_shared<oc::SST>(si);
    planner->setName(name);
  }
  if (absl::Status s = ApplyParams(planner.get(), query, *info); !s.ok()) return s;
  return planner;
}

}  // namespace lcplan::plan
