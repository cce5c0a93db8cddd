#include "server/views.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "server/session_runner.h"
#include "sim/laser_sim.h"
#include "sim/render.h"

namespace doornav::server {

namespace {

json P(const Pose2& p) { return json::array({p.x, p.y, p.theta}); }

}  // namespace

json PoseJson(const navigation::SessionSnapshot& s) {
  json cov = json::array();
  for (int r = 0; r < 3; ++r) {
    cov.push_back({s.estimate.covariance(r, 0), s.estimate.covariance(r, 1), s.estimate.covariance(r, 2)});
  }
  return {{"pose", P(s.estimate.pose)},
          {"covariance", cov},
          {"converged", s.estimate.converged},
          {"true_pose", P(s.true_pose)},
          {"t", s.t_s}};
}

json DoorsJson(const navigation::SessionSnapshot& s) {
  json doors = json::array();
  for (const navigation::SessionDoor& d : s.doors) {
    doors.push_back({{"id", d.id},
                     {"hinge", {d.door.hinge.x(), d.door.hinge.y()}},
                     {"length", d.door.length_m},
                     {"closed_heading", d.door.closed_heading_rad},
                     {"opening_range", {d.door.opening_min_rad, d.door.opening_max_rad}},
                     {"angle", d.angle_rad},
                     {"angle_std", d.std_rad},
                     {"state", DoorStateName(d.state)},
                     {"observed", d.observed},
                     {"true_angle", d.true_angle_rad}});
  }
  return {{"doors", doors}, {"t", s.t_s}};
}

json PathJson(const navigation::SessionSnapshot& s) {
  json wp = json::array();
  for (const Pose2& p : s.path) wp.push_back(P(p));
  json via = json::array();
  for (const Pose2& p : s.via) via.push_back(P(p));
  return {{"waypoints", wp},
          {"goal", s.goal ? P(*s.goal) : json(nullptr)},
          {"via", via},
          {"status", navigation::GoalStatusName(s.goal_status)},
          {"plan_status", s.plan_status},
          {"message", s.goal_message},
          {"replans", s.replans}};
}

json ParticlesJson(const navigation::SessionSnapshot& s, size_t max) {
  json pts = json::array();
  const size_t n = s.particles.size();
  const size_t stride = max > 0 && n > max ? (n + max - 1) / max : 1;
  for (size_t i = 0; i < n; i += stride) {
    pts.push_back({s.particles[i].x, s.particles[i].y, s.particles[i].theta, s.particle_weights[i]});
  }
  return {{"count", s.particle_count}, {"particles", pts}, {"t", s.t_s}};
}

json MapJson(const OccupancyGrid& g, const std::string& name) {
  return {{"name", name},
          {"width", g.width()},
          {"height", g.height()},
          {"resolution", g.resolution()},
          {"origin", {g.origin().x, g.origin().y, g.origin().theta}}};
}

json PlanJson(const planning::PlanResult& r) {
  json wp = json::array();
  for (const Pose2& p : r.path) wp.push_back(P(p));
  return {{"status", planning::PlanStatusName(r.status)},
          {"path_length_m", r.length_m},
          {"plan_ms", r.plan_ms},
          {"waypoints", wp},
          {"message", r.message},
          {"blocking_doors", r.blocking_doors}};
}

std::string StateJson(const navigation::SessionSnapshot& s) {
  json j = {{"t", s.t_s},
            {"sequence", s.sequence},
            {"pose", PoseJson(s)},
            {"doors", DoorsJson(s)["doors"]},
            {"path", PathJson(s)},
            {"velocity", {{"v", s.v_mps}, {"w", s.w_radps}}},
            {"particles", s.particle_count},
            {"collisions", s.collisions},
            {"update_ms", s.update_ms},
            {"plan_ms", s.plan_ms}};
  return j.dump();
}

std::string IsoTimestampNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const long ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm;
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
  char out[80];
  std::snprintf(out, sizeof(out), "%s.%03ldZ", buf, ms);
  return out;
}

json RmfDoors(const navigation::SessionSnapshot& s) {
  json out = json::array();
  const double sec = std::floor(s.t_s);
  for (const navigation::SessionDoor& d : s.doors) {
    int mode = d.state == DoorState::kClosed ? 0 : d.state == DoorState::kOpen ? 2 : 1;
    // Never observed and still as uncertain as the prior: MODE_UNKNOWN.
    const double span = d.door.opening_max_rad - d.door.opening_min_rad;
    if (!d.observed && d.std_rad > 0.45 * span) mode = 4;
    out.push_back({{"door_time", {{"sec", static_cast<int64_t>(sec)},
                                  {"nanosec", static_cast<int64_t>((s.t_s - sec) * 1e9)}}},
                   {"door_name", d.id},
                   {"current_mode", {{"value", mode}}}});
  }
  return out;
}

std::string MapPng(const OccupancyGrid& grid, const navigation::SessionSnapshot* s, bool doors) {
  sim::SceneDrawing scene;
  if (doors && s) {
    for (const navigation::SessionDoor& d : s->doors) scene.doors.push_back({d.door, d.angle_rad, false});
  }
  sim::RenderOptions o;
  o.draw_labels = doors;
  return sim::RenderPng(grid, scene, o);
}

std::string LikelihoodPng(const OccupancyGrid& grid, const localization::LikelihoodField& field,
                          const navigation::SessionSnapshot& s) {
  const double sigma = field.options().sigma_hit_m;
  const int scale = 2;
  cv::Mat img(grid.height() * scale, grid.width() * scale, CV_8UC1);
  const double res = grid.resolution() / scale;
  for (int row = 0; row < img.rows; ++row) {
    for (int col = 0; col < img.cols; ++col) {
      const Vec2 p(grid.origin().x + (col + 0.5) * res,
                   grid.origin().y + (img.rows - 1 - row + 0.5) * res);
      double d = field.Distance(p.x(), p.y());
      for (const navigation::SessionDoor& door : s.doors) {
        d = std::min(d, std::max(0.0, PointSegmentDistance(p, door.door.Leaf(door.angle_rad)) -
                                          sim::kLeafThicknessM / 2));
      }
      img.at<uint8_t>(row, col) = static_cast<uint8_t>(255.0 * std::exp(-d * d / (2 * sigma * sigma)));
    }
  }
  cv::Mat colour;
  cv::applyColorMap(img, colour, cv::COLORMAP_INFERNO);
  std::vector<uchar> png;
  cv::imencode(".png", colour, png);
  return std::string(png.begin(), png.end());
}

}  // namespace doornav::server
