// Where the shipped maps are, for the programs' defaults.
#ifndef LCPLAN_MAP_MAP_DIR_H_
#define LCPLAN_MAP_MAP_DIR_H_

namespace lcplan::map {

// The shipped maps' MovingAI .map files (and their .scen), relative to the repository root: the
// default map directory of the client and the bench programs. deploy/bundle-maps.sh bundles them
// into bundle::kDefaultBundleDir.
inline constexpr char kDefaultMapDir[] = "data/maps";

}  // namespace lcplan::map

#endif  // LCPLAN_MAP_MAP_DIR_H_
