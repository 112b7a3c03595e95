// The checks of Scene::Create (lcplan/scene/scene.h lists them). Pure; thread-safe.
#ifndef LCPLAN_CORE_SCENE_VALIDATE_H_
#define LCPLAN_CORE_SCENE_VALIDATE_H_

#include "absl/status/status.h"
#include "lcplan/scene/scene.h"

namespace lcplan::scene {

// OK, or INVALID_ARGUMENT naming the first offending field as the proto spells it.
absl::Status CheckSpec(const SceneSpec& spec, const Box& map, const SceneLimits& limits);

}  // namespace lcplan::scene

#endif  // LCPLAN_CORE_SCENE_VALIDATE_H_
