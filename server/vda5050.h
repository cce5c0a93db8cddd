#ifndef DOORNAV_SERVER_VDA5050_H_
#define DOORNAV_SERVER_VDA5050_H_

// doornav as a VDA 5050 2.1 vehicle, without the transport: orders and
// instant actions in, state / visualization / connection messages out. The
// MQTT bridge (mqtt_bridge.h) carries these over a broker; GET
// /api/fleet/vda5050/state shows the same state over HTTP.
//
// How doornav reads an order (VDA 5050 2.1, Sec. 6.6):
// - Every node needs a nodePosition on this vehicle's mapId (doornav has no
//   node graph of its own). The released nodes (the base) are driven in
//   order, the last one is the goal; the horizon (released: false) waits for
//   an order update.
// - The first node is taken as reached at once when the robot stands within
//   start_tolerance_m (or its allowedDeviationXY, if larger) of it, as the
//   standard expects of a first node; otherwise it is driven to first.
// - A node without theta is approached along the edge that leads to it.
// - Same orderId: a lower orderUpdateId is refused (orderUpdateError), an
//   equal one is ignored (already known), a higher one must start at the
//   last base node (the stitching node) and extends the order.
// - A new orderId while the current order still has nodes to go is refused
//   (orderUpdateError); cancelOrder first.
// - Malformed messages (missing or mistyped fields) are refused with a
//   validationError, orders that are well formed but not drivable (wrong
//   sequenceIds, edges that do not join the nodes, no nodePosition, another
//   map) with an orderError; a base the planner cannot reach with a
//   noRouteError. Each error names the field in its errorDescription and
//   errorReferences. Errors stay in the state until the next accepted order.
// - Node and edge actions are not executed: each is reported FAILED.
// - Instant actions: cancelOrder, startPause, stopPause, stateRequest; any
//   other is reported FAILED with an error.

#include <nlohmann/json.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "navigation/session.h"

namespace doornav::server {

using nlohmann::json;

struct FleetIdentity {
  std::string manufacturer = "doornav";
  std::string serial_number = "sim-001";
  std::string map_id = "map";
};

struct Vda5050Options {
  // A first node this close to the robot counts as reached at once.
  double start_tolerance_m = 0.5;
  // Bounds on what the state carries: the latest refusals, and action
  // states (finished ones are dropped first once there are more).
  size_t max_errors = 16;
  size_t max_action_states = 64;
};

// What the session should do after a message: set a goal through `via`,
// cancel it, pause or resume. The bridge runs it on the session thread.
struct VehicleCommand {
  std::optional<Pose2> goal;
  std::vector<Pose2> via;
  bool cancel = false;
  std::optional<bool> pause;
  bool state_request = false;  // publish the state at once
};

class Vda5050Vehicle {
 public:
  explicit Vda5050Vehicle(FleetIdentity id, Vda5050Options options = {});

  const FleetIdentity& identity() const { return id_; }

  // An `order` message (its raw payload) against the latest snapshot.
  VehicleCommand OnOrder(const std::string& payload, const navigation::SessionSnapshot& s);
  // The session has taken the goal OnOrder asked for (snapshots from now on
  // show it).
  void OnPlanned();
  // An `instantActions` message.
  VehicleCommand OnInstantActions(const std::string& payload, const navigation::SessionSnapshot& s);
  // Refuses a message on `topic` unread (validationError), e.g. too large.
  void RefuseMessage(const std::string& topic, const std::string& why);
  // Follows the order's progress in a new snapshot (nodes reached, the goal
  // replaced over HTTP).
  void Track(const navigation::SessionSnapshot& s);

  // The messages, each validating against the official 2.1 schema. Before
  // any order came over MQTT, a goal set over HTTP shows as order
  // "goal-N" whose nodes are the plan's waypoints.
  json State(const navigation::SessionSnapshot& s, uint64_t header_id) const;
  json Visualization(const navigation::SessionSnapshot& s, uint64_t header_id) const;
  json Connection(const std::string& connection_state, uint64_t header_id) const;

  // State without what changes all the time (header, time, position,
  // velocity, door angles): a new one means the state must be published.
  std::string StateSignature(const navigation::SessionSnapshot& s) const;

 private:
  struct Node {
    std::string id;
    int sequence = 0;
    bool released = false;
    Pose2 pose;
    double allowed_deviation_m = 0.0;
    json raw;  // for nodeStates
  };
  struct Edge {
    std::string id;
    int sequence = 0;
    bool released = false;
    std::string start, end;
  };
  struct Error {
    std::string type, level, description;
    std::vector<std::pair<std::string, std::string>> references;
  };
  struct ActionState {
    std::string id, type, status, result;
  };

  // Parses and checks an order; throws OrderRefused.
  static void ParseActions(const json& list, const std::string& path, const std::string& where,
                           std::vector<ActionState>* actions);
  void ParseOrder(const json& j, std::vector<Node>* nodes, std::vector<Edge>* edges,
                  std::vector<ActionState>* actions) const;
  // The goal and subgoals for the released nodes not yet traversed (none
  // if the base is done).
  VehicleCommand Drive();
  // Index of the base's last node (the last released one).
  size_t LastBase() const;
  // Ends the order where the robot is (cancelled, or replaced over HTTP).
  void EndOrder();
  void Refuse(const std::string& type, const std::string& description,
              std::vector<std::pair<std::string, std::string>> references);
  bool Active() const;  // nodes or edges left to traverse
  void TrimActionStates();
  json StateLocked(const navigation::SessionSnapshot& s, uint64_t header_id) const;

  FleetIdentity id_;
  Vda5050Options options_;
  mutable std::mutex mutex_;
  std::string order_id_;
  int order_update_id_ = 0;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  size_t traversed_ = 0;    // nodes [0, traversed_) are behind the robot
  size_t driven_from_ = 0;  // node index the session's via[0] stands for
  std::optional<Pose2> goal_set_;
  bool awaiting_plan_ = false;
  std::vector<Error> errors_;
  std::vector<ActionState> action_states_;
};

}  // namespace doornav::server

#endif  // DOORNAV_SERVER_VDA5050_H_
