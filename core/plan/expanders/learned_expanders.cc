#include "core/plan/expanders/learned_expanders.h"

#include <algorithm>
#include <utility>

#include "core/plan/world_checker.h"
#include "lcplan/bundle/bundle.h"
#include "lcplan/learn/controller.h"
#include "lcplan/learn/features.h"
#include "lcplan/medial/vector_field.h"
#include "lcplan/scene/scene.h"

namespace lcplan::plan {

static_assert(kModelHealthInputs == learn::kMaxFeatures);

LcSampleExpander::LcSampleExpander(std::shared_ptr<const learn::Controller> controller)
    : controller_(std::move(controller)), eps_(dynamics::PaperEpsilon(controller_->robot())) {}

LcSampleExpander::~LcSampleExpander() = default;

void LcSampleExpander::Expand(const dynamics::State& from, int count, bool /*first*/, Rng& rng,
                              std::vector<Edge>* out) {
  for (int i = 0; i < count; ++i) {
    const dynamics::State waypoint = controller_->SampleWaypoint(from, rng);
    const learn::Prediction p = controller_->Predict(from, waypoint);
    Count(from, waypoint, p);
    out->push_back({p.control, p.steps});
  }
}

void LcSampleExpander::Count(const dynamics::State& from, const dynamics::State& waypoint,
                             const learn::Prediction& p) {
  const bool measure = health_.queries % kModelHealthMeasureEvery == 0;
  health_.AddQuery(p.out_of_range_input);
  if (!measure) return;
  const dynamics::State reached = controller_->robot().Propagate(from, p.control, p.steps);
  ++health_.measured;
  if (dynamics::WithinEpsilon(reached, waypoint, eps_)) ++health_.within_epsilon;
  health_.AddMiss(dynamics::DistanceE(reached, waypoint));
}

namespace {

// lc_ma: the blossom's first edge towards the medial-axis waypoint, the rest lc_sample.
class MedialExpander : public Expander {
 public:
  MedialExpander(std::shared_ptr<const learn::Controller> controller,
                 std::shared_ptr<const bundle::Bundle> bundle,
                 std::shared_ptr<const medial::AttractiveField> field, double w, bool forward_speed,
                 bool reachable)
      : controller_(controller),
        bundle_(std::move(bundle)),
        field_(std::move(field)),
        w_(w),
        forward_speed_(forward_speed),
        reachable_(reachable),
        sample_(std::move(controller)) {}

  void Expand(const dynamics::State& from, int count, bool first, Rng& rng,
              std::vector<Edge>* out) override {
    int rest = count;
    if (first) {
      const medial::MedialWaypoint m = field_->Waypoint(from, controller_->reach_m(), w_);
      if (m.stop != medial::WaypointStop::kNoDirection) {
        dynamics::State waypoint;
        waypoint.x = m.x_m;
        waypoint.y = m.y_m;
        waypoint.theta = m.heading_rad;
        if (forward_speed_) {
          waypoint.v_left = waypoint.v_right = controller_->robot().wheel_speed_max_mps();
        } else {
          controller_->SampleGoalWheelSpeeds(rng, &waypoint.v_left, &waypoint.v_right);
        }
        if (reachable_) waypoint = controller_->NearestReachable(from, waypoint);
        const learn::Prediction p = controller_->Predict(from, waypoint);
        sample_.Count(from, waypoint, p);
        out->push_back({p.control, p.steps, /*exploit=*/true});
        --rest;
      }
    }
    if (rest > 0) sample_.Expand(from, rest, first, rng, out);
  }
  // The medial edges and the lc_sample ones together (as lcplan-bench-edges counts them).
  const ModelHealthStats* health() const override { return sample_.health(); }

 private:
  std::shared_ptr<const learn::Controller> controller_;
  std::shared_ptr<const bundle::Bundle> bundle_;  // keeps field_'s pointers alive
  std::shared_ptr<const medial::AttractiveField> field_;
  double w_;
  bool forward_speed_;  // second order: aim at top forward speed, not a histogram sample
  bool reachable_;      // project the waypoint onto what the current speeds reach
  LcSampleExpander sample_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<Expander>> MakeMedialExpander(const PlanWorld& world,
                                                             const GoalSpec& goal,
                                                             double medial_weight,
                                                             bool forward_speed, bool reachable,
                                                             bool avoid_obstacles) {
  if (world.controller == nullptr) {
    return absl::FailedPreconditionError("dirt_ma needs a learned controller");
  }
  if (world.bundle == nullptr) {
    return absl::FailedPreconditionError("dirt_ma needs a map bundle (medial axis)");
  }
  // A request's static obstacles close what they cover: the medial axis's cost-to-go is computed
  // around them (and sight lines stop at them), so the exploit edge does not lead into a street
  // they close. Without a scene (or one that moves only) it is the bundle's cached field.
  // (Rasterised once per plan on the bundle's grid: the sight lines ask for cell centres.)
  medial::PointBlockedFn blocked;
  if (avoid_obstacles) blocked = StaticSceneBlockedFn(world, 0.0);
  absl::StatusOr<std::shared_ptr<const medial::AttractiveField>> field =
      world.bundle->fields().ForGoal(goal.x_m, goal.y_m, std::move(blocked));
  if (!field.ok()) return field.status();
  return std::unique_ptr<Expander>(new MedialExpander(
      world.controller, world.bundle, *std::move(field), medial_weight, forward_speed, reachable));
}

}  // namespace lcplan::plan
