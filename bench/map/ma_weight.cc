// The experiment behind the default w of U_int (VectorFieldOptions::w). Prints one JSON line per
// w, then one with the choice.
//
// For each map (Berlin/Boston/London _1_512) and 20 scenario problems (start and goal in the
// robot's largest free component, geometric shortest path >= 15 m), the medial-axis expansion is
// rolled out alone: from s, take the waypoint s' = Waypoint(s, reach 3.5 m = 0.7 m/s * 5 s), move
// straight to s' with heading s' -> s'', repeat (at most 300 waypoints) until within 0.5 m of the
// goal. Reported per w: success share, mean path length / shortest path (successes), share of
// straight moves s -> s' that are collision-free for the disc robot (a controller tracking s'
// needs room), and the mean clearance at the waypoints.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lcplan/bundle/bundle.h"
#include "lcplan/jsonl/json_line.h"

namespace {

using lcplan::bundle::Bundle;

struct Problem {
  double sx, sy, gx, gy, shortest_m;
};

struct Result {
  int runs = 0, successes = 0, moves = 0, valid_moves = 0;
  double ratio_sum = 0.0, clearance_sum = 0.0;
};

void Run(const Bundle& b, const std::vector<Problem>& problems, double w, Result* r) {
  for (const Problem& p : problems) {
    auto att = *b.fields().ForGoal(p.gx, p.gy);
    lcplan::dynamics::State s{p.sx, p.sy, 0.0};
    double length = 0.0;
    bool success = false;
    for (int k = 0; k < 300; ++k) {
      const lcplan::medial::MedialWaypoint wp = att->Waypoint(s, 3.5, w);
      if (wp.distance_m < 1e-3) break;  // stuck
      ++r->moves;
      r->valid_moves += b.collision().IsSegmentValid(s.x, s.y, wp.x_m, wp.y_m);
      r->clearance_sum += b.collision().ClearanceLowerBound(wp.x_m, wp.y_m);
      length += wp.distance_m;
      s = lcplan::dynamics::State{wp.x_m, wp.y_m, wp.heading_rad};
      if (std::hypot(s.x - p.gx, s.y - p.gy) < 0.5) {
        success = true;
        break;
      }
    }
    ++r->runs;
    if (success) {
      ++r->successes;
      r->ratio_sum += length / p.shortest_m;
    }
  }
}

}  // namespace

int main() {
  const std::vector<double> weights = {0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 0.9};
  std::vector<Result> results(weights.size());
  for (const char* name : {"Berlin_1_512", "Boston_1_512", "London_1_512"}) {
    const std::string base = std::string(LCPLAN_SOURCE_DIR) + "/data/maps/" + name;
    auto bundle = *Bundle::Build(*lcplan::map::LoadMovingAiMap(base + ".map"), {});
    auto scen = *lcplan::map::LoadScenarios(base + ".map.scen");
    std::vector<Problem> problems;
    for (size_t i = 0; i < scen.size() && problems.size() < 20; i += 37) {
      const auto& e = scen[i];
      if (!bundle->free_space().SameComponent(e.start_x_m, e.start_y_m, e.goal_x_m, e.goal_y_m)) {
        continue;
      }
      auto d = bundle->free_space().ShortestPathLengthM(e.start_x_m, e.start_y_m, e.goal_x_m,
                                                        e.goal_y_m);
      if (d.ok() && *d >= 15.0)
        problems.push_back({e.start_x_m, e.start_y_m, e.goal_x_m, e.goal_y_m, *d});
    }
    for (size_t k = 0; k < weights.size(); ++k) Run(*bundle, problems, weights[k], &results[k]);
  }
  size_t best = 0;
  double best_score = -1e9;
  for (size_t k = 0; k < weights.size(); ++k) {
    const Result& r = results[k];
    const double success = r.runs ? static_cast<double>(r.successes) / r.runs : 0.0;
    const double ratio = r.successes ? r.ratio_sum / r.successes : 0.0;
    const double valid = r.moves ? static_cast<double>(r.valid_moves) / r.moves : 0.0;
    const double clearance = r.moves ? r.clearance_sum / r.moves : 0.0;
    lcplan::jsonl::Json line;
    line["w"] = weights[k];
    line["runs"] = r.runs;
    line["success_share"] = success;
    line["length_over_shortest"] = ratio;
    line["valid_move_share"] = valid;
    line["mean_waypoint_clearance_m"] = clearance;
    line["moves"] = r.moves;
    lcplan::jsonl::PrintJsonLine(line);
    // Success first, then collision-free moves, then path length.
    const double score = 10.0 * success + 2.0 * valid - (ratio > 0 ? ratio : 10.0) * 0.5;
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  lcplan::jsonl::Json choice;
  choice["chosen_w"] = weights[best];
  choice["rule"] = "10*success_share + 2*valid_move_share - 0.5*length_over_shortest";
  lcplan::jsonl::PrintJsonLine(choice);
  return 0;
}
