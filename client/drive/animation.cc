#include "client/drive/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "client/scene.h"

namespace lcplan::client::drive {
namespace {

constexpr double kMapWidthPx = 820.0;
constexpr double kHeaderPx = 98.0;  // title, result, the clock's line, the legend
constexpr double kFrameS = 0.1;     // animation values every this many seconds
constexpr const char* kPlanColor = "#2860dc";
constexpr const char* kSwitchColor = "#e07000";
constexpr const char* kObstacleColor = "#d42a2a";
constexpr const char* kRobotColor = "#0096be";

std::string F(double v, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The picture's frame: what is animated over [0, end_s], or frozen at still_at_s.
struct Frame {
  double end_s;
  std::optional<double> still_at_s;
  bool Animated() const { return !still_at_s.has_value(); }
  int Frames() const { return std::max(1, static_cast<int>(std::ceil(end_s / kFrameS))); }
  std::string Dur() const { return F(Frames() * kFrameS, 1) + "s"; }
  double Key(double t_s) const { return std::clamp(t_s / (Frames() * kFrameS), 0.0, 1.0); }
};

// An opacity animation that shows an element during [from_s, to_s) only ("" when always shown),
// or, frozen, whether it is shown.
std::string Window(const Frame& f, double from_s, double to_s) {
  const double a = f.Key(from_s), b = f.Key(to_s);
  if (a <= 0.0 && b >= 1.0) return "";
  std::string values, times;
  if (a > 0.0) {
    values = "0;1";
    times = "0;" + F(a, 5);
  } else {
    values = "1";
    times = "0";
  }
  if (b < 1.0) {
    values += ";0";
    times += ";" + F(b, 5);
  }
  return "<animate attributeName=\"opacity\" calcMode=\"discrete\" values=\"" + values +
         "\" keyTimes=\"" + times + "\" dur=\"" + f.Dur() + "\" repeatCount=\"indefinite\"/>";
}

bool ShownAt(double t_s, double from_s, double to_s) { return t_s >= from_s && t_s < to_s; }

// An element shown during [from_s, to_s): animated, or frozen (omitted when not shown).
void Windowed(const Frame& f, double from_s, double to_s, const std::string& open,
              const std::string& body, const std::string& close, std::ostringstream* out) {
  if (!f.Animated() && !ShownAt(*f.still_at_s, from_s, to_s)) return;
  *out << open << (f.Animated() ? Window(f, from_s, to_s) : "") << body << close << "\n";
}

// The blocked cells in view (a cell more on each side), as one path of row runs.
template <typename V>
void MapPath(const check::Grid& g, const V& v, std::ostringstream* out) {
  const int c0 = std::max(0, static_cast<int>((v.x0 - g.origin_x_m) / g.resolution_m) - 1);
  const int c1 = std::min(g.width, static_cast<int>((v.x1 - g.origin_x_m) / g.resolution_m) + 2);
  const int r0 = std::max(0, static_cast<int>((v.y0 - g.origin_y_m) / g.resolution_m) - 1);
  const int r1 = std::min(g.height, static_cast<int>((v.y1 - g.origin_y_m) / g.resolution_m) + 2);
  *out << "<path fill=\"#3c3c3c\" d=\"";
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1;) {
      if (!g.blocked[static_cast<size_t>(r) * g.width + c]) {
        ++c;
        continue;
      }
      int e = c;
      while (e < c1 && g.blocked[static_cast<size_t>(r) * g.width + e]) ++e;
      const double x = g.origin_x_m + c * g.resolution_m, y = g.origin_y_m + r * g.resolution_m;
      *out << "M" << F(x) << " " << F(y) << "h" << F((e - c) * g.resolution_m) << "v"
           << F(g.resolution_m) << "h" << F(-(e - c) * g.resolution_m) << "z";
      c = e;
    }
  }
  *out << "\"/>\n";
}

std::string ShapeSvg(const v1::Obstacle& o, const char* extra) {
  std::ostringstream s;
  if (o.has_disc()) {
    s << "<circle cx=\"" << F(o.disc().x_m()) << "\" cy=\"" << F(o.disc().y_m()) << "\" r=\""
      << F(o.disc().radius_m()) << "\" " << extra << "/>";
  } else {
    s << "<polygon points=\"";
    for (const v1::Point2& v : o.polygon().vertices()) s << F(v.x_m()) << "," << F(v.y_m()) << " ";
    s << "\" " << extra << "/>";
  }
  return s.str();
}

// The shape's reference point (disc centre, vertex mean).
void Reference(const v1::Obstacle& o, double* x, double* y) {
  if (o.has_disc()) {
    *x = o.disc().x_m();
    *y = o.disc().y_m();
    return;
  }
  *x = *y = 0.0;
  for (const v1::Point2& v : o.polygon().vertices()) {
    *x += v.x_m() / o.polygon().vertices_size();
    *y += v.y_m() / o.polygon().vertices_size();
  }
}

void Obstacles(const Scenario& sc, const Frame& f, std::ostringstream* out) {
  for (const WorldObstacle& w : sc.obstacles) {
    double rx, ry;
    Reference(w.obstacle, &rx, &ry);
    if (IsMoving(w.obstacle)) {
      *out << "<polyline fill=\"none\" stroke=\"" << kObstacleColor
           << "\" stroke-opacity=\"0.25\" stroke-width=\"0.08\" points=\"";
      for (int k = 0; k <= f.Frames(); k += 5) {
        const Offset o = ObstacleOffsetAt(w.obstacle, k * kFrameS);
        *out << F(rx + o.dx_m) << "," << F(ry + o.dy_m) << " ";
      }
      *out << "\"/>\n";
    }
    std::string transform;
    if (!f.Animated()) {
      const Offset o = ObstacleOffsetAt(w.obstacle, *f.still_at_s);
      transform = " transform=\"translate(" + F(o.dx_m, 3) + "," + F(o.dy_m, 3) + ")\"";
    }
    std::ostringstream body;
    if (f.Animated() && IsMoving(w.obstacle)) {
      body << "<animateTransform attributeName=\"transform\" type=\"translate\" dur=\"" << f.Dur()
           << "\" repeatCount=\"indefinite\" values=\"";
      for (int k = 0; k <= f.Frames(); ++k) {
        const Offset o = ObstacleOffsetAt(w.obstacle, k * kFrameS);
        body << (k ? ";" : "") << F(o.dx_m, 3) << "," << F(o.dy_m, 3);
      }
      body << "\"/>";
    }
    const std::string style = std::string("fill=\"") + kObstacleColor +
                              "\" fill-opacity=\"0.8\" stroke=\"#700\" stroke-width=\"0.05\"";
    body << ShapeSvg(w.obstacle, style.c_str());
    Windowed(
        f, w.appears_at_s, 1e18,
        "<g class=\"obstacle\" id=\"obstacle-" + Escape(w.obstacle.id()) + "\"" + transform + ">",
        body.str(), "</g>", out);
  }
}

void Plans(const DriveLog& log, const Frame& f, std::ostringstream* out) {
  for (size_t j = 0; j < log.replans.size(); ++j) {
    const ReplanRecord& r = log.replans[j];
    if (r.plan.size() < 2) continue;
    const double to = j + 1 < log.replans.size() ? log.replans[j + 1].time_s : 1e18;
    std::ostringstream body;
    body << "<polyline fill=\"none\" stroke=\"" << (r.switched ? kSwitchColor : kPlanColor)
         << "\" stroke-width=\"0.18\" stroke-linejoin=\"round\" points=\"";
    for (size_t i = 0; i < r.plan.size(); i += 2) {
      body << F(r.plan[i].x_m) << "," << F(r.plan[i].y_m) << " ";
    }
    body << F(r.plan.back().x_m) << "," << F(r.plan.back().y_m) << "\"/>";
    Windowed(f, r.time_s, to, "<g class=\"plan\">", body.str(), "</g>", out);
  }
}

void RobotTrack(const DriveLog& log, const Frame& f, double radius_m, std::ostringstream* out) {
  auto at = [&log](double t_s) {
    const size_t i = std::min(log.states.size() - 1,
                              static_cast<size_t>(std::max(0.0, std::round(t_s / kFrameS))));
    return log.states[i];
  };
  *out << "<polyline fill=\"none\" stroke=\"" << kRobotColor
       << "\" stroke-opacity=\"0.35\" stroke-width=\"0.1\" points=\"";
  for (const RobotState& s : log.states) *out << F(s.x_m) << "," << F(s.y_m) << " ";
  *out << "\"/>\n";
  std::string transform;
  if (f.Animated()) {
    *out << "<g id=\"robot\"><animateTransform attributeName=\"transform\" type=\"translate\" "
            "additive=\"sum\" dur=\""
         << f.Dur() << "\" repeatCount=\"indefinite\" values=\"";
    for (int k = 0; k <= f.Frames(); ++k) {
      const RobotState s = at(k * kFrameS);
      *out << (k ? ";" : "") << F(s.x_m, 3) << "," << F(s.y_m, 3);
    }
    *out << "\"/><animateTransform attributeName=\"transform\" type=\"rotate\" additive=\"sum\" "
            "dur=\""
         << f.Dur() << "\" repeatCount=\"indefinite\" values=\"";
    for (int k = 0; k <= f.Frames(); ++k) {
      *out << (k ? ";" : "") << F(at(k * kFrameS).theta_rad * 180.0 / M_PI, 1);
    }
    *out << "\"/>";
  } else {
    const RobotState s = at(*f.still_at_s);
    *out << "<g id=\"robot\" transform=\"translate(" << F(s.x_m, 3) << "," << F(s.y_m, 3)
         << ") rotate(" << F(s.theta_rad * 180.0 / M_PI, 1) << ")\">";
  }
  *out << "<circle r=\"" << F(radius_m) << "\" fill=\"" << kRobotColor
       << "\" fill-opacity=\"0.5\" stroke=\"" << kRobotColor << "\" stroke-width=\"0.06\"/>"
       << "<line x1=\"0\" y1=\"0\" x2=\"" << F(radius_m * 1.6)
       << "\" y2=\"0\" stroke=\"#003848\" stroke-width=\"0.08\"/></g>\n";
}

void Clock(const DriveLog& log, const Frame& f, std::ostringstream* out) {
  const std::string open = "<text x=\"12\" y=\"66\" font-size=\"14\" font-family=\"DejaVu Sans\">";
  for (int k = 0; k <= f.Frames(); ++k) {
    const double t = k * kFrameS;
    const double to = k == f.Frames() ? 1e18 : t + kFrameS;
    std::string status;
    for (const ReplanRecord& r : log.replans) {
      if (r.time_s <= t + 1e-9) {
        status = "replan at " + F(r.time_s, 1) + " s: " + r.result +
                 (r.adopted ? (r.switched ? ", new route" : ", same route") : ", kept previous") +
                 (r.warm_start.empty() ? "" : " (" + r.warm_start + ")") + ", " +
                 F(r.latency_ms, 0) + " ms";
      }
    }
    Windowed(f, t - 1e-9, to - 1e-9, open, "t = " + F(t, 1) + " s    " + Escape(status), "</text>",
             out);
  }
}

void Header(const Scenario& sc, const DriveReport& report, double width_px,
            std::ostringstream* out) {
  std::string result =
      report.arrived ? "arrived in " + F(report.time_to_goal_s, 1) + " s" : "did not arrive";
  result += ", collisions " + std::to_string(report.collisions) + ", plan switches " +
            std::to_string(report.plan_switches) + " in " + std::to_string(report.replans) +
            " replans";
  *out << "<rect width=\"" << F(width_px, 0) << "\" height=\"" << F(kHeaderPx, 0)
       << "\" fill=\"white\"/>\n<text x=\"12\" y=\"22\" font-size=\"15\" font-weight=\"bold\" "
          "font-family=\"DejaVu Sans\">"
       << Escape(sc.name + ": " + sc.model + " on " + sc.map + ", prediction " +
                 PredictionName(sc.prediction))
       << "</text>\n<text x=\"12\" y=\"44\" font-size=\"14\" font-family=\"DejaVu Sans\">"
       << Escape(result)
       << "</text>\n<text x=\"12\" y=\"88\" font-size=\"13\" font-family=\"DejaVu Sans\">"
       << "<tspan fill=\"" << kPlanColor << "\">&#9473; plan</tspan> <tspan fill=\"" << kSwitchColor
       << "\">&#9473; new route</tspan> <tspan fill=\"" << kRobotColor
       << "\">&#9679; robot</tspan> <tspan fill=\"" << kObstacleColor
       << "\">&#9679; obstacle</tspan> <tspan fill=\"#1ea03c\">&#9675; goal</tspan></text>\n";
}

// The part of the world the run uses: start, goal, the driven path, every plan and every
// obstacle's track, with a margin, at least kMinViewM across, within the map.
struct View {
  double x0, y0, x1, y1;
  void Add(double x, double y) {
    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  }
};

View ViewOf(const check::Grid& g, const Scenario& sc, const DriveLog& log) {
  constexpr double kMarginM = 3.0, kMinViewM = 16.0;
  View v{sc.goal_x_m, sc.goal_y_m, sc.goal_x_m, sc.goal_y_m};
  if (sc.start.size() >= 2) v.Add(sc.start[0], sc.start[1]);
  for (const RobotState& s : log.states) v.Add(s.x_m, s.y_m);
  for (const ReplanRecord& r : log.replans) {
    for (const RobotState& s : r.plan) v.Add(s.x_m, s.y_m);
  }
  for (const WorldObstacle& w : sc.obstacles) {
    double rx, ry;
    Reference(w.obstacle, &rx, &ry);
    for (double t = 0; t <= log.end_s + kFrameS; t += 1.0) {
      const Offset o = ObstacleOffsetAt(w.obstacle, t);
      v.Add(rx + o.dx_m, ry + o.dy_m);
    }
  }
  const double cx = 0.5 * (v.x0 + v.x1), cy = 0.5 * (v.y0 + v.y1);
  const double half_w = std::max(kMinViewM, v.x1 - v.x0 + 2 * kMarginM) / 2;
  const double half_h = std::max(kMinViewM, v.y1 - v.y0 + 2 * kMarginM) / 2;
  const double mx0 = g.origin_x_m, my0 = g.origin_y_m;
  const double mx1 = mx0 + g.width * g.resolution_m, my1 = my0 + g.height * g.resolution_m;
  return {std::max(mx0, cx - half_w), std::max(my0, cy - half_h), std::min(mx1, cx + half_w),
          std::min(my1, cy + half_h)};
}

}  // namespace

std::string DriveSvg(const check::Grid& grid, const Scenario& sc, const DriveLog& log,
                     const DriveReport& report, double radius_m, std::optional<double> still_at_s) {
  const Frame f{log.end_s, still_at_s};
  const View v = ViewOf(grid, sc, log);
  const double w_m = v.x1 - v.x0, h_m = v.y1 - v.y0;
  const double ppm = std::min(kMapWidthPx / w_m, kMapWidthPx / h_m);
  const double width_px = std::max(kMapWidthPx * 0.75, w_m * ppm);
  const double height_px = kHeaderPx + h_m * ppm;
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\""
      << F(width_px, 0) << "\" height=\"" << F(height_px, 0) << "\" viewBox=\"0 0 "
      << F(width_px, 0) << " " << F(height_px, 0) << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << "<g transform=\"translate(0," << F(height_px) << ") scale(" << F(ppm, 4) << ","
      << F(-ppm, 4) << ") translate(" << F(-v.x0) << "," << F(-v.y0) << ")\">\n";
  MapPath(grid, v, &out);
  out << "<circle cx=\"" << F(sc.goal_x_m) << "\" cy=\"" << F(sc.goal_y_m) << "\" r=\""
      << F(sc.goal_tolerance_m) << "\" fill=\"#1ea03c\" fill-opacity=\"0.25\" stroke=\"#1ea03c\" "
      << "stroke-width=\"0.08\"/>\n";
  Plans(log, f, &out);
  Obstacles(sc, f, &out);
  if (!log.states.empty()) RobotTrack(log, f, radius_m, &out);
  out << "</g>\n";
  Header(sc, report, width_px, &out);  // over the map's overflow at the top
  Clock(log, f, &out);
  out << "</svg>\n";
  return out.str();
}

bool WriteDriveSvg(const std::string& path, const check::Grid& grid, const Scenario& scenario,
                   const DriveLog& log, const DriveReport& report, double radius_m,
                   std::optional<double> still_at_s, std::string* error) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << DriveSvg(grid, scenario, log, report, radius_m, still_at_s);
  out.close();
  if (!out) {
    *error = path + ": cannot write";
    return false;
  }
  return true;
}

}  // namespace lcplan::client::drive
