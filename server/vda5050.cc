#include "server/vda5050.h"

#include <algorithm>
#include <cmath>

#include "server/views.h"

namespace doornav::server {

namespace {

using References = std::vector<std::pair<std::string, std::string>>;

// A message doornav will not take: the VDA 5050 error type, what is wrong,
// and the field it is about.
struct OrderRefused {
  std::string type;
  std::string field;
  std::string description;
};

[[noreturn]] void Invalid(const std::string& field, const std::string& what) {
  throw OrderRefused{"validationError", field, field + ": " + what};
}
[[noreturn]] void NotDrivable(const std::string& field, const std::string& what) {
  throw OrderRefused{"orderError", field, field + ": " + what};
}

const json& Field(const json& j, const std::string& key, const std::string& path) {
  if (!j.contains(key)) Invalid(path + key, "missing");
  return j.at(key);
}
std::string String(const json& j, const std::string& key, const std::string& path) {
  const json& v = Field(j, key, path);
  if (!v.is_string()) Invalid(path + key, "must be a string");
  return v.get<std::string>();
}
int64_t Integer(const json& j, const std::string& key, const std::string& path) {
  const json& v = Field(j, key, path);
  if (!v.is_number_integer() || v.get<int64_t>() < 0) Invalid(path + key, "must be an integer >= 0");
  return v.get<int64_t>();
}
bool Boolean(const json& j, const std::string& key, const std::string& path) {
  const json& v = Field(j, key, path);
  if (!v.is_boolean()) Invalid(path + key, "must be true or false");
  return v.get<bool>();
}
double Number(const json& j, const std::string& key, const std::string& path) {
  const json& v = Field(j, key, path);
  if (!v.is_number() || !std::isfinite(v.get<double>())) Invalid(path + key, "must be a finite number");
  return v.get<double>();
}
const json& Array(const json& j, const std::string& key, const std::string& path) {
  const json& v = Field(j, key, path);
  if (!v.is_array()) Invalid(path + key, "must be an array");
  return v;
}

json Parse(const std::string& payload) {
  json j = json::parse(payload, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) Invalid("payload", "not valid JSON");
  if (!j.is_object()) Invalid("payload", "must be a JSON object");
  return j;
}

// The header every message carries; checks that it is meant for us.
void CheckHeader(const json& j, const FleetIdentity& id) {
  Integer(j, "headerId", "");
  String(j, "timestamp", "");
  String(j, "version", "");
  if (String(j, "manufacturer", "") != id.manufacturer) Invalid("manufacturer", "not " + id.manufacturer);
  if (String(j, "serialNumber", "") != id.serial_number) Invalid("serialNumber", "not " + id.serial_number);
}

json Header(const FleetIdentity& id, uint64_t header_id) {
  return {{"headerId", header_id},
          {"timestamp", IsoTimestampNow()},
          {"version", "2.1.0"},
          {"manufacturer", id.manufacturer},
          {"serialNumber", id.serial_number}};
}

json AgvPosition(const navigation::SessionSnapshot& s, const FleetIdentity& id) {
  // Localization score: the share of the weight in the chosen cluster.
  return {{"x", s.estimate.pose.x},
          {"y", s.estimate.pose.y},
          {"theta", s.estimate.pose.theta},
          {"mapId", id.map_id},
          {"positionInitialized", s.estimate.converged},
          {"localizationScore", std::clamp(s.estimate.cluster_weight, 0.0, 1.0)}};
}

json Velocity(const navigation::SessionSnapshot& s) {
  return {{"vx", s.v_mps}, {"vy", 0.0}, {"omega", s.w_radps}};
}

// One entry per door, so dashboards show the doors.
json DoorInformation(const navigation::SessionSnapshot& s, bool with_angle) {
  json information = json::array();
  for (const navigation::SessionDoor& d : s.doors) {
    json refs = {{{"referenceKey", "doorId"}, {"referenceValue", d.id}},
                 {{"referenceKey", "state"}, {"referenceValue", DoorStateName(d.state)}}};
    if (with_angle) refs.push_back({{"referenceKey", "angle"}, {"referenceValue", std::to_string(d.angle_rad)}});
    information.push_back({{"infoType", "doorState"},
                           {"infoLevel", "INFO"},
                           {"infoDescription", d.id + " " + DoorStateName(d.state)},
                           {"infoReferences", refs}});
  }
  return information;
}

json NodePosition(const Pose2& p, const std::string& map_id) {
  return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}, {"mapId", map_id}};
}

}  // namespace

void Vda5050Vehicle::ParseActions(const json& list, const std::string& path, const std::string& where,
                                  std::vector<ActionState>* actions) {
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "].";
    if (!list[k].is_object()) Invalid(at.substr(0, at.size() - 1), "must be an object");
    actions->push_back({String(list[k], "actionId", at), String(list[k], "actionType", at), "FAILED",
                        "doornav runs no " + where + " actions"});
  }
}

Vda5050Vehicle::Vda5050Vehicle(FleetIdentity id, Vda5050Options options)
    : id_(std::move(id)), options_(options) {}

void Vda5050Vehicle::ParseOrder(const json& j, std::vector<Node>* nodes, std::vector<Edge>* edges,
                                std::vector<ActionState>* actions) const {
  const json& jn = Array(j, "nodes", "");
  const json& je = Array(j, "edges", "");
  if (jn.empty()) NotDrivable("nodes", "an order needs at least one node");
  for (size_t i = 0; i < jn.size(); ++i) {
    const std::string at = "nodes[" + std::to_string(i) + "].";
    if (!jn[i].is_object()) Invalid(at.substr(0, at.size() - 1), "must be an object");
    Node n;
    n.id = String(jn[i], "nodeId", at);
    n.sequence = static_cast<int>(Integer(jn[i], "sequenceId", at));
    n.released = Boolean(jn[i], "released", at);
    ParseActions(Array(jn[i], "actions", at), at + "actions", "node", actions);
    if (!jn[i].contains("nodePosition")) {
      NotDrivable(at + "nodePosition", "missing (doornav drives to node positions)");
    }
    const json& p = jn[i]["nodePosition"];
    const std::string pat = at + "nodePosition.";
    if (!p.is_object()) Invalid(pat.substr(0, pat.size() - 1), "must be an object");
    n.pose.x = Number(p, "x", pat);
    n.pose.y = Number(p, "y", pat);
    const std::string map_id = String(p, "mapId", pat);
    if (map_id != id_.map_id) NotDrivable(pat + "mapId", "'" + map_id + "' is not this vehicle's map '" + id_.map_id + "'");
    n.pose.theta = p.contains("theta") ? Number(p, "theta", pat) : NAN;
    if (p.contains("allowedDeviationXY")) n.allowed_deviation_m = Number(p, "allowedDeviationXY", pat);
    n.raw = {{"nodeId", n.id}, {"sequenceId", n.sequence}, {"released", n.released},
             {"nodePosition", {{"x", n.pose.x}, {"y", n.pose.y}, {"mapId", map_id}}}};
    if (std::isfinite(n.pose.theta)) n.raw["nodePosition"]["theta"] = n.pose.theta;
    nodes->push_back(std::move(n));
  }
  for (size_t i = 0; i < je.size(); ++i) {
    const std::string at = "edges[" + std::to_string(i) + "].";
    if (!je[i].is_object()) Invalid(at.substr(0, at.size() - 1), "must be an object");
    Edge e;
    e.id = String(je[i], "edgeId", at);
    e.sequence = static_cast<int>(Integer(je[i], "sequenceId", at));
    e.released = Boolean(je[i], "released", at);
    e.start = String(je[i], "startNodeId", at);
    e.end = String(je[i], "endNodeId", at);
    ParseActions(Array(je[i], "actions", at), at + "actions", "edge", actions);
    edges->push_back(std::move(e));
  }
  // The chain: node, edge, node, ... with sequenceIds counting up by one,
  // each edge joining its neighbours, the base before the horizon.
  if (edges->size() + 1 != nodes->size()) {
    NotDrivable("edges", "an order with " + std::to_string(nodes->size()) + " nodes needs " +
                             std::to_string(nodes->size() - 1) + " edges, not " +
                             std::to_string(edges->size()));
  }
  if (!(*nodes)[0].released) NotDrivable("nodes[0].released", "the first node must be released");
  for (size_t i = 0; i < nodes->size(); ++i) {
    const std::string at = "nodes[" + std::to_string(i) + "]";
    if ((*nodes)[i].sequence % 2 != 0) NotDrivable(at + ".sequenceId", "node sequenceIds are even");
    if (i > 0 && (*nodes)[i].sequence != (*nodes)[i - 1].sequence + 2) {
      NotDrivable(at + ".sequenceId", "must be the previous node's + 2");
    }
    if (i > 0 && (*nodes)[i].released && !(*nodes)[i - 1].released) {
      NotDrivable(at + ".released", "a released node after the horizon");
    }
  }
  for (size_t i = 0; i < edges->size(); ++i) {
    const std::string at = "edges[" + std::to_string(i) + "]";
    const Edge& e = (*edges)[i];
    if (e.sequence != (*nodes)[i].sequence + 1) NotDrivable(at + ".sequenceId", "must lie between its nodes'");
    if (e.start != (*nodes)[i].id) NotDrivable(at + ".startNodeId", "is not '" + (*nodes)[i].id + "'");
    if (e.end != (*nodes)[i + 1].id) NotDrivable(at + ".endNodeId", "is not '" + (*nodes)[i + 1].id + "'");
    if (e.released && !(*nodes)[i + 1].released) NotDrivable(at + ".released", "leads into the horizon");
  }
  // A node without theta faces along the edge that leads to it.
  for (size_t i = 0; i < nodes->size(); ++i) {
    Pose2& p = (*nodes)[i].pose;
    if (std::isfinite(p.theta)) continue;
    if (i == 0) {
      p.theta = nodes->size() > 1 ? std::atan2((*nodes)[1].pose.y - p.y, (*nodes)[1].pose.x - p.x) : 0.0;
    } else {
      p.theta = std::atan2(p.y - (*nodes)[i - 1].pose.y, p.x - (*nodes)[i - 1].pose.x);
    }
  }
}

void Vda5050Vehicle::Refuse(const std::string& type, const std::string& description, References references) {
  errors_.push_back({type, "WARNING", description, std::move(references)});
  // A master that keeps sending bad messages must not grow the state
  // without bound (found by fuzzing): the oldest refusals go first.
  if (errors_.size() > options_.max_errors) errors_.erase(errors_.begin());
}

void Vda5050Vehicle::TrimActionStates() {
  // Kept until the next order, as the standard says, but not without bound:
  // finished ones go first, oldest first.
  while (action_states_.size() > options_.max_action_states) {
    auto it = std::find_if(action_states_.begin(), action_states_.end(),
                           [](const ActionState& a) { return a.status == "FINISHED" || a.status == "FAILED"; });
    action_states_.erase(it != action_states_.end() ? it : action_states_.begin());
  }
}

void Vda5050Vehicle::RefuseMessage(const std::string& topic, const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  Refuse("validationError", why, {{"topic", topic}, {"field", "payload"}});
}

size_t Vda5050Vehicle::LastBase() const {
  // The base comes first (ParseOrder refuses a released node after the
  // horizon), so the end of the base is the last released node.
  size_t last = 0;
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].released) last = i;
  }
  return last;
}

void Vda5050Vehicle::EndOrder() {
  // Nothing is left to traverse; the nodes passed stay (lastNodeId).
  nodes_.resize(traversed_);
  edges_.resize(traversed_ > 0 ? traversed_ - 1 : 0);
  goal_set_.reset();
}

bool Vda5050Vehicle::Active() const { return traversed_ < nodes_.size(); }

VehicleCommand Vda5050Vehicle::OnOrder(const std::string& payload, const navigation::SessionSnapshot& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string order_id;
  int64_t update_id = -1;
  References refs = {{"topic", "order"}};
  try {
    const json j = Parse(payload);
    if (j.contains("headerId") && j["headerId"].is_number_integer()) {
      refs.push_back({"headerId", std::to_string(j["headerId"].get<int64_t>())});
    }
    CheckHeader(j, id_);
    order_id = String(j, "orderId", "");
    update_id = Integer(j, "orderUpdateId", "");
    refs.push_back({"orderId", order_id});
    refs.push_back({"orderUpdateId", std::to_string(update_id)});
    std::vector<Node> nodes;
    std::vector<Edge> edges;
    std::vector<ActionState> actions;
    ParseOrder(j, &nodes, &edges, &actions);

    if (order_id == order_id_ && !order_id_.empty()) {
      if (update_id < order_update_id_) {
        throw OrderRefused{"orderUpdateError", "orderUpdateId",
                           "orderUpdateId: " + std::to_string(update_id) + " is older than the current " +
                               std::to_string(order_update_id_)};
      }
      if (update_id == order_update_id_) return {};  // already known: ignored
      // An update starts at the current base's last node (the stitching node).
      const size_t last_base = LastBase();
      if (nodes[0].id != nodes_[last_base].id || nodes[0].sequence != nodes_[last_base].sequence) {
        throw OrderRefused{"orderUpdateError", "nodes[0]",
                           "nodes[0]: an update must start at the last base node '" + nodes_[last_base].id +
                               "' (sequenceId " + std::to_string(nodes_[last_base].sequence) + ")"};
      }
      nodes_.resize(last_base);
      edges_.resize(last_base);
      nodes_.insert(nodes_.end(), nodes.begin(), nodes.end());
      edges_.insert(edges_.end(), edges.begin(), edges.end());
      order_update_id_ = static_cast<int>(update_id);
      errors_.clear();
      action_states_.insert(action_states_.end(), actions.begin(), actions.end());
      TrimActionStates();
      return Drive();
    }
    if (Active()) {
      throw OrderRefused{"orderUpdateError", "orderId",
                         "orderId: '" + order_id + "' arrived while order '" + order_id_ +
                             "' is not finished (cancelOrder first)"};
    }
    order_id_ = order_id;
    order_update_id_ = static_cast<int>(update_id);
    nodes_ = std::move(nodes);
    edges_ = std::move(edges);
    traversed_ = 0;
    errors_.clear();
    action_states_ = std::move(actions);  // kept until a new order arrives
    TrimActionStates();
    const Node& first = nodes_[0];
    const double tolerance = std::max(options_.start_tolerance_m, first.allowed_deviation_m);
    if ((first.pose.translation() - s.estimate.pose.translation()).norm() <= tolerance) traversed_ = 1;
    return Drive();
  } catch (const OrderRefused& e) {
    refs.push_back({"field", e.field});
    Refuse(e.type, e.description, refs);
    return {};
  } catch (const json::exception& e) {
    Refuse("validationError", std::string("payload: ") + e.what(), refs);
    return {};
  }
}

VehicleCommand Vda5050Vehicle::Drive() {
  VehicleCommand c;
  const size_t last_base = LastBase();
  if (traversed_ >= nodes_.size() || last_base < traversed_) {
    goal_set_.reset();
    return c;  // nothing released left to drive
  }
  driven_from_ = traversed_;
  for (size_t i = traversed_; i < last_base; ++i) c.via.push_back(nodes_[i].pose);
  c.goal = nodes_[last_base].pose;
  goal_set_ = c.goal;
  awaiting_plan_ = true;
  return c;
}

void Vda5050Vehicle::OnPlanned() {
  // A failed plan shows as the session's goal status (noRouteError).
  std::lock_guard<std::mutex> lock(mutex_);
  awaiting_plan_ = false;
}

VehicleCommand Vda5050Vehicle::OnInstantActions(const std::string& payload,
                                                const navigation::SessionSnapshot&) {
  std::lock_guard<std::mutex> lock(mutex_);
  VehicleCommand c;
  References refs = {{"topic", "instantActions"}};
  std::vector<std::pair<json, std::string>> actions;  // (action, its type)
  try {
    const json j = Parse(payload);
    CheckHeader(j, id_);
    const json& list = Array(j, "actions", "");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string at = "actions[" + std::to_string(i) + "].";
      if (!list[i].is_object()) Invalid(at.substr(0, at.size() - 1), "must be an object");
      String(list[i], "actionId", at);
      actions.emplace_back(list[i], String(list[i], "actionType", at));
      String(list[i], "blockingType", at);
    }
  } catch (const OrderRefused& e) {
    refs.push_back({"field", e.field});
    Refuse(e.type, e.description, refs);
    return c;
  } catch (const json::exception& e) {
    Refuse("validationError", std::string("payload: ") + e.what(), refs);
    return c;
  }
  for (const auto& [a, type] : actions) {
    ActionState st{a["actionId"].get<std::string>(), type, "FINISHED", ""};
    if (type == "cancelOrder") {
      if (!Active()) {
        st.status = "FAILED";
        st.result = "no order to cancel";
        Refuse("noOrderToCancel", "cancelOrder: no order is running",
               {{"actionId", st.id}, {"orderId", order_id_}});
      } else {
        c.cancel = true;
        EndOrder();
        st.result = "order cancelled";
      }
    } else if (type == "startPause") {
      c.pause = true;
      st.result = "paused";
    } else if (type == "stopPause") {
      c.pause = false;
      st.result = "resumed";
    } else if (type == "stateRequest") {
      c.state_request = true;
    } else {
      st.status = "FAILED";
      st.result = "doornav does not run '" + type + "'";
      Refuse("unsupportedAction", "actions: actionType '" + type + "' is not supported",
             {{"actionId", st.id}, {"field", "actionType"}});
    }
    action_states_.push_back(st);
    TrimActionStates();
  }
  return c;
}

void Vda5050Vehicle::Track(const navigation::SessionSnapshot& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!goal_set_ || awaiting_plan_ || !Active()) return;
  const bool same_goal = s.goal && (s.goal->translation() - goal_set_->translation()).norm() < 1e-9;
  if (!same_goal) {
    // The goal was replaced or cancelled over HTTP: this order is over.
    EndOrder();
    return;
  }
  // A goal is set only while released nodes remain: last_base >= traversed_.
  const size_t last_base = LastBase();
  // Via point k of the session is node driven_from_ + k.
  traversed_ = std::max(traversed_, std::min(last_base, driven_from_ + s.via_reached));
  if (s.goal_status == navigation::GoalStatus::kReached) {
    traversed_ = last_base + 1;
    goal_set_.reset();
  }
}

json Vda5050Vehicle::StateLocked(const navigation::SessionSnapshot& s, uint64_t header_id) const {
  json nodes = json::array(), edges = json::array();
  std::string order_id, last_node;
  int update_id = 0, last_sequence = 0;
  if (!order_id_.empty()) {
    order_id = order_id_;
    update_id = order_update_id_;
    for (size_t i = traversed_; i < nodes_.size(); ++i) nodes.push_back(nodes_[i].raw);
    // The edge into node i is edges_[i - 1]: left while node i is.
    for (size_t i = std::max<size_t>(traversed_, 1); i < nodes_.size(); ++i) {
      const Edge& e = edges_[i - 1];
      edges.push_back({{"edgeId", e.id}, {"sequenceId", e.sequence}, {"released", e.released}});
    }
    if (traversed_ > 0) {
      last_node = nodes_[traversed_ - 1].id;
      last_sequence = nodes_[traversed_ - 1].sequence;
    }
  } else if (s.goal) {
    // A goal from HTTP: the plan's waypoints are the released nodes.
    order_id = "goal-" + std::to_string(s.plans);
    for (size_t i = 1; i < s.path.size(); ++i) {
      nodes.push_back({{"nodeId", "wp" + std::to_string(i)},
                       {"sequenceId", static_cast<int>(2 * i)},
                       {"released", true},
                       {"nodePosition", NodePosition(s.path[i], id_.map_id)}});
      edges.push_back({{"edgeId", "e" + std::to_string(i)},
                       {"sequenceId", static_cast<int>(2 * i - 1)},
                       {"released", true}});
    }
  }
  json errors = json::array();
  for (const Error& e : errors_) {
    json refs = json::array();
    for (const auto& [k, v] : e.references) refs.push_back({{"referenceKey", k}, {"referenceValue", v}});
    errors.push_back({{"errorType", e.type},
                      {"errorLevel", e.level},
                      {"errorDescription", e.description},
                      {"errorReferences", refs}});
  }
  if (s.goal_status == navigation::GoalStatus::kFailed && (order_id_.empty() || Active())) {
    json refs = json::array({{{"referenceKey", "orderId"}, {"referenceValue", order_id}}});
    errors.push_back({{"errorType", "noRouteError"},
                      {"errorLevel", "WARNING"},
                      {"errorDescription", "no route to the order's base: " + s.goal_message},
                      {"errorReferences", refs}});
  }
  if (!s.estimate.converged) {
    errors.push_back({{"errorType", "localizationError"},
                      {"errorLevel", "WARNING"},
                      {"errorDescription", "pose estimate not converged"}});
  }
  json actions = json::array();
  for (const ActionState& a : action_states_) {
    json st = {{"actionId", a.id}, {"actionStatus", a.status}};
    if (!a.type.empty()) st["actionType"] = a.type;
    if (!a.result.empty()) st["resultDescription"] = a.result;
    actions.push_back(st);
  }
  json j = Header(id_, header_id);
  j.update({{"orderId", order_id},
            {"orderUpdateId", update_id},
            {"lastNodeId", last_node},
            {"lastNodeSequenceId", last_sequence},
            {"nodeStates", nodes},
            {"edgeStates", edges},
            {"agvPosition", AgvPosition(s, id_)},
            {"velocity", Velocity(s)},
            {"driving", std::abs(s.v_mps) > 1e-3 || std::abs(s.w_radps) > 1e-3},
            {"paused", s.paused},
            {"newBaseRequest", s.goal_status != navigation::GoalStatus::kDriving},
            {"actionStates", actions},
            {"batteryState", {{"batteryCharge", 100.0}, {"charging", false}}},
            {"operatingMode", "AUTOMATIC"},
            {"errors", errors},
            {"information", DoorInformation(s, true)},
            {"safetyState", {{"eStop", "NONE"}, {"fieldViolation", false}}}});
  return j;
}

json Vda5050Vehicle::State(const navigation::SessionSnapshot& s, uint64_t header_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return StateLocked(s, header_id);
}

std::string Vda5050Vehicle::StateSignature(const navigation::SessionSnapshot& s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json j = StateLocked(s, 0);
  for (const char* k : {"headerId", "timestamp", "agvPosition", "velocity"}) j.erase(k);
  j["information"] = DoorInformation(s, false);
  return j.dump();
}

json Vda5050Vehicle::Visualization(const navigation::SessionSnapshot& s, uint64_t header_id) const {
  json j = Header(id_, header_id);
  j["agvPosition"] = AgvPosition(s, id_);
  j["velocity"] = Velocity(s);
  return j;
}

json Vda5050Vehicle::Connection(const std::string& connection_state, uint64_t header_id) const {
  json j = Header(id_, header_id);
  j["connectionState"] = connection_state;
  return j;
}

}  // namespace doornav::server
