#include "server/requests.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace doornav::server {

namespace {

using nlohmann::json;

json ParseObject(const std::string& body) {
  json j = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw BodyError("bad_json", "body is not valid JSON");
  if (!j.is_object()) throw BodyError("bad_request", "body: must be a JSON object");
  return j;
}

Pose2 PoseFromBody(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() < 2 || v.size() > 3) {
    throw BodyError("bad_request", where + ": must be [x, y, theta]");
  }
  for (const json& x : v) {
    if (!x.is_number()) throw BodyError("bad_request", where + ": must hold numbers");
  }
  const double x = v[0].get<double>(), y = v[1].get<double>();
  const double th = v.size() == 3 ? v[2].get<double>() : 0.0;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(th)) {
    throw BodyError("bad_request", where + ": must be finite");
  }
  return {x, y, NormalizeAngle(th)};
}

}  // namespace

GoalBody ParseGoalBody(const std::string& body) {
  const json j = ParseObject(body);
  if (!j.contains("goal")) throw BodyError("bad_request", "goal: missing");
  GoalBody g;
  g.goal = PoseFromBody(j.at("goal"), "goal");
  if (j.contains("via")) {
    const json& via = j.at("via");
    if (!via.is_array()) throw BodyError("bad_request", "via: must be an array of [x, y, theta]");
    for (size_t i = 0; i < via.size(); ++i) {
      g.via.push_back(PoseFromBody(via[i], "via[" + std::to_string(i) + "]"));
    }
  }
  return g;
}

double ParseDoorBody(const std::string& body) {
  const json j = ParseObject(body);
  if (!j.contains("angle") || !j.at("angle").is_number() || !std::isfinite(j.at("angle").get<double>())) {
    throw BodyError("bad_request", "body must be {\"angle\": radians}");
  }
  return j.at("angle").get<double>();
}

}  // namespace doornav::server
