// The VDA 5050 vehicle (order and action rules on made-up snapshots) and the
// MQTT bridge against a real mosquitto broker started here on a free
// loopback port, in process and as `doornav serve` processes.

#include "server/mqtt_bridge.h"

#include <gtest/gtest.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "tests/test_util.h"

namespace doornav::server {
namespace {

using doornav::testing::SourcePath;
using doornav::testing::Spawn;
using doornav::testing::WaitExit;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------
// Messages

json Header(const std::string& serial = "sim-001") {
  return {{"headerId", 1},
          {"timestamp", "2026-12-12T12:00:00.000Z"},
          {"version", "2.1.0"},
          {"manufacturer", "doornav"},
          {"serialNumber", serial}};
}

struct NodeSpec {
  std::string id;
  double x, y;
  bool released = true;
};

// An order through `nodes` on map `map_id`, the edges joining them.
json Order(const std::string& order_id, int update_id, const std::vector<NodeSpec>& nodes,
           int first_sequence = 0, const std::string& map_id = "corridor",
           const std::string& serial = "sim-001") {
  json j = Header(serial);
  j["orderId"] = order_id;
  j["orderUpdateId"] = update_id;
  json jn = json::array(), je = json::array();
  for (size_t i = 0; i < nodes.size(); ++i) {
    const int seq = first_sequence + static_cast<int>(2 * i);
    jn.push_back({{"nodeId", nodes[i].id},
                  {"sequenceId", seq},
                  {"released", nodes[i].released},
                  {"actions", json::array()},
                  {"nodePosition", {{"x", nodes[i].x}, {"y", nodes[i].y}, {"mapId", map_id}}}});
    if (i > 0) {
      je.push_back({{"edgeId", "e" + nodes[i - 1].id + nodes[i].id},
                    {"sequenceId", seq - 1},
                    {"released", nodes[i].released},
                    {"startNodeId", nodes[i - 1].id},
                    {"endNodeId", nodes[i].id},
                    {"actions", json::array()}});
    }
  }
  j["nodes"] = jn;
  j["edges"] = je;
  return j;
}

json InstantAction(const std::string& type, const std::string& id, const std::string& serial = "sim-001") {
  json j = Header(serial);
  j["actions"] = {{{"actionId", id}, {"actionType", type}, {"blockingType", "HARD"}}};
  return j;
}

// The last error of `type` in a state, or null.
json FindError(const json& state, const std::string& type) {
  json found;
  for (const json& e : state["errors"]) {
    if (e["errorType"] == type) found = e;
  }
  return found;
}

std::string Reference(const json& error, const std::string& key) {
  for (const json& r : error["errorReferences"]) {
    if (r["referenceKey"] == key) return r["referenceValue"];
  }
  return "";
}

// ---------------------------------------------------------------------------
// The vehicle on its own

navigation::SessionSnapshot At(double x, double y) {
  navigation::SessionSnapshot s;
  s.estimate.pose = Pose2(x, y, 0.0);
  s.estimate.converged = true;
  s.estimate.cluster_weight = 1.0;
  return s;
}

class VehicleTest : public ::testing::Test {
 protected:
  VehicleTest() : vehicle_(FleetIdentity{"doornav", "sim-001", "corridor"}) {}
  json State() { return vehicle_.State(snap_, 1); }
  navigation::SessionSnapshot snap_ = At(1.0, 1.0);
  Vda5050Vehicle vehicle_;
};

TEST_F(VehicleTest, AcceptsAnOrderAndDrivesItsBaseSkippingTheNodeItStandsOn) {
  const auto c = vehicle_.OnOrder(
      Order("o1", 0, {{"n0", 1.0, 1.0}, {"n1", 2.5, 1.0}, {"n2", 4.0, 1.0}, {"n3", 6.0, 1.0, false}}).dump(),
      snap_);
  ASSERT_TRUE(c.goal);
  EXPECT_DOUBLE_EQ(c.goal->x, 4.0);  // the last released node
  ASSERT_EQ(c.via.size(), 1u);     // n0 is where the robot stands
  EXPECT_DOUBLE_EQ(c.via[0].x, 2.5);
  EXPECT_NEAR(c.goal->theta, 0.0, 1e-12);  // along the edge n1 -> n2
  const json st = State();
  EXPECT_EQ(st["orderId"], "o1");
  EXPECT_EQ(st["lastNodeId"], "n0");
  EXPECT_EQ(st["nodeStates"].size(), 3u);  // n1, n2 and the horizon n3
  EXPECT_EQ(st["nodeStates"][2]["released"], false);
  EXPECT_EQ(st["edgeStates"].size(), 3u);
  EXPECT_TRUE(st["errors"].empty()) << st["errors"];
}

TEST_F(VehicleTest, RefusesMalformedAndUndrivableOrdersNamingTheField) {
  struct Case {
    std::string payload, type, field;
  };
  json no_position = Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}});
  no_position["nodes"][1].erase("nodePosition");
  json bad_x = Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}});
  bad_x["nodes"][1]["nodePosition"]["x"] = "three";
  json bad_edge = Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}});
  bad_edge["edges"][0]["endNodeId"] = "n7";
  json odd_node = Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}}, 1);
  json no_nodes = Header();
  no_nodes["orderId"] = "o1";
  no_nodes["orderUpdateId"] = 0;
  no_nodes["edges"] = json::array();
  const std::vector<Case> cases = {
      {"{not json", "validationError", "payload"},
      {no_nodes.dump(), "validationError", "nodes"},
      {no_position.dump(), "orderError", "nodes[1].nodePosition"},
      {bad_x.dump(), "validationError", "nodes[1].nodePosition.x"},
      {bad_edge.dump(), "orderError", "edges[0].endNodeId"},
      {odd_node.dump(), "orderError", "nodes[0].sequenceId"},
      {Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}}, 0, "elsewhere").dump(), "orderError",
       "nodes[0].nodePosition.mapId"},
      {Order("o1", 0, {{"n0", 1, 1}}, 0, "corridor", "sim-002").dump(), "validationError", "serialNumber"},
  };
  for (const Case& k : cases) {
    const auto c = vehicle_.OnOrder(k.payload, snap_);
    EXPECT_FALSE(c.goal) << k.field;
    const json e = FindError(State(), k.type);
    ASSERT_FALSE(e.is_null()) << k.field << ": " << State()["errors"];
    EXPECT_EQ(Reference(e, "field"), k.field);
    EXPECT_NE(e["errorDescription"].get<std::string>().find(k.field), std::string::npos) << e;
  }
  EXPECT_EQ(State()["orderId"], "");  // nothing was taken
  // The next good order clears them.
  ASSERT_TRUE(vehicle_.OnOrder(Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}}).dump(), snap_).goal);
  EXPECT_TRUE(State()["errors"].empty());
}

TEST_F(VehicleTest, OrderUpdatesFollowTheStandard) {
  ASSERT_TRUE(vehicle_.OnOrder(Order("o1", 1, {{"n0", 1, 1}, {"n1", 3, 1}}).dump(), snap_).goal);
  vehicle_.OnPlanned();
  // The same update again: already known, ignored without an error.
  EXPECT_FALSE(vehicle_.OnOrder(Order("o1", 1, {{"n0", 1, 1}, {"n1", 3, 1}}).dump(), snap_).goal);
  EXPECT_TRUE(State()["errors"].empty());
  // An older update: refused.
  EXPECT_FALSE(vehicle_.OnOrder(Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}}).dump(), snap_).goal);
  EXPECT_EQ(Reference(FindError(State(), "orderUpdateError"), "field"), "orderUpdateId");
  // An update that does not start at the last base node: refused.
  EXPECT_FALSE(vehicle_.OnOrder(Order("o1", 2, {{"n0", 1, 1}, {"n5", 6, 1}}).dump(), snap_).goal);
  EXPECT_EQ(Reference(FindError(State(), "orderUpdateError"), "field"), "nodes[0]");
  // A new order while o1 runs: refused.
  EXPECT_FALSE(vehicle_.OnOrder(Order("o2", 0, {{"m0", 1, 1}, {"m1", 2, 1}}).dump(), snap_).goal);
  EXPECT_EQ(Reference(FindError(State(), "orderUpdateError"), "field"), "orderId");
  EXPECT_EQ(State()["orderId"], "o1");
  // A proper update: stitched at n1, extends the base to n2.
  const auto c = vehicle_.OnOrder(Order("o1", 3, {{"n1", 3, 1}, {"n2", 5, 1}}, 2).dump(), snap_);
  ASSERT_TRUE(c.goal);
  EXPECT_DOUBLE_EQ(c.goal->x, 5.0);
  ASSERT_EQ(c.via.size(), 1u);
  EXPECT_DOUBLE_EQ(c.via[0].x, 3.0);
  const json st = State();
  EXPECT_EQ(st["orderUpdateId"], 3);
  EXPECT_EQ(st["nodeStates"].size(), 2u);
  EXPECT_EQ(st["edgeStates"].size(), 2u);
  EXPECT_TRUE(st["errors"].empty());
}

TEST_F(VehicleTest, FollowsTheSessionThroughTheNodes) {
  const auto c = vehicle_.OnOrder(Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}, {"n2", 5, 1}}).dump(), snap_);
  vehicle_.OnPlanned();
  snap_.goal = c.goal;
  snap_.via = c.via;
  snap_.goal_status = navigation::GoalStatus::kDriving;
  vehicle_.Track(snap_);
  EXPECT_EQ(State()["lastNodeId"], "n0");
  snap_.via_reached = 1;
  vehicle_.Track(snap_);
  EXPECT_EQ(State()["lastNodeId"], "n1");
  EXPECT_EQ(State()["lastNodeSequenceId"], 2);
  EXPECT_EQ(State()["nodeStates"].size(), 1u);
  snap_.goal_status = navigation::GoalStatus::kReached;
  vehicle_.Track(snap_);
  const json st = State();
  EXPECT_EQ(st["lastNodeId"], "n2");
  EXPECT_TRUE(st["nodeStates"].empty());
  EXPECT_TRUE(st["edgeStates"].empty());
  // Finished: a new order is taken.
  EXPECT_TRUE(vehicle_.OnOrder(Order("o2", 0, {{"m0", 5, 1}, {"m1", 7, 1}}).dump(), snap_).goal);
}

TEST_F(VehicleTest, AGoalSetOverHttpEndsTheOrder) {
  const auto c = vehicle_.OnOrder(Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}}).dump(), snap_);
  vehicle_.OnPlanned();
  snap_.goal = Pose2(9.0, 1.0, 0.0);  // not the order's
  vehicle_.Track(snap_);
  EXPECT_TRUE(State()["nodeStates"].empty());
  EXPECT_TRUE(vehicle_.OnOrder(Order("o2", 0, {{"m0", 1, 1}, {"m1", 2, 1}}).dump(), snap_).goal);
}

TEST_F(VehicleTest, InstantActions) {
  auto c = vehicle_.OnInstantActions(InstantAction("cancelOrder", "a1").dump(), snap_);
  EXPECT_FALSE(c.cancel);
  json st = State();
  EXPECT_EQ(st["actionStates"][0]["actionStatus"], "FAILED");
  EXPECT_FALSE(FindError(st, "noOrderToCancel").is_null());

  vehicle_.OnOrder(Order("o1", 0, {{"n0", 1, 1}, {"n1", 3, 1}}).dump(), snap_);
  vehicle_.OnPlanned();
  EXPECT_TRUE(vehicle_.OnInstantActions(InstantAction("startPause", "a2").dump(), snap_).pause.value_or(false));
  EXPECT_FALSE(vehicle_.OnInstantActions(InstantAction("stopPause", "a3").dump(), snap_).pause.value_or(true));
  EXPECT_TRUE(vehicle_.OnInstantActions(InstantAction("stateRequest", "a4").dump(), snap_).state_request);
  c = vehicle_.OnInstantActions(InstantAction("cancelOrder", "a5").dump(), snap_);
  EXPECT_TRUE(c.cancel);
  st = State();
  EXPECT_TRUE(st["nodeStates"].empty());
  EXPECT_EQ(st["orderId"], "o1");  // the cancelled order's id stays
  ASSERT_EQ(st["actionStates"].size(), 4u);  // kept until a new order
  for (const json& a : st["actionStates"]) EXPECT_EQ(a["actionStatus"], "FINISHED") << a;

  vehicle_.OnInstantActions(InstantAction("liftFork", "a6").dump(), snap_);
  st = State();
  EXPECT_EQ(st["actionStates"].back()["actionStatus"], "FAILED");
  EXPECT_FALSE(FindError(st, "unsupportedAction").is_null());
  json bad = Header();
  bad["actions"] = {{{"actionType", "stateRequest"}, {"blockingType", "NONE"}}};
  vehicle_.OnInstantActions(bad.dump(), snap_);
  EXPECT_EQ(Reference(FindError(State(), "validationError"), "field"), "actions[0].actionId");
}

TEST_F(VehicleTest, AMasterSendingBadMessagesDoesNotGrowTheStateWithoutBound) {
  for (int i = 0; i < 1000; ++i) {
    vehicle_.OnOrder("{bad", snap_);
    vehicle_.OnInstantActions(InstantAction("stateRequest", "s" + std::to_string(i)).dump(), snap_);
  }
  const json st = State();
  EXPECT_EQ(st["errors"].size(), Vda5050Options{}.max_errors);
  EXPECT_EQ(st["actionStates"].size(), Vda5050Options{}.max_action_states);
  EXPECT_EQ(st["actionStates"].back()["actionId"], "s999");  // the latest are kept
}

TEST(MqttAddressTest, ParsesHostAndPortAndNamesBadValues) {
  const MqttOptions o = ParseMqttAddress("broker.local:1884");
  EXPECT_EQ(o.host, "broker.local");
  EXPECT_EQ(o.port, 1884);
  for (const char* bad : {"broker", ":1883", "broker:", "broker:http", "broker:0", "broker:70000"}) {
    try {
      ParseMqttAddress(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--mqtt"), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------------------
// A real broker

int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

bool PortOpen(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
  close(fd);
  return ok;
}

void Reap(pid_t pid, int sig) {
  if (pid <= 0) return;
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
}

// mosquitto on a free loopback port, stopped and started at will.
class Broker {
 public:
  Broker() : port_(FreePort()) {
    dir_ = std::filesystem::temp_directory_path() / ("doornav_broker_" + std::to_string(getpid()) + "_" +
                                                     std::to_string(port_));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "mosquitto.conf") << "listener " << port_ << " 127.0.0.1\nallow_anonymous true\n";
  }
  ~Broker() {
    Stop();
    std::filesystem::remove_all(dir_);
  }
  bool Start() {
    const std::string log = (dir_ / "mosquitto.log").string();
    pid_ = Spawn({"mosquitto", "-c", (dir_ / "mosquitto.conf").string()}, log, log);
    for (int i = 0; i < 200; ++i) {
      if (PortOpen(port_)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    return false;
  }
  void Stop() {
    Reap(pid_, SIGTERM);
    pid_ = -1;
  }
  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  int port_;
  pid_t pid_ = -1;
  std::filesystem::path dir_;
};

// A fleet manager's view: subscribes to uagv/v2/# and publishes orders.
class Probe {
 public:
  struct Message {
    std::string topic;
    json body;
    bool retained;
    Clock::time_point at;
  };
  explicit Probe(int port) {
    mosquitto_lib_init();
    m_ = mosquitto_new(nullptr, true, this);
    mosquitto_connect_callback_set(m_, [](mosquitto* m, void*, int rc) {
      if (rc == 0) mosquitto_subscribe(m, nullptr, "uagv/v2/#", 1);
    });
    mosquitto_message_callback_set(m_, [](mosquitto*, void* self, const mosquitto_message* msg) {
      auto* p = static_cast<Probe*>(self);
      json body = json::parse(std::string(static_cast<const char*>(msg->payload),
                                          static_cast<size_t>(msg->payloadlen)),
                              nullptr, false);
      std::lock_guard<std::mutex> lock(p->mutex_);
      p->messages_.push_back({msg->topic, body, msg->retain, Clock::now()});
    });
    mosquitto_reconnect_delay_set(m_, 1, 1, false);
    mosquitto_connect_async(m_, "127.0.0.1", port, 10);
    mosquitto_loop_start(m_);
  }
  ~Probe() {
    mosquitto_disconnect(m_);
    mosquitto_loop_stop(m_, false);
    mosquitto_destroy(m_);
  }
  void Publish(const std::string& topic, const json& body) {
    const std::string s = body.dump();
    mosquitto_publish(m_, nullptr, topic.c_str(), static_cast<int>(s.size()), s.data(), 1, false);
  }
  // Waits up to `timeout_s` for a message on `topic` that satisfies `pred`,
  // looking at messages from index `from` on; returns its index or -1.
  int WaitFor(const std::string& topic, const std::function<bool(const json&)>& pred, double timeout_s,
              size_t from = 0) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (size_t i = from; i < messages_.size(); ++i) {
          if (messages_[i].topic == topic && pred(messages_[i].body)) return static_cast<int>(i);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  std::vector<Message> Messages() {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  size_t Count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_.size();
  }

 private:
  mosquitto* m_;
  std::mutex mutex_;
  std::vector<Message> messages_;
};

std::string TopicOf(const std::string& serial, const std::string& leaf) {
  return "uagv/v2/doornav/" + serial + "/" + leaf;
}

auto ConnectionIs(const std::string& state) {
  return [state](const json& j) { return j.value("connectionState", "") == state; };
}

// Validates every message on `leaf` against the official schema.
void ExpectSchemaValid(const std::vector<Probe::Message>& messages, const std::string& leaf,
                       const std::string& schema_name) {
  const std::string schema = std::string(DOORNAV_SHARED_DATA_DIR) + "/vda5050-2.1.0/" + schema_name;
  if (!std::ifstream(schema)) {
    std::printf("shared data not present: %s not validated\n", leaf.c_str());
    return;
  }
  const std::string out = ::testing::TempDir() + "doornav_mqtt_" + leaf + "_" + std::to_string(getpid()) + ".jsonl";
  size_t n = 0;
  {
    std::ofstream f(out);
    for (const Probe::Message& m : messages) {
      if (m.topic.size() > leaf.size() && m.topic.substr(m.topic.size() - leaf.size() - 1) == "/" + leaf) {
        f << m.body.dump() << "\n";
        ++n;
      }
    }
  }
  EXPECT_GT(n, 0u) << leaf;
  const std::string cmd = "python3 " + SourcePath("tests/server/validate_vda5050.py") + " " + schema + " " + out;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << leaf;
  std::filesystem::remove(out);
}

// A session with its bridge in this process.
class MqttTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v mosquitto >/dev/null") != 0) {
      FAIL() << "mosquitto is missing (scripts/setup.sh installs it)";
    }
    scenario_ = LoadScenario(SourcePath("maps/corridor-partial.scenario.json"));
    map_ = LoadRosMap(scenario_.map_file);
  }
  void StartVehicle(MqttOptions mo = {}) {
    navigation::SessionOptions o;
    o.particles = 1000;
    auto session = std::make_unique<navigation::Session>(scenario_, map_.grid, o, 1);
    runner_ = std::make_unique<SessionRunner>(std::move(session), 4.0);
    vehicle_ = std::make_shared<Vda5050Vehicle>(FleetIdentity{"doornav", "sim-001", "corridor"});
    mo.host = "127.0.0.1";
    mo.port = broker_.port();
    mo.reconnect_max_s = 1;
    bridge_ = std::make_unique<MqttBridge>(*runner_, vehicle_, mo);
    runner_->Start();
    bridge_->Start();
  }
  void TearDown() override {
    if (bridge_) bridge_->Stop();
    if (runner_) runner_->Stop();
  }
  std::string Topic(const std::string& leaf) const { return TopicOf("sim-001", leaf); }

  Broker broker_;
  Scenario scenario_;
  RosMap map_;
  std::unique_ptr<SessionRunner> runner_;
  std::shared_ptr<Vda5050Vehicle> vehicle_;
  std::unique_ptr<MqttBridge> bridge_;
};

TEST_F(MqttTest, DrivesAnOrderToItsLastNodeAndEveryMessageValidates) {
  ASSERT_TRUE(broker_.Start());
  Probe probe(broker_.port());
  StartVehicle();
  ASSERT_GE(probe.WaitFor(Topic("connection"), ConnectionIs("ONLINE"), 10), 0);
  probe.Publish(Topic("order"), Order("o1", 0, {{"n0", 1.0, 1.0}, {"n1", 2.5, 1.0}, {"n2", 4.0, 1.0}}));
  const int passed = probe.WaitFor(Topic("state"), [](const json& s) { return s["lastNodeId"] == "n1"; }, 60);
  ASSERT_GE(passed, 0);
  const int done = probe.WaitFor(
      Topic("state"), [](const json& s) { return s["lastNodeId"] == "n2" && s["nodeStates"].empty(); }, 60);
  ASSERT_GE(done, 0);
  const json last = probe.Messages()[static_cast<size_t>(done)].body;
  EXPECT_EQ(last["orderId"], "o1");
  EXPECT_EQ(last["lastNodeSequenceId"], 4);
  EXPECT_NEAR(last["agvPosition"]["x"].get<double>(), 4.0, 0.3);
  EXPECT_NEAR(last["agvPosition"]["y"].get<double>(), 1.0, 0.3);
  // One door entry per door, so a dashboard shows them.
  EXPECT_EQ(last["information"].size(), scenario_.doors.size());
  EXPECT_EQ(last["information"][0]["infoType"], "doorState");
  // Visualization at ~10 Hz while it drove.
  const auto all = probe.Messages();
  int vis = 0;
  for (const auto& m : all) vis += m.topic == Topic("visualization");
  EXPECT_GT(vis, 10);
  // headerIds count up by one per topic.
  uint64_t prev = 0;
  for (const auto& m : all) {
    if (m.topic != Topic("state")) continue;
    if (prev > 0) {
      EXPECT_EQ(m.body["headerId"].get<uint64_t>(), prev + 1);
    }
    prev = m.body["headerId"].get<uint64_t>();
  }
  ExpectSchemaValid(all, "state", "state.schema");
  ExpectSchemaValid(all, "visualization", "visualization.schema");
}

TEST_F(MqttTest, RefusesABadOrderInItsState) {
  ASSERT_TRUE(broker_.Start());
  Probe probe(broker_.port());
  StartVehicle();
  ASSERT_GE(probe.WaitFor(Topic("connection"), ConnectionIs("ONLINE"), 10), 0);
  json bad = Order("o1", 0, {{"n0", 1.0, 1.0}, {"n1", 2.5, 1.0}});
  bad["nodes"][1].erase("nodePosition");
  probe.Publish(Topic("order"), bad);
  const int i = probe.WaitFor(Topic("state"), [](const json& s) { return !FindError(s, "orderError").is_null(); }, 10);
  ASSERT_GE(i, 0);
  const json st = probe.Messages()[static_cast<size_t>(i)].body;
  EXPECT_EQ(Reference(FindError(st, "orderError"), "field"), "nodes[1].nodePosition");
  EXPECT_EQ(st["orderId"], "");
  EXPECT_TRUE(st["nodeStates"].empty());
  // An order too large to read is refused unread.
  json huge = Order("o2", 0, {{"n0", 1.0, 1.0}, {"n1", 2.5, 1.0}});
  huge["nodes"][0]["nodeDescription"] = std::string(2 << 20, 'x');
  probe.Publish(Topic("order"), huge);
  const int j = probe.WaitFor(Topic("state"), [](const json& s) {
    const json e = FindError(s, "validationError");
    return !e.is_null() && e["errorDescription"].get<std::string>().find("bytes, more than") != std::string::npos;
  }, 10);
  ASSERT_GE(j, 0);
  EXPECT_EQ(probe.Messages()[static_cast<size_t>(j)].body["orderId"], "");
  ExpectSchemaValid(probe.Messages(), "state", "state.schema");
}

TEST_F(MqttTest, PausesResumesAndCancels) {
  ASSERT_TRUE(broker_.Start());
  Probe probe(broker_.port());
  StartVehicle();
  ASSERT_GE(probe.WaitFor(Topic("connection"), ConnectionIs("ONLINE"), 10), 0);
  probe.Publish(Topic("order"), Order("o1", 0, {{"n0", 1.0, 1.0}, {"n1", 6.0, 1.0}}));
  ASSERT_GE(probe.WaitFor(Topic("visualization"), [](const json& s) { return s["agvPosition"]["x"] > 1.5; }, 60), 0);
  probe.Publish(Topic("instantActions"), InstantAction("startPause", "p1"));
  const int paused = probe.WaitFor(Topic("state"), [](const json& s) { return s["paused"] == true; }, 10);
  ASSERT_GE(paused, 0);
  // Stands still while paused: two positions half a second apart agree.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double x0 = runner_->Latest()->snapshot->true_pose.x;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_NEAR(runner_->Latest()->snapshot->true_pose.x, x0, 1e-6);
  probe.Publish(Topic("instantActions"), InstantAction("stopPause", "p2"));
  ASSERT_GE(probe.WaitFor(Topic("state"), [](const json& s) { return s["paused"] == false && s["driving"] == true; }, 10), 0);
  probe.Publish(Topic("instantActions"), InstantAction("cancelOrder", "c1"));
  const int cancelled = probe.WaitFor(Topic("state"), [](const json& s) {
    for (const json& a : s["actionStates"]) {
      if (a["actionId"] == "c1" && a["actionStatus"] == "FINISHED") return s["nodeStates"].empty();
    }
    return false;
  }, 10);
  ASSERT_GE(cancelled, 0);
  EXPECT_GE(probe.WaitFor(Topic("state"), [](const json& s) { return s["driving"] == false; }, 10,
                          static_cast<size_t>(cancelled)), 0);
  EXPECT_LT(runner_->Latest()->snapshot->true_pose.x, 5.0);  // stopped short of n1
  // A stateRequest is answered with a state.
  const size_t before = probe.Count();
  probe.Publish(Topic("instantActions"), InstantAction("stateRequest", "s1"));
  EXPECT_GE(probe.WaitFor(Topic("state"), [](const json& s) {
    for (const json& a : s["actionStates"]) {
      if (a["actionId"] == "s1") return true;
    }
    return false;
  }, 10, before), 0);
  ExpectSchemaValid(probe.Messages(), "state", "state.schema");
}

TEST_F(MqttTest, StateIsRepublishedAtTheIntervalWhenNothingChanges) {
  ASSERT_TRUE(broker_.Start());
  Probe probe(broker_.port());
  MqttOptions mo;
  mo.state_interval_s = 0.5;  // VDA 5050 asks for at least every 30 s; shortened to test it
  StartVehicle(mo);
  ASSERT_GE(probe.WaitFor(Topic("connection"), ConnectionIs("ONLINE"), 10), 0);
  // Idle after the warm-up turn: no order, nothing moving.
  ASSERT_GE(probe.WaitFor(Topic("state"), [](const json& s) { return s["driving"] == false; }, 30), 0);
  const size_t from = probe.Count();
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));
  int in_window = 0;
  double max_gap_s = 0.0;
  const auto msgs = probe.Messages();
  Clock::time_point prev{};
  for (size_t i = from; i < msgs.size(); ++i) {
    if (msgs[i].topic != Topic("state")) continue;
    if (prev != Clock::time_point{}) {
      max_gap_s = std::max(max_gap_s, std::chrono::duration<double>(msgs[i].at - prev).count());
    }
    prev = msgs[i].at;
    ++in_window;
  }
  EXPECT_GE(in_window, 4);
  EXPECT_LT(max_gap_s, 1.0);
}

TEST_F(MqttTest, StartsBeforeTheBrokerAndSurvivesItsRestart) {
  StartVehicle();  // no broker yet: keeps retrying, the session runs
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_FALSE(bridge_->connected());
  const uint64_t steps0 = runner_->steps();
  EXPECT_GT(steps0, 0u);
  ASSERT_TRUE(broker_.Start());
  auto probe = std::make_unique<Probe>(broker_.port());
  ASSERT_GE(probe->WaitFor(Topic("connection"), ConnectionIs("ONLINE"), 20), 0);
  ASSERT_GE(probe->WaitFor(Topic("state"), [](const json&) { return true; }, 10), 0);

  probe.reset();
  broker_.Stop();
  const uint64_t steps1 = runner_->steps();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_FALSE(bridge_->connected());
  EXPECT_GT(runner_->steps(), steps1 + 10);  // the session never waited on the broker
  ASSERT_TRUE(broker_.Start());
  probe = std::make_unique<Probe>(broker_.port());
  // Reconnected: connection and state published again.
  ASSERT_GE(probe->WaitFor(Topic("connection"), ConnectionIs("ONLINE"), 20), 0);
  ASSERT_GE(probe->WaitFor(Topic("state"), [](const json&) { return true; }, 10), 0);
  EXPECT_TRUE(bridge_->connected());
}

// ---------------------------------------------------------------------------
// `doornav serve --mqtt` processes

class MqttProcessTest : public doornav::testing::TempDirTest {
 protected:
  pid_t Serve(const std::string& serial) {
    return Spawn({DOORNAV_BINARY, "serve", "--port", "0", "--mqtt", broker_.address(), "--serial", serial,
                  "--speed", "4", "--particles", "800", "--log-level", "warn"},
                 Path("serve_" + serial + ".log"), Path("serve_" + serial + ".log"));
  }
  void TearDown() override {
    for (pid_t p : pids_) Reap(p, SIGKILL);
    TempDirTest::TearDown();
  }
  Broker broker_;
  std::vector<pid_t> pids_;
};

TEST_F(MqttProcessTest, OnlineRetainedThenLastWillWhenKilled) {
  ASSERT_TRUE(broker_.Start());
  pids_.push_back(Serve("will-1"));
  {
    Probe probe(broker_.port());
    ASSERT_GE(probe.WaitFor(TopicOf("will-1", "connection"), ConnectionIs("ONLINE"), 20), 0);
  }
  // A subscriber that arrives later still sees ONLINE: it is retained.
  Probe late(broker_.port());
  const int online = late.WaitFor(TopicOf("will-1", "connection"), ConnectionIs("ONLINE"), 10);
  ASSERT_GE(online, 0);
  EXPECT_TRUE(late.Messages()[static_cast<size_t>(online)].retained);
  ASSERT_GE(late.WaitFor(TopicOf("will-1", "visualization"), [](const json&) { return true; }, 10), 0);
  kill(pids_[0], SIGKILL);
  EXPECT_GE(late.WaitFor(TopicOf("will-1", "connection"), ConnectionIs("CONNECTIONBROKEN"), 20), 0);
  ExpectSchemaValid(late.Messages(), "visualization", "visualization.schema");
}

TEST_F(MqttProcessTest, OfflineOnACleanStop) {
  ASSERT_TRUE(broker_.Start());
  Probe probe(broker_.port());
  pids_.push_back(Serve("clean-1"));
  ASSERT_GE(probe.WaitFor(TopicOf("clean-1", "connection"), ConnectionIs("ONLINE"), 20), 0);
  kill(pids_[0], SIGTERM);
  int status = 0;
  const bool exited = WaitExit(pids_[0], &status, 30);
  pids_.clear();
  ASSERT_TRUE(exited) << "serve did not stop within 30 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_GE(probe.WaitFor(TopicOf("clean-1", "connection"), ConnectionIs("OFFLINE"), 10), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_LT(probe.WaitFor(TopicOf("clean-1", "connection"), ConnectionIs("CONNECTIONBROKEN"), 0.1), 0);
}

TEST_F(MqttProcessTest, ThreeRobotsDrivenThroughOneBroker) {
  ASSERT_TRUE(broker_.Start());
  Probe probe(broker_.port());
  const std::vector<std::string> serials = {"r1", "r2", "r3"};
  for (const std::string& s : serials) pids_.push_back(Serve(s));
  for (const std::string& s : serials) {
    ASSERT_GE(probe.WaitFor(TopicOf(s, "connection"), ConnectionIs("ONLINE"), 20), 0) << s;
  }
  // Each its own order, to a different end.
  const double ends[] = {3.0, 4.0, 5.0};
  for (size_t k = 0; k < serials.size(); ++k) {
    probe.Publish(TopicOf(serials[k], "order"),
                  Order("o-" + serials[k], 0, {{"a", 1.0, 1.0}, {"b", ends[k], 1.0}}, 0, "corridor", serials[k]));
  }
  for (size_t k = 0; k < serials.size(); ++k) {
    const int i = probe.WaitFor(TopicOf(serials[k], "state"), [&](const json& s) {
      return s["orderId"] == "o-" + serials[k] && s["lastNodeId"] == "b" && s["nodeStates"].empty();
    }, 90);
    ASSERT_GE(i, 0) << serials[k];
    const json st = probe.Messages()[static_cast<size_t>(i)].body;
    EXPECT_EQ(st["serialNumber"], serials[k]);
    EXPECT_NEAR(st["agvPosition"]["x"].get<double>(), ends[k], 0.3) << serials[k];
  }
  ExpectSchemaValid(probe.Messages(), "state", "state.schema");
}

}  // namespace
}  // namespace doornav::server
