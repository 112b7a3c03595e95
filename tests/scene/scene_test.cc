// The request's scene: every bad input named, the timed-path semantics, and the step rule checked
// against brute force at a fine time step (random discs, polygons and tracks; straight and curved
// robot motion in closed form), for soundness (a passing trajectory never touches an obstacle at
// any instant) and bounded conservatism.
#include "lcplan/scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/scene/geometry.h"

namespace lcplan::scene {
namespace {

const Box kMap{0.0, 40.0, 0.0, 30.0};
const RobotDisc kRobot{0.3, 0.7, 0.1};

ObstacleSpec Disc(double x, double y, double r) {
  ObstacleSpec o;
  o.shape = ShapeKind::kDisc;
  o.centre = {x, y};
  o.radius_m = r;
  return o;
}

ObstacleSpec Square(double x, double y, double half) {
  ObstacleSpec o;
  o.shape = ShapeKind::kPolygon;
  o.vertices = {
      {x - half, y - half}, {x + half, y - half}, {x + half, y + half}, {x - half, y + half}};
  return o;
}

std::shared_ptr<const Scene> Make(const SceneSpec& spec) {
  auto s = Scene::Create(spec, kMap, kRobot);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? *s : nullptr;
}

// The error of Create for `spec`, expected INVALID_ARGUMENT.
std::string ErrorOf(const SceneSpec& spec, const SceneLimits& limits = {}) {
  auto s = Scene::Create(spec, kMap, kRobot, limits);
  EXPECT_FALSE(s.ok());
  if (s.ok()) return "";
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(s.status().message());
}

SceneSpec One(ObstacleSpec o) {
  SceneSpec spec;
  spec.obstacles.push_back(std::move(o));
  return spec;
}

TEST(SceneCreate, NamesEveryBadField) {
  ObstacleSpec nan_disc = Disc(NAN, 1, 1);
  EXPECT_NE(ErrorOf(One(nan_disc)).find("obstacles[0].disc.x_m: is not finite"), std::string::npos);
  EXPECT_NE(ErrorOf(One(Disc(1, 1, 0))).find("obstacles[0].disc.radius_m"), std::string::npos);
  EXPECT_NE(ErrorOf(One(Disc(1, 1, INFINITY))).find("obstacles[0].disc.radius_m"),
            std::string::npos);
  ObstacleSpec two = Square(5, 5, 1);
  two.vertices.resize(2);
  EXPECT_NE(ErrorOf(One(two)).find("obstacles[0].polygon.vertices: 2 vertices"), std::string::npos);
  ObstacleSpec bowtie;  // edges 1 and 3 cross at (1.82, 1.09); the area is not zero
  bowtie.shape = ShapeKind::kPolygon;
  bowtie.vertices = {{0, 0}, {4, 0}, {0, 2}, {5, 3}};
  EXPECT_NE(ErrorOf(One(bowtie)).find("not simple"), std::string::npos);
  ObstacleSpec repeated = Square(5, 5, 1);
  repeated.vertices.insert(repeated.vertices.begin() + 1, repeated.vertices[1]);
  EXPECT_NE(ErrorOf(One(repeated)).find("obstacles[0].polygon"), std::string::npos);
  ObstacleSpec flat;
  flat.shape = ShapeKind::kPolygon;
  flat.vertices = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_NE(ErrorOf(One(flat)).find("zero area"), std::string::npos);

  SceneSpec paths;
  paths.obstacles = {Disc(1, 1, 0.3), Disc(5, 5, 0.3)};
  paths.obstacles[1].motion = MotionKind::kPath;
  paths.obstacles[1].path = {{0, 5, 5}, {1, 6, 5}, {1, 7, 5}};
  EXPECT_NE(ErrorOf(paths).find("obstacles[1].path.points[2].t_s"), std::string::npos);
  paths.obstacles[1].path = {{0, 5, 5}, {1, 6, 5}, {2, NAN, 5}};
  EXPECT_NE(ErrorOf(paths).find("obstacles[1].path.points[2].x_m: is not finite"),
            std::string::npos);
  paths.obstacles[1].path = {{0, 5, 5}, {0.1, 25, 5}};
  EXPECT_NE(ErrorOf(paths).find("obstacles[1].path.points[1]: speed 200 m/s"), std::string::npos);
  paths.obstacles[1].path.clear();
  EXPECT_NE(ErrorOf(paths).find("obstacles[1].path.points: 0 points"), std::string::npos);

  ObstacleSpec fast = Disc(5, 5, 0.3);
  fast.motion = MotionKind::kVelocity;
  fast.vx_mps = NAN;
  EXPECT_NE(ErrorOf(One(fast)).find("obstacles[0].velocity.vx_mps"), std::string::npos);
  fast.vx_mps = 60;
  EXPECT_NE(ErrorOf(One(fast)).find("obstacles[0].velocity: speed 60"), std::string::npos);
  ObstacleSpec bad_id = Disc(5, 5, 0.3);
  bad_id.id = "car\n[info] forged";
  EXPECT_NE(ErrorOf(One(bad_id)).find("obstacles[0].id"), std::string::npos);

  SceneLimits two_max;
  two_max.max_obstacles = 2;
  SceneSpec three;
  three.obstacles = {Disc(1, 1, 1), Disc(2, 2, 1), Disc(3, 3, 1)};
  EXPECT_NE(ErrorOf(three, two_max).find("obstacles: 3 obstacles, more than"), std::string::npos);
  SceneSpec margin = One(Disc(1, 1, 1));
  margin.safety_margin_m = NAN;
  EXPECT_NE(ErrorOf(margin).find("safety_margin_m"), std::string::npos);
  margin.safety_margin_m = -0.1;
  EXPECT_NE(ErrorOf(margin).find("safety_margin_m"), std::string::npos);
}

OccupancySpec Patch(double x0, double y0, int w, int h, double res) {
  OccupancySpec p;
  p.origin_x_m = x0;
  p.origin_y_m = y0;
  p.resolution_m = res;
  p.width = w;
  p.height = h;
  p.data.assign(static_cast<size_t>(w) * h, 0);
  return p;
}

TEST(SceneCreate, NamesEveryBadPatchField) {
  SceneSpec spec;
  spec.occupancy = Patch(1, 1, 10, 10, 0.05);
  spec.occupancy->data.pop_back();
  EXPECT_NE(ErrorOf(spec).find("occupancy.data: 99 values, width * height is 100"),
            std::string::npos);
  spec.occupancy = Patch(1, 1, 10, 10, 0.0);
  EXPECT_NE(ErrorOf(spec).find("occupancy.resolution_m"), std::string::npos);
  spec.occupancy = Patch(1, 1, 10, 10, 0.05);
  spec.occupancy->data[12] = 101;
  EXPECT_NE(ErrorOf(spec).find("occupancy.data: cell 12 (column 2, row 1) is 101"),
            std::string::npos);
  spec.occupancy = Patch(1, 1, 10, 10, 0.05);
  spec.occupancy->occupied_threshold = 101;
  EXPECT_NE(ErrorOf(spec).find("occupancy.occupied_threshold"), std::string::npos);
  spec.occupancy = Patch(100, 100, 10, 10, 0.05);
  EXPECT_NE(ErrorOf(spec).find("wholly outside the map"), std::string::npos);
  SceneLimits small;
  small.max_occupancy_cells = 50;
  spec.occupancy = Patch(1, 1, 10, 10, 0.05);
  EXPECT_NE(ErrorOf(spec, small).find("100 cells, more than the server's limit of 50"),
            std::string::npos);
}

TEST(Scene, TimedPathIsHeldBeforeItsFirstAndAfterItsLastPoint) {
  ObstacleSpec person = Disc(10, 10, 0.3);
  person.motion = MotionKind::kPath;
  person.path = {{2.0, 10, 10}, {4.0, 14, 10}};
  auto scene = Make(One(person));
  ASSERT_NE(scene, nullptr);
  EXPECT_NEAR(scene->ClearanceM(10, 10, 0.0), -0.3, 1e-12);    // held at the first point
  EXPECT_NEAR(scene->ClearanceM(12, 10, 3.0), -0.3, 1e-12);    // halfway
  EXPECT_NEAR(scene->ClearanceM(14, 10, 100.0), -0.3, 1e-12);  // held at the last point
  EXPECT_NEAR(scene->ClearanceM(10, 10, 100.0), 3.7, 1e-12);
  EXPECT_TRUE(scene->has_moving());
  EXPECT_FALSE(scene->has_static());
  EXPECT_TRUE(scene->StaticallyFree(10, 10, 0.0));  // it moves on
}

// SceneSpec::start inside an obstacle's margin lowers that obstacle's margin (only its) to what
// the start keeps less room for a first step; a start outside every margin lowers nothing.
TEST(Scene, AStartInsideAMarginLowersThatMarginOnly) {
  SceneSpec spec;
  spec.obstacles = {Disc(10.0, 10.0, 0.5), Disc(20.0, 10.0, 0.5)};
  spec.obstacles[0].id = "car";
  spec.safety_margin_m = 0.2;
  spec.start = Point{10.0 + 0.5 + kRobot.radius_m + 0.05, 10.0};
  auto scene = Make(spec);
  ASSERT_NE(scene, nullptr);
  ASSERT_EQ(scene->lowered_margins().size(), 1u);
  EXPECT_EQ(scene->lowered_margins()[0].obstacle, 0);
  EXPECT_EQ(scene->lowered_margins()[0].id, "car");
  // What the start keeps (0.05 m) less half a step of the robot (the disc stands still).
  const double slack_m = 0.5 * kRobot.max_speed_mps * kRobot.step_s;
  EXPECT_NEAR(scene->lowered_margins()[0].clearance_m, 0.05 - slack_m, 1e-9);
  EXPECT_NEAR(scene->ClearanceM(spec.start->x_m, spec.start->y_m, 0.0), kRobot.radius_m + slack_m,
              1e-9);
  // The other obstacle keeps the whole margin.
  EXPECT_NEAR(scene->ClearanceM(21.0, 10.0, 0.0), 0.5 - 0.2, 1e-9);
  spec.start = Point{15.0, 10.0};
  EXPECT_TRUE(Make(spec)->lowered_margins().empty());
}

TEST(Scene, ContactNamesTheObstacle) {
  SceneSpec spec;
  spec.obstacles = {Disc(5, 5, 1.0), Square(20, 20, 1.0)};
  spec.obstacles[1].id = "road_works";
  spec.safety_margin_m = 0.2;
  auto scene = Make(spec);
  ASSERT_NE(scene, nullptr);
  Contact c;
  EXPECT_NEAR(scene->StaticClearanceM(20, 21.5, &c), 0.3, 1e-12);  // 0.5 m less the margin
  EXPECT_EQ(c.obstacle, 1);
  EXPECT_EQ(c.id, "road_works");
  EXPECT_FALSE(scene->StaticallyFree(20, 21.45, 0.0));
  EXPECT_TRUE(scene->StaticallyFree(20, 21.55, 0.0));
}

// Robot motion in closed form (first order, constant wheel speeds v, omega) for the brute force.
struct Motion {
  double x, y, theta, v, omega;
  dynamics::State At(double t) const {
    dynamics::State s;
    if (std::abs(omega) < 1e-12) {
      s.x = x + v * t * std::cos(theta);
      s.y = y + v * t * std::sin(theta);
    } else {
      s.x = x + v / omega * (std::sin(theta + omega * t) - std::sin(theta));
      s.y = y - v / omega * (std::cos(theta + omega * t) - std::cos(theta));
    }
    s.theta = theta + omega * t;
    return s;
  }
};

// Random obstacles near the middle of the map: static and moving discs and squares, velocities
// and timed paths.
SceneSpec RandomScene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(12, 28), uy(8, 22), ur(0.2, 1.0), uv(-1.5, 1.5);
  SceneSpec spec;
  const int n = 1 + static_cast<int>(rng() % 12);
  for (int i = 0; i < n; ++i) {
    ObstacleSpec o =
        rng() % 2 ? Disc(ux(rng), uy(rng), ur(rng)) : Square(ux(rng), uy(rng), ur(rng));
    switch (rng() % 3) {
      case 0:
        break;
      case 1:
        o.motion = MotionKind::kVelocity;
        o.vx_mps = uv(rng);
        o.vy_mps = uv(rng);
        break;
      default: {
        o.motion = MotionKind::kPath;
        double t = std::uniform_real_distribution<double>(-1, 2)(rng);
        double x = ux(rng), y = uy(rng);
        for (int k = 0; k < 4; ++k) {
          o.path.push_back({t, x, y});
          t += std::uniform_real_distribution<double>(0.5, 3)(rng);
          x += uv(rng) * 2;
          y += uv(rng) * 2;
        }
      }
    }
    spec.obstacles.push_back(o);
  }
  spec.safety_margin_m = rng() % 2 ? 0.0 : 0.1;
  return spec;
}

// StaticMask is StaticallyFree at every cell centre (it evaluates only near the static obstacles
// and the patch; everything else must come out free), for margins below and above 0.
TEST(Scene, StaticMaskIsStaticallyFreeAtEveryCellCentre) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    SceneSpec spec = RandomScene(rng);
    if (trial % 2 == 0) {
      spec.occupancy = Patch(14.0, 9.0, 60, 40, 0.05);
      for (int i = 0; i < 60 * 40; i += 7) spec.occupancy->data[static_cast<std::size_t>(i)] = 100;
    }
    auto scene = Make(spec);
    ASSERT_NE(scene, nullptr);
    for (const double margin_m : {-0.07, 0.0, 0.035}) {
      const int w = 400, h = 300;
      const std::vector<std::uint8_t> mask = scene->StaticMask(0.0, 0.0, 0.1, w, h, margin_m);
      ASSERT_EQ(mask.size(), static_cast<std::size_t>(w) * h);
      int blocked = 0;
      for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
          const bool free = scene->StaticallyFree((c + 0.5) * 0.1, (r + 0.5) * 0.1, margin_m);
          ASSERT_EQ(mask[static_cast<std::size_t>(r) * w + c] != 0, !free)
              << "trial " << trial << " cell " << c << "," << r;
          blocked += free ? 0 : 1;
        }
      }
      if (scene->has_static()) {
        EXPECT_GT(blocked, 0) << "trial " << trial;
      }
    }
  }
}

TEST(ScenePathFree, AgreesWithBruteForceAtAFineTimeStep) {
  std::mt19937_64 rng(7);
  int passed = 0, rejected = 0, conservative = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const SceneSpec spec = RandomScene(rng);
    auto scene = Make(spec);
    ASSERT_NE(scene, nullptr);
    std::uniform_real_distribution<double> ux(10, 30), uy(6, 24), uth(-M_PI, M_PI), uv(-0.7, 0.7),
        uw(-1.5, 1.5);
    const Motion m{ux(rng), uy(rng), uth(rng), uv(rng), rng() % 3 ? uw(rng) : 0.0};
    const long start_steps = static_cast<long>(rng() % 40);
    const int steps = 1 + static_cast<int>(rng() % 40);
    std::vector<dynamics::State> states;
    for (int k = 0; k <= steps; ++k) states.push_back(m.At(k * kRobot.step_s));
    // Brute force: the true clearance at every 1/200 of a step, from the scene's own distances
    // at those times (ClearanceM: every obstacle, no index). Sampling only makes the minimum
    // larger, so a passing trajectory must pass here too.
    double min_clearance = INFINITY;
    for (int f = 0; f <= steps * 200; ++f) {
      const double tau = f * kRobot.step_s / 200.0;
      const dynamics::State s = m.At(tau);
      min_clearance =
          std::min(min_clearance, scene->ClearanceM(s.x, s.y, start_steps * kRobot.step_s + tau));
    }
    const bool free = scene->PathFree(states, start_steps);
    if (free) {
      ++passed;
      EXPECT_GE(min_clearance, kRobot.radius_m - 1e-9) << "trial " << trial;
    } else {
      ++rejected;
      // Conservative by at most (v_robot + v_obstacle) * dt / 2 <= (0.7 + 4.3) * 0.05 m here
      // (path segments up to ~4.3 m/s).
      if (min_clearance >= kRobot.radius_m) ++conservative;
      EXPECT_LT(min_clearance, kRobot.radius_m + 0.25) << "trial " << trial;
    }
  }
  // Both branches are exercised.
  EXPECT_GT(passed, 50);
  EXPECT_GT(rejected, 20);
  EXPECT_LT(conservative, rejected / 2);
}

// A second-order robot's steps are bounded by its wheel speeds (dynamics::StepTravelBoundM), not
// by its top speed: the same brute force, on propagated states (random wheel speeds and
// accelerations), with the fine positions from the same dynamics at 1/100 of the step. And a robot
// at rest 1 cm outside a static obstacle's margin may leave it, where a first-order robot, whose
// states carry no speed, may not.
TEST(ScenePathFree, SecondOrderStepsAreBoundedByTheirWheelSpeeds) {
  dynamics::SecondOrderParams coarse_params;
  dynamics::SecondOrderParams fine_params;
  fine_params.timing.step_s = coarse_params.timing.step_s / 100.0;
  const dynamics::Robot coarse(coarse_params), fine(fine_params);
  const RobotDisc disc{0.3, coarse.max_speed_mps(), coarse.step_s(),
                       dynamics::System::kSecondOrder};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(10, 30), uy(6, 24), uth(-M_PI, M_PI), uv(-0.7, 0.7),
      ua(-0.2, 0.2);
  int passed = 0, rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto scene = Scene::Create(RandomScene(rng), kMap, disc);
    ASSERT_TRUE(scene.ok()) << scene.status();
    const dynamics::State start{ux(rng), uy(rng), uth(rng), uv(rng), uv(rng)};
    const dynamics::Control u{ua(rng), ua(rng)};
    const int steps = 1 + static_cast<int>(rng() % 30);
    const long start_steps = static_cast<long>(rng() % 40);
    std::vector<dynamics::State> states, fine_states;
    coarse.Propagate(start, u, steps, &states);
    fine.Propagate(start, u, steps * 100, &fine_states);
    double min_clearance = INFINITY;
    for (std::size_t f = 0; f < fine_states.size(); ++f) {
      const double t_s = start_steps * disc.step_s + static_cast<double>(f) * fine.step_s();
      min_clearance =
          std::min(min_clearance, (*scene)->ClearanceM(fine_states[f].x, fine_states[f].y, t_s));
    }
    if ((*scene)->PathFree(states, start_steps)) {
      ++passed;
      EXPECT_GE(min_clearance, disc.radius_m - 1e-6) << "trial " << trial;
    } else {
      ++rejected;
    }
  }
  EXPECT_GT(passed, 50);
  EXPECT_GT(rejected, 20);

  SceneSpec spec = One(Disc(20.0, 15.0, 0.5));
  spec.safety_margin_m = 0.1;
  const dynamics::State at_rest{20.0 + 0.5 + 0.1 + disc.radius_m + 0.01, 15.0, 0.0, 0.0, 0.0};
  std::vector<dynamics::State> away;
  coarse.Propagate(at_rest, {0.2, 0.2}, 1, &away);
  auto second = Scene::Create(spec, kMap, disc);
  ASSERT_TRUE(second.ok());
  EXPECT_TRUE((*second)->PathFree(away, 0));
  EXPECT_FALSE(Make(spec)->PathFree(away, 0));  // kRobot: first order
}

TEST(ScenePathFree, RejectsAPersonWalkingThroughTheRobot) {
  // The robot drives east along y = 10 at 0.7 m/s; a person walks south across x = 15 and is
  // there when the robot is (t = 5 s); half a second later they would have passed.
  ObstacleSpec person = Disc(15, 12, 0.3);
  person.motion = MotionKind::kVelocity;
  person.vy_mps = -0.4;
  auto scene = Make(One(person));
  ASSERT_NE(scene, nullptr);
  const Motion m{11.5, 10, 0, 0.7, 0};
  std::vector<dynamics::State> states;
  for (int k = 0; k <= 100; ++k) states.push_back(m.At(k * 0.1));
  EXPECT_FALSE(scene->PathFree(states, 0));
  // Starting 5 s later the person is long gone.
  EXPECT_TRUE(scene->PathFree(states, 50));
}

TEST(ScenePathFree, RejectsAFastObstacleThatPassesBetweenTwoStates) {
  // The robot stands at (15, 10); a disc crosses it at 16 m/s, 0.8 m to its left at t = 0 and
  // 0.8 m to its right at t = 0.1 s: both step states are clear, the instant between is not.
  ObstacleSpec dart = Disc(14.2, 10, 0.3);
  dart.motion = MotionKind::kVelocity;
  dart.vx_mps = 16.0;
  auto scene = Make(One(dart));
  ASSERT_NE(scene, nullptr);
  const std::vector<dynamics::State> still = {{15, 10, 0}, {15, 10, 0}};
  EXPECT_GE(scene->ClearanceM(15, 10, 0.0), 0.3);
  EXPECT_GE(scene->ClearanceM(15, 10, 0.1), 0.3);
  EXPECT_LT(scene->ClearanceM(15, 10, 0.05), 0.0);
  EXPECT_FALSE(scene->PathFree(still, 0));
  EXPECT_TRUE(scene->PathFree(still, 10));  // a second later it is 16 m away
}

TEST(ScenePathFree, PatchBlocksLikeTheMapWithCellsAsFullSquares) {
  SceneSpec spec;
  spec.occupancy = Patch(10, 10, 200, 200, 0.05);  // 10 m x 10 m at 5 cm
  OccupancySpec& p = *spec.occupancy;
  for (int r = 80; r < 120; ++r) {
    for (int c = 90; c < 110; ++c) p.data[static_cast<size_t>(r) * 200 + c] = 100;  // 1 x 2 m
  }
  p.data[5] = -1;  // unknown: blocked
  p.data[7] = 50;  // below the default threshold 65: free
  auto scene = Make(spec);
  ASSERT_NE(scene, nullptr);
  EXPECT_TRUE(scene->has_patch());
  // The block covers x in [14.5, 15.5], y in [14, 16].
  EXPECT_FALSE(scene->StaticallyFree(14.3, 15.0, 0.0));
  EXPECT_TRUE(scene->StaticallyFree(14.1, 15.0, 0.0));
  EXPECT_FALSE(scene->StaticallyFree(10.25 + 0.2, 10.0 + 0.1, 0.0));  // near the unknown cell 5
  EXPECT_LT(scene->StaticClearanceM(10.37, 10.2), 0.2);  // cell 7 (x 10.35..10.40) is free...
  const Motion across{13, 15, 0, 0.7, 0};
  std::vector<dynamics::State> states;
  for (int k = 0; k <= 40; ++k) states.push_back(across.At(k * 0.1));
  EXPECT_FALSE(scene->PathFree(states, 0));
  const Motion below{13, 13.5, 0, 0.7, 0};
  states.clear();
  for (int k = 0; k <= 40; ++k) states.push_back(below.At(k * 0.1));
  EXPECT_TRUE(scene->PathFree(states, 0));  // 0.5 m below the block: clear of the 0.3 m disc
}

TEST(ScenePatch, ClearanceIsALowerBoundOfTheDistanceToBlockedSquares) {
  std::mt19937_64 rng(11);
  SceneSpec spec;
  spec.occupancy = Patch(10.02, 9.97, 60, 40, 0.05);
  OccupancySpec& p = *spec.occupancy;
  std::vector<std::pair<int, int>> blocked;
  for (int i = 0; i < 40; ++i) {
    const int c = static_cast<int>(rng() % 60), r = static_cast<int>(rng() % 40);
    p.data[static_cast<size_t>(r) * 60 + c] = i % 5 == 0 ? -1 : 100;
    blocked.push_back({c, r});
  }
  auto scene = Make(spec);
  ASSERT_NE(scene, nullptr);
  std::uniform_real_distribution<double> ux(9.0, 14.0), uy(9.0, 12.0);
  for (int k = 0; k < 2000; ++k) {
    const double x = ux(rng), y = uy(rng);
    double truth = INFINITY;  // to the nearest blocked square
    for (auto [c, r] : blocked) {
      const double x0 = p.origin_x_m + c * 0.05, y0 = p.origin_y_m + r * 0.05;
      const double dx = std::max({x0 - x, 0.0, x - (x0 + 0.05)});
      const double dy = std::max({y0 - y, 0.0, y - (y0 + 0.05)});
      truth = std::min(truth, std::hypot(dx, dy));
    }
    const double bound = scene->StaticClearanceM(x, y);
    ASSERT_LE(bound, truth + 1e-12) << x << ", " << y;
    if (truth < 0.7) {
      EXPECT_GE(bound, truth - 0.08) << x << ", " << y;  // within ~1.5 cells
    }
  }
}

TEST(Geometry, PolygonDistanceIsZeroInsideAndExactOutside) {
  const std::vector<Point> l = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}};  // an L
  EXPECT_EQ(PolygonDistance(l, {0.5, 2.0}), 0.0);
  EXPECT_EQ(PolygonDistance(l, {4, 0.5}), 0.0);         // on the boundary
  EXPECT_NEAR(PolygonDistance(l, {2, 2}), 1.0, 1e-12);  // in the notch
  EXPECT_NEAR(PolygonDistance(l, {5, 2}), std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(CheckSimplePolygon(l, "p").ok());
}

}  // namespace
}  // namespace lcplan::scene
