#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "commands.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/learn/controller.h"
#include "lcplan/train/eval.h"
#include "plot.h"

namespace lcplan::train {
namespace {

constexpr double kPi = std::numbers::pi;

// 500 target (blue) vs reached (red) end states joined by lines, in the start's body frame:
// position, heading (on rings), and for second order wheel speeds. Like the paper's figure.
absl::Status DrawPairs(const std::string& path, const learn::Controller& c,
                       const std::vector<train::EvalPair>& pairs) {
  const bool second = c.system() == dynamics::System::kSecondOrder;
  const int panels = second ? 3 : 2;
  image::Canvas canvas(40 + panels * 420, 480);
  const double reach = c.reach_m() * 1.05;
  const auto body = [](const dynamics::State& from, const dynamics::State& s, double* x,
                       double* y) {
    const double dx = s.x - from.x, dy = s.y - from.y;
    *x = std::cos(from.theta) * dx + std::sin(from.theta) * dy;
    *y = -std::sin(from.theta) * dx + std::cos(from.theta) * dy;
  };
  const image::Rgb line = image::colors::kLightGray;
  Axes e(&canvas, 60, 50, 360, 360, -reach, reach, -reach, reach);
  Axes r(&canvas, 60 + 420, 50, 360, 360, -1.1, 1.1, -1.1, 1.1);
  for (const train::EvalPair& p : pairs) {
    double tx, ty, rx, ry;
    body(p.start, p.target, &tx, &ty);
    body(p.start, p.reached, &rx, &ry);
    e.Segment(tx, ty, rx, ry, line);
    const double rad = 0.5 + 0.5 * std::min(1.0, std::hypot(tx, ty) / reach);
    const double ta = dynamics::WrapAngle(p.target.theta - p.start.theta);
    const double ra = dynamics::WrapAngle(p.reached.theta - p.start.theta);
    r.Segment(rad * std::cos(ta), rad * std::sin(ta), rad * std::cos(ra), rad * std::sin(ra), line);
  }
  for (const train::EvalPair& p : pairs) {
    double tx, ty, rx, ry;
    body(p.start, p.target, &tx, &ty);
    body(p.start, p.reached, &rx, &ry);
    e.Point(tx, ty, image::colors::kBlue);
    e.Point(rx, ry, image::colors::kRed);
    const double rad = 0.5 + 0.5 * std::min(1.0, std::hypot(tx, ty) / reach);
    const double ta = dynamics::WrapAngle(p.target.theta - p.start.theta);
    const double ra = dynamics::WrapAngle(p.reached.theta - p.start.theta);
    r.Point(rad * std::cos(ta), rad * std::sin(ta), image::colors::kBlue);
    r.Point(rad * std::cos(ra), rad * std::sin(ra), image::colors::kRed);
  }
  e.Frame("position (body frame)", "dx m", "dy m");
  r.Frame("heading change", "cos", "sin");
  if (second) {
    const double v = c.robot().wheel_speed_max_mps() * 1.05;
    Axes vel(&canvas, 60 + 840, 50, 360, 360, -v, v, -v, v);
    for (const train::EvalPair& p : pairs) {
      vel.Segment(p.target.v_left, p.target.v_right, p.reached.v_left, p.reached.v_right, line);
    }
    for (const train::EvalPair& p : pairs) {
      vel.Point(p.target.v_left, p.target.v_right, image::colors::kBlue);
      vel.Point(p.reached.v_left, p.reached.v_right, image::colors::kRed);
    }
    vel.Frame("wheel speeds", "v_left m/s", "v_right m/s");
  }
  Legend(&canvas, 60, 458,
         {{image::colors::kBlue, "target (actual)"},
          {image::colors::kRed, "reached with the predicted control"}});
  return canvas.Write(path);
}

absl::Status DrawHistogram(const std::string& path, const std::string& title,
                           const std::string& x_label, const std::string& y_label,
                           const std::vector<double>& counts, int bins, double lo, double hi) {
  image::Canvas canvas(480, 480);
  Axes a(&canvas, 70, 50, 380, 380, lo, hi, lo, hi);
  a.HeatMap(counts, bins, bins, image::colors::kPurple);
  a.Frame(title, x_label, y_label);
  return canvas.Write(path);
}

// 2-D histogram of the dataset's controls (it should favour bang-bang: mass at the corners).
std::vector<double> ControlHistogram(const v1::ControlDataset& d, int bins, double m) {
  std::vector<double> counts(static_cast<size_t>(bins) * bins, 0.0);
  const auto bin = [&](double u) {
    return std::clamp(static_cast<int>(std::floor((u + m) / (2 * m) * bins)), 0, bins - 1);
  };
  for (int i = 0; i < d.steps_size(); ++i) {
    counts[static_cast<size_t>(bin(d.control_left(i))) * bins + bin(d.control_right(i))] += 1;
  }
  return counts;
}

// The reach metrics against the targets of `a` on stderr: one line per metric, the other reach
// metrics, and a WARNING line naming each target missed. True when every given target is met.
bool CheckTargets(const EvalArgs& a, const learn::Controller& c, const train::EvalResult& r) {
  std::vector<std::string> missed;
  const auto Line = [](const char* what, const std::string& value, const std::string& target,
                       bool ok, const std::string& note) {
    std::fprintf(stderr, "  %-22s %-9s  target %-11s %s%s\n", what, value.c_str(), target.c_str(),
                 ok ? "ok" : "MISSED", note.c_str());
  };
  std::fprintf(stderr,
               "eval %s against its targets (%d random reachable targets, each aimed at with the "
               "predicted control):\n",
               a.model.c_str(), a.options.targets);
  if (a.max_median_position_error_m) {
    const bool ok = r.median_position_error_m <= *a.max_median_position_error_m;
    Line("median position error", absl::StrFormat("%.3f m", r.median_position_error_m),
         absl::StrFormat("<= %.3f m", *a.max_median_position_error_m), ok, "");
    if (!ok) {
      missed.push_back(absl::StrFormat("median position error %.3f m > %.3f m",
                                       r.median_position_error_m, *a.max_median_position_error_m));
    }
  }
  if (a.min_within_epsilon_share) {
    const bool ok = r.within_epsilon_share >= *a.min_within_epsilon_share;
    const v1::DatagenInfo& d = c.datagen();
    std::string eps =
        absl::StrFormat("eps_E %.3g m, eps_R %.3g rad", d.epsilon_e_m(), d.epsilon_r_rad());
    if (c.system() == dynamics::System::kSecondOrder) {
      eps += absl::StrFormat(", eps_V %.3g m/s", d.epsilon_v_mps());
    }
    Line("within epsilon", absl::StrFormat("%.1f %%", 100.0 * r.within_epsilon_share),
         absl::StrFormat(">= %.1f %%", 100.0 * *a.min_within_epsilon_share), ok, "  (" + eps + ")");
    if (!ok) {
      missed.push_back(absl::StrFormat("%.1f %% within epsilon < %.1f %%",
                                       100.0 * r.within_epsilon_share,
                                       100.0 * *a.min_within_epsilon_share));
    }
  }
  std::string rest =
      absl::StrFormat("  other: p90 position error %.3f m, median heading error %.3f rad",
                      r.p90_position_error_m, r.median_heading_error_rad);
  if (c.system() == dynamics::System::kSecondOrder) {
    rest += absl::StrFormat(", median wheel-speed error %.3f m/s", r.median_velocity_error_mps);
  }
  if (r.has_validation) rest += absl::StrFormat(", validation combined MSE %.2g", r.combined_mse);
  std::fprintf(stderr, "%s\n", rest.c_str());
  if (!missed.empty()) {
    std::fprintf(stderr,
                 "WARNING: %s falls short of its targets: %s. Its edges will miss the waypoints "
                 "the planner aims at more often than the shipped model's.\n",
                 a.model.c_str(), absl::StrJoin(missed, "; ").c_str());
  }
  return missed.empty();
}

}  // namespace

void AddEvalCommand(CLI::App& app, EvalArgs& a) {
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate a model: validation MSEs, reach errors");
  cmd->add_option("--model", a.model, "model file (*.lcm)")->required();
  cmd->add_option("--data", a.data, "the dataset it was trained on (for the validation MSEs)");
  cmd->add_option("--targets", a.options.targets, "random reachable targets");
  cmd->add_option("--seed", a.options.seed, "seed of the random targets");
  cmd->add_option("--png-dir", a.png_dir, "write the pictures into this directory");
  cmd->add_option("--max-median-position-error-m", a.max_median_position_error_m,
                  "target: print a summary on stderr, and a WARNING if the median position error "
                  "is above this (m)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-within-epsilon-share", a.min_within_epsilon_share,
                  "target: print a summary on stderr, and a WARNING if the share of targets "
                  "reached within the datagen epsilon is below this (0..1)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--json", a.json, "print one JSON line of results");
}

int RunEval(EvalArgs& a) {
  absl::StatusOr<std::shared_ptr<const learn::Controller>> c = learn::Controller::Load(a.model);
  if (!c.ok()) {
    return Fail("eval", c.status());
  }
  v1::ControlDataset data;
  const bool have_data = !a.data.empty();
  if (have_data) {
    if (absl::Status s = artifact::ReadArtifact(a.data, &data); !s.ok()) {
      return Fail("eval", s);
    }
  }
  absl::StatusOr<train::EvalResult> r =
      train::EvaluateController(**c, have_data ? &data : nullptr, a.options);
  if (!r.ok()) {
    return Fail("eval", r.status());
  }
  std::vector<std::string> pictures;
  if (!a.png_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.png_dir, ec);
    // Joined as paths: "eval/" or "eval//" give eval/NAME, never eval//NAME.
    const std::string stem = (std::filesystem::path(a.png_dir).lexically_normal() /
                              std::filesystem::path(a.model).stem())
                                 .string();
    std::vector<absl::Status> status;
    pictures.push_back(stem + ".pred_vs_actual.png");
    status.push_back(DrawPairs(pictures.back(), **c, r->pairs));
    const double m = (*c)->robot().control_max();
    if (have_data) {
      pictures.push_back(stem + ".controls.png");
      status.push_back(DrawHistogram(pictures.back(), "dataset controls", "left", "right",
                                     ControlHistogram(data, 20, m), 20, -m, m));
    }
    const v1::VelocityHistogram& h = (*c)->model().velocity_histogram();
    if ((*c)->system() == dynamics::System::kSecondOrder && h.bins() > 0) {
      pictures.push_back(stem + ".goal_velocity.png");
      status.push_back(DrawHistogram(pictures.back(), "goal wheel speeds", "v_left m/s",
                                     "v_right m/s",
                                     std::vector<double>(h.counts().begin(), h.counts().end()),
                                     static_cast<int>(h.bins()), h.v_min_mps(), h.v_max_mps()));
    }
    for (const absl::Status& s : status) {
      if (!s.ok()) {
        return Fail("eval", s);
      }
    }
  }
  const bool check = a.max_median_position_error_m || a.min_within_epsilon_share;
  const bool met = check && CheckTargets(a, **c, *r);
  if (a.json) {
    Json j;
    j["model"] = a.model;
    j["system"] = std::string(dynamics::SystemName((*c)->system()));
    j["parameters"] = r->parameters;
    if (r->has_validation) {
      j["validation_examples"] = r->validation_examples;
      j["control_duration_mse"] = r->control_duration_mse;
      j["state_mse"] = r->state_mse;
      j["combined_mse"] = r->combined_mse;
    }
    j["targets"] = a.options.targets;
    j["median_position_error_m"] = r->median_position_error_m;
    j["p90_position_error_m"] = r->p90_position_error_m;
    j["median_heading_error_rad"] = r->median_heading_error_rad;
    j["p90_heading_error_rad"] = r->p90_heading_error_rad;
    j["median_velocity_error_mps"] = r->median_velocity_error_mps;
    j["within_epsilon_share"] = r->within_epsilon_share;
    j["pictures"] = pictures;
    if (check) {
      Json t;
      if (a.max_median_position_error_m) {
        t["max_median_position_error_m"] = *a.max_median_position_error_m;
      }
      if (a.min_within_epsilon_share) t["min_within_epsilon_share"] = *a.min_within_epsilon_share;
      t["met"] = met;
      j["target_check"] = t;
    }
    PrintJsonLine(j);
  } else {
    absl::PrintF("eval %s: %d parameters", a.model, r->parameters);
    if (r->has_validation) {
      absl::PrintF(", validation cd %.4g state %.4g combined %.4g", r->control_duration_mse,
                   r->state_mse, r->combined_mse);
    }
    absl::PrintF(", position error median %.3f m p90 %.3f m, heading median %.3f rad\n",
                 r->median_position_error_m, r->p90_position_error_m, r->median_heading_error_rad);
  }
  return 0;
}

}  // namespace lcplan::train
