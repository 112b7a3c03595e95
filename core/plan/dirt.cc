#include "core/plan/dirt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/PlannerData.h>

#include "core/plan/goal.h"
#include "lcplan/dynamics/ompl_space.h"

namespace lcplan::plan {
namespace ob = ompl::base;
namespace oc = ompl::control;
using dynamics::State;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Side of a neighbour-grid cell, metres: about the largest region radius (an edge's reach).
constexpr double kGridCellM = 1.0;

struct Candidate {
  Edge edge;
  State end;
  double h = 0.0;
};

struct Node {
  State x;
  Node* parent = nullptr;
  Edge edge;             // from parent
  long total_steps = 0;  // from the root; g = total_steps * step_s exactly
  double g = 0.0;
  double h = 0.0;
  double r = 0.0;
  int bn = 0;
  bool blossom_done = false;
  bool active = false;  // in the neighbour grid (selectable)
  bool on_best_path = false;
  int failed_grows = 0;            // consecutive Grow() calls whose every tried edge was invalid
  std::vector<Candidate> pending;  // back() has the lowest h
  std::vector<Node*> children;
  std::size_t slot = 0;  // index in the node storage
  double f() const { return g + h; }
};

using dynamics::DistanceE;

template <typename T>
void EraseValue(std::vector<T>* v, const T& value) {
  auto it = std::find(v->begin(), v->end(), value);
  if (it != v->end()) {
    *it = v->back();
    v->pop_back();
  }
}

// Active nodes bucketed by (x, y) cell, for radius and nearest queries in the plane.
class Grid {
 public:
  explicit Grid(const dynamics::Extent& e)
      : x0_(e.x_min_m),
        y0_(e.y_min_m),
        nx_(std::max(1, static_cast<int>(std::ceil((e.x_max_m - e.x_min_m) / kGridCellM)))),
        ny_(std::max(1, static_cast<int>(std::ceil((e.y_max_m - e.y_min_m) / kGridCellM)))),
        cells_(static_cast<std::size_t>(nx_) * ny_) {}

  void Add(Node* n) {
    cells_[Cell(n->x.x, n->x.y)].push_back(n);
    ++size_;
  }
  void Remove(Node* n) {
    EraseValue(&cells_[Cell(n->x.x, n->x.y)], n);
    --size_;
  }
  std::size_t size() const { return size_; }

  // Appends the nodes within radius_m of (x, y) to *out.
  void Within(double x, double y, double radius_m, std::vector<Node*>* out) const {
    const int cx0 = Cx(x - radius_m), cx1 = Cx(x + radius_m);
    const int cy0 = Cy(y - radius_m), cy1 = Cy(y + radius_m);
    const double radius2 = radius_m * radius_m;
    for (int cy = cy0; cy <= cy1; ++cy) {
      for (int cx = cx0; cx <= cx1; ++cx) {
        for (Node* n : cells_[static_cast<std::size_t>(cy) * nx_ + cx]) {
          if (Distance2(n, x, y) <= radius2) out->push_back(n);
        }
      }
    }
  }

  // The nearest node to (x, y), or nullptr when empty.
  Node* Nearest(double x, double y) const {
    if (size_ == 0) return nullptr;
    const int cx = Cx(x), cy = Cy(y);
    Node* best = nullptr;
    double best_d2 = kInf;
    for (int k = 0; k <= std::max(nx_, ny_); ++k) {
      for (int yy = cy - k; yy <= cy + k; ++yy) {
        if (yy < 0 || yy >= ny_) continue;
        const bool edge_row = (yy == cy - k || yy == cy + k);
        for (int xx = cx - k; xx <= cx + k; xx += (edge_row || k == 0) ? 1 : 2 * k) {
          if (xx < 0 || xx >= nx_) continue;
          for (Node* n : cells_[static_cast<std::size_t>(yy) * nx_ + xx]) {
            const double d2 = Distance2(n, x, y);
            if (d2 < best_d2) {
              best_d2 = d2;
              best = n;
            }
          }
        }
      }
      if (best != nullptr && best_d2 <= (k * kGridCellM) * (k * kGridCellM)) break;
    }
    return best;
  }

 private:
  // Squared planar distance from n to (x, y), m^2 (no square root in the inner loops).
  static double Distance2(const Node* n, double x, double y) {
    const double dx = n->x.x - x, dy = n->x.y - y;
    return dx * dx + dy * dy;
  }
  int Cx(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - x0_) / kGridCellM)), 0, nx_ - 1);
  }
  int Cy(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - y0_) / kGridCellM)), 0, ny_ - 1);
  }
  std::size_t Cell(double x, double y) const {
    return static_cast<std::size_t>(Cy(y)) * nx_ + Cx(x);
  }

  double x0_, y0_;
  int nx_, ny_;
  std::vector<std::vector<Node*>> cells_;
  std::size_t size_ = 0;
};

dynamics::Extent ExtentOf(const dynamics::Robot& robot, const ob::StateSpacePtr& space) {
  const ob::SE2StateSpace* se2 =
      robot.system() == dynamics::System::kFirstOrder
          ? space->as<ob::SE2StateSpace>()
          : space->as<ob::CompoundStateSpace>()->getSubspace(0)->as<ob::SE2StateSpace>();
  const ob::RealVectorBounds& b = se2->getBounds();
  return {b.low[0], b.high[0], b.low[1], b.high[1]};
}

// The path from the root to `leaf` as an OMPL control path.
std::shared_ptr<oc::PathControl> BuildPath(const oc::SpaceInformationPtr& si,
                                           const dynamics::Robot& robot, const Node* leaf) {
  std::vector<const Node*> chain;
  for (const Node* n = leaf; n != nullptr; n = n->parent) {
    chain.push_back(n);
  }
  std::reverse(chain.begin(), chain.end());
  auto path = std::make_shared<oc::PathControl>(si);
  ob::State* s = si->allocState();
  oc::Control* u = si->allocControl();
  for (std::size_t i = 0; i < chain.size(); ++i) {
    dynamics::ToOmpl(robot, chain[i]->x, s);
    if (i == 0) {
      path->append(s);
    } else {
      dynamics::ToOmpl(chain[i]->edge.control, u);
      path->append(s, u, chain[i]->edge.steps * robot.step_s());
    }
  }
  si->freeControl(u);
  si->freeState(s);
  return path;
}

}  // namespace

struct Dirt::Impl {
  std::vector<std::unique_ptr<Node>> storage;
  std::unique_ptr<Grid> grid;
  Node* root = nullptr;
  Node* best_goal = nullptr;
  double best_cost = kInf;
  Node* closest = nullptr;
  double closest_dist = kInf;
  double max_radius = 0.0;
  Node* sel = nullptr;
  bool child_ext = false;
  Rng rng;
  const SpecGoal* goal = nullptr;
  dynamics::Extent extent;
  // Scratch.
  std::vector<State> traj;
  std::vector<Edge> edges;
  std::vector<Node*> nbrs;
  std::vector<Node*> near;  // Containing()'s candidates
  // Planner-data storage (states / controls referenced by PlannerData vertices and edges).
  mutable std::vector<ob::State*> pd_states;
  mutable std::vector<oc::Control*> pd_controls;
};

const DirtParamFields& DirtFields() {
  static const DirtParamFields* const kFields = new DirtParamFields{
      Field("blossom", &DirtParams::blossom,
            std::to_string(kMinBlossom) + ":" + std::to_string(kMaxBlossom),
            "edges generated at a node's first expansion (PlanQuery::blossom)"),
      Field("use_pruning", &DirtParams::use_pruning, "0,1",
            "drop / prune nodes whose dominance region lies inside a better node's"),
      Field("add_random_control", &DirtParams::add_random_control, "0,1",
            "add one uniform random edge to every expansion batch (probabilistic completeness)"),
      Field("random_fraction", &DirtParams::random_fraction, "0.:0.05:1.",
            "share of edges drawn as uniform random edges instead of learned ones (same number "
            "of propagations) until the first exact solution"),
      Field("refine_random_fraction", &DirtParams::refine_random_fraction, "0.:0.05:1.",
            "random_fraction once an exact solution exists, while refining it"),
      Field("stop_at_first_solution", &DirtParams::stop_at_first_solution, "0,1",
            "stop at the first exact solution (PlanQuery::stop_at_first_solution)"),
      Field("retire_after_failures", &DirtParams::retire_after_failures, "0:1:64",
            "with moving request obstacles: retire a node after this many expansions in a row "
            "whose every edge was invalid (one they will run into; 0: never)"),
      Field("refine_every", &DirtParams::refine_every, "0:1:64",
            "once a solution exists, every this many iterations one is a refinement attempt on "
            "it (a few edges made faster and re-shot onto their old end) instead of an "
            "expansion (0: never)"),
      Field("refine_backoff", &DirtParams::refine_backoff, "0:1:1024",
            "after this many failed refinement attempts in a row the gap to the next doubles "
            "(up to 16 x refine_every) until the incumbent improves again (0: a fixed gap)"),
  };
  return *kFields;
}

void Dirt::DeclareToOmpl(const ParamField<DirtParams>& field) {
  const ParamSpec& spec = field.spec;
  DirtParams* const p = &params_;
  ob::ParamSet& set = params();  // OMPL's (Planner::params_), not DirtParams
  switch (spec.type) {
    case ParamSpec::Type::kBool:
      set.declareParam<bool>(
          spec.name, [p, f = field.set](bool v) { f(*p, v ? 1.0 : 0.0); },
          [p, f = field.get] { return f(*p) != 0.0; });
      break;
    case ParamSpec::Type::kInt:
      set.declareParam<int>(
          spec.name, [p, f = field.set](int v) { f(*p, v); },
          [p, f = field.get] { return static_cast<int>(f(*p)); });
      break;
    case ParamSpec::Type::kDouble:
      set.declareParam<double>(
          spec.name, [p, f = field.set](double v) { f(*p, v); },
          [p, f = field.get] { return f(*p); });
      break;
  }
  set[spec.name].setRangeSuggestion(spec.range);
}

Dirt::Dirt(const oc::SpaceInformationPtr& si, const dynamics::Robot& robot,
           std::unique_ptr<Expander> expander, std::uint64_t seed, const DirtParams& params)
    : ob::Planner(si, "DIRT"),
      impl_(std::make_unique<Impl>()),
      siC_(si.get()),
      robot_(robot),
      expander_(std::move(expander)),
      seed_(seed),
      params_(params) {
  specs_.approximateSolutions = true;
  specs_.optimizingPaths = true;
  specs_.directed = true;
  for (const ParamField<DirtParams>* field : DirtFields().all()) DeclareToOmpl(*field);
  addPlannerProgressProperty("iterations INTEGER", [this] { return std::to_string(iterations_); });
  addPlannerProgressProperty("best cost REAL", [this] { return std::to_string(best_cost_s()); });
  addPlannerProgressProperty("tree size INTEGER", [this] { return std::to_string(tree_size()); });
  impl_->rng.seed(seed_);
}

Dirt::~Dirt() { clear(); }

std::size_t Dirt::tree_size() const { return impl_->storage.size(); }
double Dirt::best_cost_s() const { return impl_->best_cost; }

void Dirt::clear() {
  Planner::clear();
  Impl& m = *impl_;
  for (ob::State* s : m.pd_states) si_->freeState(s);
  for (oc::Control* c : m.pd_controls) siC_->freeControl(c);
  m.pd_states.clear();
  m.pd_controls.clear();
  m.storage.clear();
  m.grid.reset();
  m.root = m.best_goal = m.closest = m.sel = nullptr;
  m.best_cost = m.closest_dist = kInf;
  m.max_radius = 0.0;
  m.child_ext = false;
  m.rng.seed(seed_);
  iterations_ = 0;
  refine_attempts_ = refine_accepted_ = 0;
  refine_saved_s_ = refine_time_s_ = 0.0;
}

namespace {

// When refinement attempts are due (DirtParams::refine_every, refine_backoff). Without backoff an
// attempt is every refine_every-th iteration; with it, the gap doubles after each run of
// refine_backoff failed attempts and falls back to refine_every when the incumbent improves.
class RefineSchedule {
 public:
  RefineSchedule(int every, int backoff) : every_(std::max(0, every)), backoff_(backoff) {
    gap_ = static_cast<std::uint64_t>(every_);
  }
  bool Due(std::uint64_t iteration) const {
    if (every_ == 0) return false;
    if (backoff_ <= 0) return iteration % static_cast<std::uint64_t>(every_) == 0;
    return iteration >= next_;
  }
  void Attempted(std::uint64_t iteration, bool accepted) {
    if (accepted) {
      Improved(iteration);
      return;
    }
    if (backoff_ > 0 && ++fails_ >= backoff_) {
      fails_ = 0;
      gap_ = std::min(2 * gap_, static_cast<std::uint64_t>(kMaxRefineGapFactor) * every_);
    }
    next_ = iteration + gap_;
  }
  void Improved(std::uint64_t iteration) {
    fails_ = 0;
    gap_ = static_cast<std::uint64_t>(every_);
    next_ = iteration + gap_;
  }

 private:
  const int every_;
  const int backoff_;
  std::uint64_t gap_ = 0;
  std::uint64_t next_ = 0;
  int fails_ = 0;
};

// The tree operations of one DIRT instance; a thin view over Dirt::Impl.
class Tree {
 public:
  explicit Tree(Dirt::Impl* m) : m_(*m) {}

  Node* NewNode() {
    m_.storage.push_back(std::make_unique<Node>());
    Node* n = m_.storage.back().get();
    n->slot = m_.storage.size() - 1;
    return n;
  }

  void Activate(Node* n) {
    m_.grid->Add(n);
    n->active = true;
  }
  void Deactivate(Node* n) {
    if (!n->active) return;
    m_.grid->Remove(n);
    n->active = false;
  }

  // Removes a leaf from the tree and frees it.
  void Delete(Node* n) {
    Deactivate(n);
    if (n->parent != nullptr) EraseValue(&n->parent->children, n);
    if (m_.sel == n) {
      m_.sel = nullptr;
      m_.child_ext = false;
    }
    if (m_.closest == n) m_.closest = n->parent;
    const std::size_t slot = n->slot;
    if (slot + 1 != m_.storage.size()) {
      std::swap(m_.storage[slot], m_.storage.back());
      m_.storage[slot]->slot = slot;
    }
    m_.storage.pop_back();
  }

  // Deletes n and then its ancestors while they are inactive leaves off the best path.
  void DeleteInactiveLeafChain(Node* n) {
    while (n != nullptr && n != m_.root && !n->active && n->children.empty() && !n->on_best_path) {
      Node* parent = n->parent;
      Delete(n);
      n = parent;
    }
  }

  // Branch and bound: deletes every leaf (repeatedly) with f > best cost, except the best path.
  void BranchAndBound() {
    std::vector<Node*> order;
    std::vector<Node*> stack{m_.root};
    while (!stack.empty()) {
      Node* n = stack.back();
      stack.pop_back();
      order.push_back(n);
      for (Node* c : n->children) stack.push_back(c);
    }
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      Node* n = *it;
      if (n != m_.root && n->children.empty() && !n->on_best_path && n->f() > m_.best_cost) {
        Delete(n);
      }
    }
  }

  void MarkBestPath(Node* goal) {
    for (Node* n = m_.best_goal; n != nullptr; n = n->parent) n->on_best_path = false;
    for (Node* n = goal; n != nullptr; n = n->parent) n->on_best_path = true;
    m_.best_goal = goal;
    m_.best_cost = goal->g;
  }

  // DIR-based selection (the pseudocode's "if !child_ext" branch).
  Node* Select() {
    std::uniform_real_distribution<double> ux(m_.extent.x_min_m, m_.extent.x_max_m);
    std::uniform_real_distribution<double> uy(m_.extent.y_min_m, m_.extent.y_max_m);
    State xr;
    xr.x = ux(m_.rng);
    xr.y = uy(m_.rng);
    std::vector<Node*>& c = m_.nbrs;
    c.clear();
    Containing(xr, &c);
    if (c.empty()) {
      Node* nn = m_.grid->Nearest(xr.x, xr.y);
      if (nn == nullptr) return m_.root;
      Containing(nn->x, &c);
      if (c.empty()) return nn;
    }
    std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
    return c[pick(m_.rng)];
  }

 private:
  // Active nodes whose region contains p.
  void Containing(const State& p, std::vector<Node*>* out) {
    std::vector<Node*>& near = m_.near;
    near.clear();
    m_.grid->Within(p.x, p.y, m_.max_radius, &near);
    for (Node* n : near) {
      if (DistanceE(p, n->x) <= n->r) out->push_back(n);
    }
  }

  Dirt::Impl& m_;
};

// One solve() call's steps of a DIRT iteration on the tree in *m: expand the selected node into
// its pending edges, grow the first acceptable one into a child, record what the child reached.
class Search {
 public:
  Search(Dirt::Impl* m, Tree* tree, const dynamics::Robot& robot, const DirtParams& params,
         Expander* expander, const Dirt::EdgeValidFn& edge_valid)
      : m_(*m),
        tree_(*tree),
        robot_(robot),
        params_(params),
        expander_(*expander),
        edge_valid_(edge_valid),
        random_(robot),
        step_s_(robot.step_s()),
        max_steps_(robot.timing().max_steps) {}

  // The node this iteration extends: the child just made (when it was promising), else the
  // tree's selection.
  Node* Select() {
    Node* n = m_.child_ext && m_.sel != nullptr ? m_.sel : tree_.Select();
    m_.child_ext = false;
    return n;
  }

  // Fills n->pending with the next batch of edges (the blossom on the first expansion), each
  // propagated to its end; back() is tried first: exploitative edges, then the rest by lowest
  // h(end). REQUIRES: n->pending is empty.
  void Expand(Node* n) {
    m_.edges.clear();
    int random_edges = 0;
    const double share = m_.best_goal != nullptr && params_.refine_random_fraction >= 0.0
                             ? params_.refine_random_fraction
                             : params_.random_fraction;
    if (share > 0.0) {
      std::bernoulli_distribution coin(share);
      for (int i = 0; i < n->bn; ++i) random_edges += coin(m_.rng) ? 1 : 0;
    }
    if (random_edges < n->bn) {
      expander_.Expand(n->x, n->bn - random_edges, !n->blossom_done, m_.rng, &m_.edges);
    }
    for (int i = 0; i < random_edges; ++i) m_.edges.push_back(random_.Sample(m_.rng));
    if (params_.add_random_control) m_.edges.push_back(random_.Sample(m_.rng));
    n->blossom_done = true;
    n->bn = 1;
    for (Edge e : m_.edges) {
      e.control = robot_.ClampControl(e.control);
      e.steps = std::clamp(e.steps, 1, max_steps_);
      const State end = robot_.Propagate(n->x, e.control, e.steps);
      n->pending.push_back({e, end, m_.goal->HeuristicS(end)});
    }
    std::stable_sort(n->pending.begin(), n->pending.end(),
                     [](const Candidate& a, const Candidate& b) {
                       if (a.edge.exploit != b.edge.exploit) return b.edge.exploit;
                       return a.h > b.h;
                     });
  }

  // Tries n's pending edges, best first, and adds the first one that survives branch and bound,
  // pruning and the validity check as an active child (shrinking its neighbours' regions).
  // nullptr when none does; the tried edges are used up either way.
  Node* Grow(Node* n) {
    bool invalid = false;
    Node* v = GrowPending(n, &invalid);
    if (v != nullptr || !invalid) return v;
    if (params_.world_moves && params_.retire_after_failures > 0 &&
        ++n->failed_grows >= params_.retire_after_failures && n != m_.root && !n->on_best_path) {
      tree_.Deactivate(n);  // kept in the tree: it may still be the closest to the goal
    }
    return nullptr;
  }

  // Grows the warm start's edges from the root (Dirt::SetWarmStart), recording each child; true
  // when one of them became the best exact solution.
  bool SeedChain(const std::vector<Edge>& edges) {
    const bool improved = GrowChain(m_.root, edges.begin(), edges.end(), &m_.sel);
    m_.child_ext = true;
    return improved;
  }

  // One refinement attempt on the incumbent (REQUIRES: one exists); true when it was improved.
  bool Refine(Refiner* refiner) {
    std::vector<Node*> path;  // root first
    for (Node* v = m_.best_goal; v != nullptr; v = v->parent) path.push_back(v);
    std::reverse(path.begin(), path.end());
    std::vector<Edge> edges;
    for (std::size_t k = 1; k < path.size(); ++k) edges.push_back(path[k]->edge);
    if (!refiner->Attempt(m_.root->x, m_.goal->spec(), edge_valid_, m_.rng, &edges)) return false;
    std::size_t shared = 0;  // edges the new path shares with the old one
    while (shared < edges.size() && shared + 1 < path.size() &&
           SameEdge(path[shared + 1]->edge, edges[shared])) {
      ++shared;
    }
    Node* end = nullptr;
    return GrowChain(path[shared], edges.begin() + static_cast<std::ptrdiff_t>(shared), edges.end(),
                     &end);
  }

 private:
  static bool SameEdge(const Edge& a, const Edge& b) {
    return a.steps == b.steps && a.control.left == b.control.left &&
           a.control.right == b.control.right;
  }

  // Grows the edges [first, last) as a chain of active children from n, recording each; stops at
  // the first invalid one, its last node into *end. True when one became the best exact solution.
  template <typename It>
  bool GrowChain(Node* n, It first, It last, Node** end) {
    bool improved = false;
    for (It it = first; it != last; ++it) {
      const Edge& e = *it;
      robot_.Propagate(n->x, e.control, e.steps, &m_.traj);
      if (!edge_valid_(m_.traj, n->total_steps)) break;
      const Candidate c{e, m_.traj.back(), m_.goal->HeuristicS(m_.traj.back())};
      const long total_steps = n->total_steps + c.edge.steps;
      double r = DistanceE(c.end, n->x);
      m_.nbrs.clear();
      m_.grid->Within(c.end.x, c.end.y, std::max(r, m_.max_radius), &m_.nbrs);
      Node* v = AddChild(n, c, total_steps, static_cast<double>(total_steps) * step_s_, r);
      tree_.Activate(v);
      improved = Record(v) || improved;
      n = v;
    }
    *end = n;
    return improved;
  }

 public:
  // Updates the closest node and, when v reaches the goal cheaper than the best so far, the best
  // path (with branch and bound). True when v is the new best exact solution.
  bool Record(Node* v) {
    double dist = 0.0;
    const bool at_goal = GoalSatisfied(m_.goal->spec(), v->x, &dist);
    if (dist < m_.closest_dist) {
      m_.closest_dist = dist;
      m_.closest = v;
    }
    if (!at_goal || !(v->g < m_.best_cost)) return false;
    tree_.MarkBestPath(v);
    tree_.BranchAndBound();
    return true;
  }

 private:
  // Grow's loop; *invalid is set when an edge reached the validity check and failed it.
  Node* GrowPending(Node* n, bool* invalid) {
    while (!n->pending.empty()) {
      const Candidate c = n->pending.back();
      n->pending.pop_back();
      const long total_steps = n->total_steps + c.edge.steps;
      const double g = static_cast<double>(total_steps) * step_s_;
      const double f = g + c.h;
      if (m_.best_goal != nullptr && f > m_.best_cost) continue;  // branch and bound on h(end)
      double r = DistanceE(c.end, n->x);
      m_.nbrs.clear();
      m_.grid->Within(c.end.x, c.end.y, std::max(r, m_.max_radius), &m_.nbrs);
      for (Node* o : m_.nbrs) {
        if (f > o->f()) r = std::min(r, DistanceE(c.end, o->x));
      }
      if (params_.use_pruning && Dominated(c.end, f, r)) continue;
      robot_.Propagate(n->x, c.edge.control, c.edge.steps, &m_.traj);
      if (!edge_valid_(m_.traj, n->total_steps)) {
        *invalid = true;
        continue;
      }
      n->failed_grows = 0;
      Node* v = AddChild(n, c, total_steps, g, r);
      if (v->h < n->h || c.edge.exploit) {
        m_.child_ext = true;
        m_.sel = v;
      }
      tree_.Activate(v);
      return v;
    }
    return nullptr;
  }

  // Some neighbour with a lower f already covers a region of radius r around `end`.
  bool Dominated(const State& end, double f, double r) const {
    return std::any_of(m_.nbrs.begin(), m_.nbrs.end(),
                       [&](Node* o) { return f > o->f() && r + DistanceE(o->x, end) < o->r; });
  }

  // The child of n at the end of m_.traj, with region radius r; neighbours it beats get smaller
  // regions, and (with pruning) those then covered by it are deactivated and deleted.
  Node* AddChild(Node* n, const Candidate& c, long total_steps, double g, double r) {
    Node* v = tree_.NewNode();
    v->x = m_.traj.back();
    v->parent = n;
    v->edge = c.edge;
    v->total_steps = total_steps;
    v->g = g;
    v->h = c.h;
    v->r = r;
    v->bn = params_.blossom;
    n->children.push_back(v);
    m_.max_radius = std::max(m_.max_radius, r);
    for (Node* o : m_.nbrs) {
      if (v->f() < o->f()) {
        const double d = DistanceE(o->x, v->x);
        o->r = std::min(o->r, d);
        if (params_.use_pruning && o->r + d < r && !o->on_best_path && o != m_.root) {
          tree_.Deactivate(o);
          tree_.DeleteInactiveLeafChain(o);
        }
      }
    }
    return v;
  }

  Dirt::Impl& m_;
  Tree& tree_;
  const dynamics::Robot& robot_;
  const DirtParams& params_;
  Expander& expander_;
  const Dirt::EdgeValidFn& edge_valid_;
  RandomExpander random_;
  const double step_s_;
  const int max_steps_;
};

// The root node at `start` (a fresh tree).
void StartTree(const dynamics::Robot& robot, const ob::StateSpacePtr& space, const State& start,
               int blossom, Dirt::Impl* m, Tree* tree) {
  m->extent = ExtentOf(robot, space);
  m->grid = std::make_unique<Grid>(m->extent);
  Node* root = tree->NewNode();
  root->x = start;
  root->h = m->goal->HeuristicS(root->x);
  root->bn = blossom;
  tree->Activate(root);
  m->root = m->closest = m->sel = root;
  m->closest_dist = std::hypot(root->x.x - m->goal->spec().x_m, root->x.y - m->goal->spec().y_m);
  m->child_ext = true;
}

}  // namespace

ob::PlannerStatus Dirt::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  Impl& m = *impl_;
  m.goal = dynamic_cast<const SpecGoal*>(pdef_->getGoal().get());
  if (m.goal == nullptr) {
    OMPL_ERROR("%s: the goal must be a lcplan::plan::SpecGoal", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  const bool start_as_given = static_cast<bool>(edge_valid_);
  const EdgeValidFn edge_valid = start_as_given ? edge_valid_ : DefaultEdgeValidator();
  Tree tree(&m);
  const oc::SpaceInformationPtr siC_ptr = std::static_pointer_cast<oc::SpaceInformation>(si_);
  if (m.root == nullptr) {
    const ob::State* start = !start_as_given                   ? pis_.nextStart()
                             : pdef_->getStartStateCount() > 0 ? pdef_->getStartState(0)
                                                               : nullptr;
    if (start == nullptr) {
      OMPL_ERROR("%s: no valid start state", getName().c_str());
      return ob::PlannerStatus::INVALID_START;
    }
    StartTree(robot_, si_->getStateSpace(), dynamics::FromOmpl(robot_, start), params_.blossom, &m,
              &tree);
  }
  Search search(&m, &tree, robot_, params_, expander_.get(), edge_valid);
  hit_node_cap_ = false;
  if (!warm_start_.empty() && m.root->children.empty() && search.SeedChain(warm_start_) &&
      on_improvement_) {
    on_improvement_(*BuildPath(siC_ptr, robot_, m.best_goal), m.best_cost, iterations_);
  }
  RefineSchedule schedule(params_.refine_every, params_.refine_backoff);
  // One refinement attempt (DirtParams::refine_every) with its statistics and report.
  const auto refine_once = [&] {
    ++refine_attempts_;
    const double before_s = m.best_cost;
    const auto t0 = std::chrono::steady_clock::now();
    const bool improved = search.Refine(refiner_.get());
    refine_time_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    schedule.Attempted(iterations_, improved);
    if (!improved) return;
    ++refine_accepted_;
    refine_saved_s_ += before_s - m.best_cost;
    if (on_improvement_) {
      on_improvement_(*BuildPath(siC_ptr, robot_, m.best_goal), m.best_cost, iterations_);
    }
  };
  while (!ptc) {
    if (params_.stop_at_first_solution && m.best_goal != nullptr) break;
    // An iteration adds at most one node: checked here, the tree never holds more than the cap.
    if (params_.max_tree_nodes != 0 && m.storage.size() >= params_.max_tree_nodes) {
      hit_node_cap_ = true;
      break;
    }
    ++iterations_;
    if (refiner_ != nullptr && m.best_goal != nullptr && schedule.Due(iterations_)) {
      refine_once();
      continue;
    }
    Node* n = search.Select();
    if (n->pending.empty()) search.Expand(n);
    Node* v = search.Grow(n);
    if (v != nullptr && search.Record(v)) {
      schedule.Improved(iterations_);
      if (on_improvement_) {
        on_improvement_(*BuildPath(siC_ptr, robot_, m.best_goal), m.best_cost, iterations_);
      }
    }
  }
  return AddSolution(siC_ptr);
}

Dirt::EdgeValidFn Dirt::DefaultEdgeValidator() const {
  return [this, scratch = std::shared_ptr<ob::State>(si_->allocState(), [si = si_](ob::State* s) {
                  si->freeState(s);
                })](const std::vector<State>& states, long /*start_steps*/) {
    for (std::size_t i = 1; i < states.size(); ++i) {
      dynamics::ToOmpl(robot_, states[i], scratch.get());
      if (!si_->isValid(scratch.get())) return false;
    }
    return true;
  };
}

ob::PlannerStatus Dirt::AddSolution(const oc::SpaceInformationPtr& siC) {
  const Impl& m = *impl_;
  if (m.best_goal != nullptr) {
    pdef_->addSolutionPath(BuildPath(siC, robot_, m.best_goal), false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (m.closest != nullptr && m.closest != m.root) {
    pdef_->addSolutionPath(BuildPath(siC, robot_, m.closest), true, m.closest_dist, getName());
    return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  }
  return ob::PlannerStatus::TIMEOUT;
}

void Dirt::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  const Impl& m = *impl_;
  for (ob::State* s : m.pd_states) si_->freeState(s);
  for (oc::Control* c : m.pd_controls) siC_->freeControl(c);
  m.pd_states.clear();
  m.pd_controls.clear();
  std::vector<ob::State*> state_of(m.storage.size());
  for (std::size_t i = 0; i < m.storage.size(); ++i) {
    state_of[i] = si_->allocState();
    dynamics::ToOmpl(robot_, m.storage[i]->x, state_of[i]);
    m.pd_states.push_back(state_of[i]);
  }
  for (std::size_t i = 0; i < m.storage.size(); ++i) {
    const Node* n = m.storage[i].get();
    if (n->parent == nullptr) {
      data.addStartVertex(ob::PlannerDataVertex(state_of[i]));
      continue;
    }
    oc::Control* u = siC_->allocControl();
    dynamics::ToOmpl(n->edge.control, u);
    m.pd_controls.push_back(u);
    data.addEdge(ob::PlannerDataVertex(state_of[n->parent->slot]),
                 ob::PlannerDataVertex(state_of[i]),
                 oc::PlannerDataEdgeControl(u, n->edge.steps * robot_.step_s()));
  }
  if (m.best_goal != nullptr) data.tagState(state_of[m.best_goal->slot], 1);
}

bool Dirt::CheckInvariants() const {
  const Impl& m = *impl_;
  std::size_t active = 0;
  for (const auto& p : m.storage) {
    const Node* n = p.get();
    if (n->active) ++active;
    if (std::abs(n->h - m.goal->HeuristicS(n->x)) > 1e-12) return false;
    if (n->parent == nullptr) {
      if (n != m.root) return false;
      continue;
    }
    if (n->total_steps != n->parent->total_steps + n->edge.steps) return false;
    if (n->g != static_cast<double>(n->total_steps) * robot_.step_s()) return false;
    const auto& siblings = n->parent->children;
    if (std::find(siblings.begin(), siblings.end(), n) == siblings.end()) return false;
  }
  if (active != m.grid->size()) return false;
  if (m.best_goal != nullptr) {
    const Node* n = m.best_goal;
    while (n->parent != nullptr) {
      if (!n->on_best_path) return false;
      n = n->parent;
    }
    if (n != m.root || std::abs(m.best_goal->g - m.best_cost) > 1e-12) return false;
    if (!GoalSatisfied(m.goal->spec(), m.best_goal->x)) return false;
  }
  return true;
}

std::vector<std::pair<double, double>> Dirt::BestPathCosts() const {
  std::vector<std::pair<double, double>> out;
  for (const Node* n = impl_->best_goal; n != nullptr; n = n->parent) out.push_back({n->g, n->h});
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace lcplan::plan
