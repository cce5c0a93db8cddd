// The OpenAPI 3 description of the HTTP API (GET /api/openapi.json). A test
// calls every route listed here and checks it answers as described.

#include "server/http_server.h"

namespace doornav::server {

namespace {

json JsonResponse(const std::string& description, const json& schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", schema}}}}}};
}

json ErrorResponse(const std::string& description) {
  return JsonResponse(description, {{"$ref", "#/components/schemas/Error"}});
}

json Obj(const json& required, const json& properties) {
  return {{"type", "object"}, {"required", required}, {"properties", properties}};
}

const json kNumber = {{"type", "number"}};
const json kPose = {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3}};

}  // namespace

json HttpServer::OpenApi() {
  const json door = Obj({"id", "hinge", "length", "closed_heading", "opening_range", "angle",
                         "angle_std", "state"},
                        {{"id", {{"type", "string"}}},
                         {"hinge", {{"type", "array"}, {"items", kNumber}}},
                         {"length", kNumber},
                         {"closed_heading", kNumber},
                         {"opening_range", {{"type", "array"}, {"items", kNumber}}},
                         {"angle", kNumber},
                         {"angle_std", kNumber},
                         {"state", {{"type", "string"}, {"enum", {"closed", "partial", "open"}}}},
                         {"observed", {{"type", "boolean"}}},
                         {"true_angle", kNumber}});
  const json pose = Obj({"pose", "covariance", "converged"},
                        {{"pose", kPose},
                         {"covariance", {{"type", "array"}, {"items", {{"type", "array"}, {"items", kNumber}}}}},
                         {"converged", {{"type", "boolean"}}},
                         {"true_pose", kPose},
                         {"t", kNumber}});
  const json path = Obj({"waypoints", "status"},
                        {{"waypoints", {{"type", "array"}, {"items", kPose}}},
                         {"goal", {{"type", "array"}, {"items", kNumber}, {"nullable", true}}},
                         {"via", {{"type", "array"}, {"items", kPose}}},
                         {"status", {{"type", "string"}}},
                         {"plan_status", {{"type", "string"}}},
                         {"message", {{"type", "string"}}},
                         {"replans", {{"type", "integer"}}}});
  const json plan = Obj({"status", "path_length_m", "plan_ms", "waypoints"},
                        {{"status", {{"type", "string"}}},
                         {"path_length_m", kNumber},
                         {"plan_ms", kNumber},
                         {"waypoints", {{"type", "array"}, {"items", kPose}}},
                         {"message", {{"type", "string"}}},
                         {"blocking_doors", {{"type", "array"}, {"items", {{"type", "string"}}}}}});
  json paths;
  paths["/"]["get"] = {{"summary", "The web viewer"},
                       {"responses", {{"200", {{"description", "index.html"},
                                               {"content", {{"text/html", {{"schema", {{"type", "string"}}}}}}}}}}}};
  paths["/api/health"]["get"] = {
      {"summary", "Liveness"},
      {"responses", {{"200", JsonResponse("ok", Obj({"status"}, {{"status", {{"type", "string"}, {"enum", {"ok"}}}}}))}}}};
  paths["/api/state"]["get"] = {
      {"summary", "One snapshot: time, pose estimate, door states, path, goal status"},
      {"responses", {{"200", JsonResponse("the latest snapshot",
                                          Obj({"t", "sequence", "pose", "doors", "path"},
                                              {{"t", kNumber}, {"sequence", {{"type", "integer"}}},
                                               {"pose", {{"$ref", "#/components/schemas/Pose"}}},
                                               {"doors", {{"type", "array"}, {"items", {{"$ref", "#/components/schemas/Door"}}}}},
                                               {"path", {{"$ref", "#/components/schemas/Path"}}}}))}}}};
  paths["/api/map"]["get"] = {
      {"summary", "Map metadata"},
      {"responses", {{"200", JsonResponse("width, height (cells), resolution (m), origin [x, y, yaw]",
                                          Obj({"width", "height", "resolution", "origin"},
                                              {{"width", {{"type", "integer"}}}, {"height", {{"type", "integer"}}},
                                               {"resolution", kNumber}, {"origin", kPose},
                                               {"name", {{"type", "string"}}}}))}}}};
  paths["/api/map.png"]["get"] = {
      {"summary", "The rendered static map"},
      {"parameters",
       {{{"name", "doors"}, {"in", "query"}, {"schema", {{"type", "string"}, {"enum", {"0", "1"}}}},
         {"description", "1: draw the doors at their estimated angles"}},
        {{"name", "likelihood"}, {"in", "query"}, {"schema", {{"type", "string"}, {"enum", {"0", "1"}}}},
         {"description", "1: the likelihood field with estimated door states (paper Fig. 4 bottom)"}}}},
      {"responses", {{"200", {{"description", "PNG"},
                              {"content", {{"image/png", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}}}}}};
  paths["/api/doors"]["get"] = {
      {"summary", "Every door: geometry, estimated angle and std, state"},
      {"responses", {{"200", JsonResponse("doors", Obj({"doors"}, {{"doors", {{"type", "array"}, {"items", {{"$ref", "#/components/schemas/Door"}}}}}}))}}}};
  paths["/api/doors/{id}"]["post"] = {
      {"summary", "Simulation only: move the true door (it swings there at 2 rad/s)"},
      {"parameters", {{{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}}}},
      {"requestBody", {{"required", true},
                       {"content", {{"application/json", {{"schema", Obj({"angle"}, {{"angle", kNumber}})}}}}}}},
      {"responses", {{"200", JsonResponse("commanded", Obj({"id", "commanded_angle"},
                                                           {{"id", {{"type", "string"}}}, {"commanded_angle", kNumber}}))},
                     {"400", ErrorResponse("bad JSON or no number 'angle'")},
                     {"401", ErrorResponse("token required")},
                     {"404", ErrorResponse("no such door")},
                     {"503", ErrorResponse("session busy or ended")}}}};
  paths["/api/pose"]["get"] = {{"summary", "Pose estimate, 3x3 covariance, converged"},
                               {"responses", {{"200", JsonResponse("pose", {{"$ref", "#/components/schemas/Pose"}})}}}};
  paths["/api/particles"]["get"] = {
      {"summary", "The particle cloud [x, y, theta, weight]"},
      {"parameters", {{{"name", "max"}, {"in", "query"}, {"schema", {{"type", "integer"}, {"minimum", 1}, {"maximum", 100000}}},
                       {"description", "thin the cloud to at most this many"}}}},
      {"responses", {{"200", JsonResponse("particles", Obj({"count", "particles"},
                                                           {{"count", {{"type", "integer"}}},
                                                            {"particles", {{"type", "array"}, {"items", {{"type", "array"}, {"items", kNumber}}}}}}))},
                     {"400", ErrorResponse("bad max")}}}};
  paths["/api/path"]["get"] = {{"summary", "The current plan: waypoints, goal, subgoals, status"},
                               {"responses", {{"200", JsonResponse("path", {{"$ref", "#/components/schemas/Path"}})}}}};
  paths["/api/goal"]["post"] = {
      {"summary", "Plan to a goal (via subgoals) and start driving"},
      {"requestBody", {{"required", true},
                       {"content", {{"application/json",
                                     {{"schema", Obj({"goal"}, {{"goal", kPose}, {"via", {{"type", "array"}, {"items", kPose}}}})}}}}}}},
      {"responses", {{"200", JsonResponse("planned; driving", Obj({"accepted", "plan"}, {{"accepted", {{"type", "boolean"}}}, {"plan", plan}}))},
                     {"400", ErrorResponse("bad JSON or wrong types")},
                     {"401", ErrorResponse("token required")},
                     {"409", ErrorResponse("no path, or blocked by a closed door")},
                     {"413", ErrorResponse("body over 1 MiB")},
                     {"422", ErrorResponse("goal outside the map or in an obstacle")},
                     {"503", ErrorResponse("planner timeout, session busy or ended")}}}};
  paths["/api/events"]["get"] = {
      {"summary", "Server-Sent Events: a 'state' event per update (at most 10 Hz), heartbeat comments"},
      {"responses", {{"200", {{"description", "event stream"},
                              {"content", {{"text/event-stream", {{"schema", {{"type", "string"}}}}}}}}},
                     {"503", ErrorResponse("too many event streams at once")}}}};
  paths["/metrics"]["get"] = {
      {"summary", "Prometheus metrics"},
      {"responses", {{"200", {{"description", "text exposition format"},
                              {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}}}}};
  paths["/api/openapi.json"]["get"] = {{"summary", "This description"},
                                       {"responses", {{"200", JsonResponse("OpenAPI 3", {{"type", "object"}})}}}};
  paths["/api/fleet/vda5050/state"]["get"] = {
      {"summary", "A VDA 5050 2.1 state message"},
      {"responses", {{"200", JsonResponse("state", Obj({"headerId", "timestamp", "version", "agvPosition"},
                                                       {{"headerId", {{"type", "integer"}}}, {"timestamp", {{"type", "string"}}},
                                                        {"version", {{"type", "string"}}}, {"agvPosition", {{"type", "object"}}}}))}}}};
  paths["/api/fleet/rmf/doors"]["get"] = {
      {"summary", "Open-RMF DoorState messages (0 closed, 1 moving/partial, 2 open, 4 unknown)"},
      {"responses", {{"200", JsonResponse("door states",
                                          {{"type", "array"},
                                           {"items", Obj({"door_time", "door_name", "current_mode"},
                                                         {{"door_time", {{"type", "object"}}}, {"door_name", {{"type", "string"}}},
                                                          {"current_mode", Obj({"value"}, {{"value", {{"type", "integer"}}}})}})}})}}}};
  return {{"openapi", "3.0.3"},
          {"info", {{"title", "doornav"}, {"version", "0.1.0"},
                    {"description", "Door-aware indoor navigation: live session, door states, goals"}}},
          {"paths", paths},
          {"components",
           {{"schemas",
             {{"Error", Obj({"error"}, {{"error", Obj({"code", "message"}, {{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}})}})},
              {"Door", door},
              {"Pose", pose},
              {"Path", path}}},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace doornav::server
