#include "sim/render.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sim/laser_sim.h"

namespace doornav::sim {
namespace {

// BGR colours.
const cv::Scalar kClosedColour(40, 40, 220);    // red
const cv::Scalar kPartialColour(0, 160, 240);   // orange
const cv::Scalar kOpenColour(60, 170, 40);      // green
const cv::Scalar kRangeColour(200, 170, 120);   // faint blue
const cv::Scalar kRouteColour(200, 90, 20);     // blue
const cv::Scalar kPersonColour(180, 60, 200);   // purple
const cv::Scalar kRobotColour(30, 140, 30);

cv::Scalar StateColour(DoorState s) {
  return s == DoorState::kClosed ? kClosedColour
         : s == DoorState::kOpen ? kOpenColour
                                 : kPartialColour;
}

class Canvas {
 public:
  Canvas(const OccupancyGrid& grid, const RenderOptions& options) : grid_(grid) {
    scale_ = std::clamp((options.target_width_px + grid.width() - 1) / grid.width(), 1, 8);
    image_ = cv::Mat(grid.height() * scale_, grid.width() * scale_, CV_8UC3);
    for (int y = 0; y < grid.height(); ++y) {
      for (int x = 0; x < grid.width(); ++x) {
        const CellState s = grid.State(CellIndex{x, y});
        const uint8_t v = s == CellState::kOccupied ? 30 : s == CellState::kFree ? 255 : 200;
        const int row = (grid.height() - 1 - y) * scale_;
        image_(cv::Rect(x * scale_, row, scale_, scale_)).setTo(cv::Scalar(v, v, v));
      }
    }
  }

  cv::Point2d Px(const Vec2& p) const {
    const double px_per_m = scale_ / grid_.resolution();
    return {(p.x() - grid_.origin().x) * px_per_m,
            image_.rows - (p.y() - grid_.origin().y) * px_per_m};
  }
  cv::Point P(const Vec2& p) const {
    const cv::Point2d q = Px(p);
    // Fixed-point drawing (4 fractional bits) keeps sub-pixel positions.
    return {static_cast<int>(std::lround(q.x * 16)), static_cast<int>(std::lround(q.y * 16))};
  }
  double Metres(double m) const { return m * scale_ / grid_.resolution(); }
  int Thick(double px) const { return std::max(1, static_cast<int>(std::lround(px))); }

  void Line(const Vec2& a, const Vec2& b, const cv::Scalar& c, double width_px) {
    cv::line(image_, P(a), P(b), c, Thick(width_px), cv::LINE_AA, 4);
  }
  void Disc(const Vec2& p, double radius_m, const cv::Scalar& c, int thickness = -1) {
    cv::circle(image_, P(p), static_cast<int>(std::lround(Metres(radius_m) * 16)), c, thickness,
               cv::LINE_AA, 4);
  }
  void Text(const Vec2& p, const std::string& s, const cv::Scalar& c) {
    const cv::Point2d q = Px(p);
    const double font = std::max(0.35, 0.18 * scale_);
    cv::putText(image_, s, cv::Point(int(q.x), int(q.y)), cv::FONT_HERSHEY_SIMPLEX, font, c,
                1, cv::LINE_AA);
  }
  // The arc swept by a leaf's free end between two opening angles.
  void Arc(const Door& d, double a0, double a1, const cv::Scalar& c) {
    const int n = std::max(2, static_cast<int>(std::abs(a1 - a0) / 0.05));
    for (int i = 0; i < n; ++i) {
      const double t0 = a0 + (a1 - a0) * i / n, t1 = a0 + (a1 - a0) * (i + 1) / n;
      Line(d.FreeEnd(t0), d.FreeEnd(t1), c, 1);
    }
  }

  cv::Mat& image() { return image_; }
  int scale() const { return scale_; }

 private:
  const OccupancyGrid& grid_;
  int scale_ = 1;
  cv::Mat image_;
};

}  // namespace

std::string RenderPng(const OccupancyGrid& grid, const SceneDrawing& scene,
                      const RenderOptions& options) {
  Canvas canvas(grid, options);
  const double leaf_px = std::max(2.0, canvas.Metres(kLeafThicknessM) * 1.5);

  for (const SceneDrawing::Polyline& pl : scene.polylines) {
    const cv::Scalar c(pl.bgr[0], pl.bgr[1], pl.bgr[2]);
    for (size_t i = 1; i < pl.points.size(); ++i) canvas.Line(pl.points[i - 1], pl.points[i], c, pl.width_px);
  }
  if (scene.route.size() > 0) {
    Vec2 prev = scene.robot ? scene.robot->translation() : scene.route.front();
    for (const Vec2& p : scene.route) {
      canvas.Line(prev, p, kRouteColour, 1.5);
      canvas.Disc(p, 0.06, kRouteColour);
      prev = p;
    }
  }
  for (size_t i = 0; i < scene.goals.size(); ++i) {
    const Pose2& g = scene.goals[i];
    const bool last = i + 1 == scene.goals.size();
    const cv::Scalar c = last ? cv::Scalar(20, 20, 160) : kRouteColour;
    canvas.Disc(g.translation(), 0.15, c, 2);
    canvas.Line(g.translation(), g * Vec2(0.35, 0.0), c, 2);
    if (options.draw_labels) {
      canvas.Text(g.translation() + Vec2(0.2, 0.2), last ? "goal" : std::to_string(i + 1), c);
    }
  }
  for (const DoorDrawing& dd : scene.doors) {
    const Door& d = dd.door;
    canvas.Arc(d, d.opening_min_rad, d.opening_max_rad, kRangeColour);
    canvas.Line(d.hinge, d.FreeEnd(d.opening_min_rad), kRangeColour, 1);
    canvas.Line(d.hinge, d.FreeEnd(d.opening_max_rad), kRangeColour, 1);
    if (dd.show_extremes) {
      canvas.Line(d.hinge, d.FreeEnd(d.opening_min_rad), kClosedColour, leaf_px);
      canvas.Line(d.hinge, d.FreeEnd(d.opening_max_rad), kOpenColour, leaf_px);
    } else {
      canvas.Line(d.hinge, d.FreeEnd(dd.angle_rad), StateColour(d.Classify(dd.angle_rad)),
                  leaf_px);
    }
    canvas.Disc(d.hinge, 0.05, cv::Scalar(0, 0, 0));
    if (options.draw_labels) {
      const double mid = 0.5 * (d.opening_min_rad + d.opening_max_rad);
      canvas.Text(d.FreeEnd(mid) * 1.0 + (d.FreeEnd(mid) - d.hinge) * 0.25, d.id,
                  cv::Scalar(90, 60, 30));
    }
  }
  for (const std::vector<Vec2>& path : scene.people_paths) {
    for (size_t i = 1; i < path.size(); ++i) {
      canvas.Line(path[i - 1], path[i], cv::Scalar(230, 190, 235), 1);
    }
  }
  for (const auto& [c, r] : scene.people) {
    canvas.Disc(c, r, kPersonColour);
  }
  if (scene.robot) {
    canvas.Disc(scene.robot->translation(), scene.robot_radius_m, kRobotColour, 2);
    canvas.Line(scene.robot->translation(), *scene.robot * Vec2(scene.robot_radius_m, 0.0),
                kRobotColour, 2);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", canvas.image(), png)) throw std::runtime_error("PNG encoding failed");
  return std::string(png.begin(), png.end());
}

SceneDrawing ScenarioScene(const Scenario& scenario) {
  SceneDrawing scene;
  for (const ScenarioDoor& d : scenario.doors) scene.doors.push_back({d.door, d.angle_rad, false});
  for (const Person& p : scenario.people) {
    scene.people.emplace_back(p.path.front(), p.radius_m);
    scene.people_paths.push_back(p.path);
  }
  scene.route = scenario.route;
  scene.goals = scenario.goals;
  scene.robot = scenario.robot.start;
  scene.robot_radius_m = scenario.robot.radius_m;
  return scene;
}

SceneDrawing DoorMapScene(const DoorMap& door_map) {
  SceneDrawing scene;
  for (const Door& d : door_map.doors) scene.doors.push_back({d, 0.0, true});
  return scene;
}

}  // namespace doornav::sim
