// A real server on an ephemeral loopback port, driven by a real HTTP client.

#include "server/http_server.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <future>
#include <thread>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "tests/test_util.h"

namespace doornav::server {
namespace {

using doornav::testing::SourcePath;

class ServerTest : public ::testing::Test {
 protected:
  void Start(const std::string& scenario_name, const std::string& token = "",
             const std::function<void(navigation::SessionOptions*)>& tune = {}) {
    scenario_ = LoadScenario(SourcePath("maps/" + scenario_name + ".scenario.json"));
    map_ = LoadRosMap(scenario_.map_file);
    navigation::SessionOptions o;
    o.particles = 1000;
    if (tune) tune(&o);
    auto session = std::make_unique<navigation::Session>(scenario_, map_.grid, o, 1);
    const localization::LikelihoodField& field = session->filter().field();
    runner_ = std::make_unique<SessionRunner>(std::move(session), 4.0);
    ServerOptions so = server_options_;
    so.bind = "127.0.0.1";
    so.port = 0;
    so.token = token;
    so.web_dir = SourcePath("web");
    http_ = std::make_unique<HttpServer>(*runner_, map_.grid, field, so);
    ASSERT_TRUE(http_->Bind()) << http_->error();
    runner_->Start();
    thread_ = std::thread([this] { http_->Listen(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", http_->port());
    client_->set_read_timeout(20, 0);
    for (int i = 0; i < 100 && !client_->Get("/api/health"); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void TearDown() override {
    if (http_) http_->Stop();
    if (thread_.joinable()) thread_.join();
    if (runner_) runner_->Stop();
  }
  nlohmann::json GetJson(const std::string& path, int expect = 200) {
    auto r = client_->Get(path.c_str());
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, expect) << path << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << path;
    return nlohmann::json::parse(r->body);
  }
  httplib::Result Post(const std::string& path, const std::string& body,
                       const httplib::Headers& headers = {}) {
    return client_->Post(path.c_str(), headers, body, "application/json");
  }
  void ExpectError(const httplib::Result& r, int status, const std::string& code) {
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, status) << r->body;
    const auto j = nlohmann::json::parse(r->body);
    EXPECT_EQ(j["error"]["code"], code) << r->body;
    EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
  }

  ServerOptions server_options_;  // tests may change it before Start()
  Scenario scenario_;
  RosMap map_;
  std::unique_ptr<SessionRunner> runner_;
  std::unique_ptr<HttpServer> http_;
  std::unique_ptr<httplib::Client> client_;
  std::thread thread_;
};

TEST_F(ServerTest, EveryGetRouteAnswers) {
  Start("corridor-partial");
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");
  const auto state = GetJson("/api/state");
  EXPECT_EQ(state["doors"].size(), 10u);
  EXPECT_TRUE(state.contains("pose"));
  EXPECT_TRUE(state.contains("path"));
  const auto map = GetJson("/api/map");
  EXPECT_EQ(map["width"], map_.grid.width());
  EXPECT_DOUBLE_EQ(map["resolution"].get<double>(), 0.05);
  const auto doors = GetJson("/api/doors")["doors"];
  ASSERT_EQ(doors.size(), 10u);
  for (const auto& d : doors) {
    EXPECT_TRUE(d["state"] == "closed" || d["state"] == "partial" || d["state"] == "open");
    EXPECT_TRUE(d["angle_std"].is_number());
  }
  const auto pose = GetJson("/api/pose");
  EXPECT_EQ(pose["covariance"].size(), 3u);
  EXPECT_TRUE(pose["converged"].is_boolean());
  const auto particles = GetJson("/api/particles?max=50");
  EXPECT_LE(particles["particles"].size(), 50u);
  EXPECT_GT(particles["count"].get<int>(), 50);
  GetJson("/api/particles?max=zero", 400);
  const std::string status = GetJson("/api/path")["status"];
  EXPECT_TRUE(status == "warmup" || status == "idle") << status;
  for (const char* png : {"/api/map.png", "/api/map.png?doors=1", "/api/map.png?likelihood=1"}) {
    auto r = client_->Get(png);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
    EXPECT_EQ(r->body.substr(1, 3), "PNG");
    EXPECT_GT(r->body.size(), 5000u);
  }
  auto index = client_->Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("<html"), std::string::npos);
  auto escape = client_->Get("/../CMakeLists.txt");
  ASSERT_TRUE(escape);
  EXPECT_NE(escape->status, 200);
  auto metrics = client_->Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_NE(metrics->body.find("doornav_filter_update_seconds"), std::string::npos);
  EXPECT_NE(metrics->body.find("doornav_http_requests_total{route=\"/api/state\",status=\"200\"}"),
            std::string::npos);
  const auto rmf = GetJson("/api/fleet/rmf/doors");
  ASSERT_EQ(rmf.size(), 10u);
  for (const auto& d : rmf) {
    const int mode = d["current_mode"]["value"];
    EXPECT_TRUE(mode == 0 || mode == 1 || mode == 2 || mode == 4);
    EXPECT_TRUE(d["door_time"].contains("sec"));
  }
  const auto vda = GetJson("/api/fleet/vda5050/state");
  EXPECT_EQ(vda["version"], "2.1.0");
  EXPECT_TRUE(vda["agvPosition"].contains("localizationScore"));
  ExpectError(client_->Get("/api/no/such/route"), 404, "not_found");
}

TEST_F(ServerTest, GoalsAndTheirErrors) {
  Start("corridor-closed");
  ExpectError(Post("/api/goal", "{not json"), 400, "bad_json");
  ExpectError(Post("/api/goal", R"({"goal": "here"})"), 400, "bad_request");
  ExpectError(Post("/api/goal", R"({"goal": [1, 2, 3], "via": 4})"), 400, "bad_request");
  ExpectError(Post("/api/goal", R"({"target": [1, 2, 3]})"), 400, "bad_request");
  ExpectError(Post("/api/goal", R"({"goal": [100, 1, 0]})"), 422, "invalid_goal");
  ExpectError(Post("/api/goal", R"({"goal": [-0.05, 1, 0]})"), 422, "invalid_goal");  // in the end wall
  ExpectError(Post("/api/goal", R"({"goal": [3.4, -2, 0]})"), 409, "blocked_by_door");  // behind closed d1
  ExpectError(Post("/api/goal", std::string(1100000, ' ')), 413, "payload_too_large");
  // A good goal: a plan comes back and the session drives it.
  auto r = Post("/api/goal", R"({"goal": [8.0, 1.0, 0.0], "via": [[5.0, 1.4, 0.0]]})");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto plan = nlohmann::json::parse(r->body)["plan"];
  EXPECT_EQ(plan["status"], "success");
  EXPECT_GT(plan["path_length_m"].get<double>(), 7.0);
  const auto path = GetJson("/api/path");
  EXPECT_FALSE(path["waypoints"].empty());
  EXPECT_EQ(path["via"].size(), 1u);
  // The server keeps serving after all of that.
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");
}

TEST_F(ServerTest, DoorCommandsMoveTheTrueDoorAndTheEstimateFollows) {
  Start("room-two-doors");
  ExpectError(Post("/api/doors/d99", R"({"angle": 1.0})"), 404, "unknown_door");
  ExpectError(Post("/api/doors/left", R"({"angle": "wide"})"), 400, "bad_request");
  ExpectError(Post("/api/doors/left", R"(nope)"), 400, "bad_json");
  // The robot stands 3 m west of the closed right door, whose leaf it sees
  // through the doorway once open. Open it: within a few (4x fast) seconds
  // the true door is there and the estimate has followed, robot standing.
  auto r = Post("/api/doors/right", R"({"angle": -1.2})");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  double est = 0, truth = 0;
  for (int i = 0; i < 60; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto doors = GetJson("/api/doors")["doors"];
    ASSERT_EQ(doors.size(), 2u);
    est = doors[1]["angle"];
    truth = doors[1]["true_angle"];
    if (std::abs(est + 1.2) < 0.1) break;
  }
  EXPECT_NEAR(truth, -1.2, 1e-6);
  EXPECT_NEAR(est, -1.2, 0.1);
}

TEST_F(ServerTest, TokenGuardsEveryPost) {
  Start("corridor-closed", "s3cret");
  ExpectError(Post("/api/goal", R"({"goal": [8, 1, 0]})"), 401, "unauthorized");
  ExpectError(Post("/api/doors/d1", R"({"angle": -1})", {{"Authorization", "Bearer wrong"}}), 401,
              "unauthorized");
  auto ok = Post("/api/doors/d1", R"({"angle": -1})", {{"Authorization", "Bearer s3cret"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");  // GETs stay open
}

TEST_F(ServerTest, EventsStreamStateUpdates) {
  Start("corridor-partial");
  httplib::Client sse("127.0.0.1", http_->port());
  sse.set_read_timeout(5, 0);
  int events = 0;
  std::string buffer;
  uint64_t last_id = 0;
  bool increasing = true;
  sse.Get("/api/events", [&](const char* data, size_t n) {
    buffer.append(data, n);
    size_t pos;
    while ((pos = buffer.find("\n\n")) != std::string::npos) {
      const std::string msg = buffer.substr(0, pos);
      buffer.erase(0, pos + 2);
      if (msg.rfind("event: state", 0) == 0) {
        ++events;
        const size_t id = msg.find("id: ");
        const uint64_t seq = std::stoull(msg.substr(id + 4));
        increasing &= seq > last_id;
        last_id = seq;
        const size_t d = msg.find("data: ");
        EXPECT_TRUE(nlohmann::json::parse(msg.substr(d + 6)).contains("doors"));
      }
    }
    return events < 5;  // then hang up
  });
  EXPECT_EQ(events, 5);
  EXPECT_TRUE(increasing);
  // The client went away: the server still serves.
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");
}

TEST_F(ServerTest, OpenApiDescribesEveryRouteAndEachAnswers) {
  Start("corridor-partial");
  const auto spec = GetJson("/api/openapi.json");
  EXPECT_EQ(spec["openapi"], "3.0.3");
  int checked = 0;
  for (auto it = spec["paths"].begin(); it != spec["paths"].end(); ++it) {
    std::string path = it.key();
    for (auto op = it.value().begin(); op != it.value().end(); ++op) {
      const auto& responses = op.value()["responses"];
      if (op.key() == "get") {
        if (path == "/api/events") continue;  // a stream; EventsStreamStateUpdates covers it
        auto r = client_->Get(path.c_str());
        ASSERT_TRUE(r) << path;
        EXPECT_EQ(r->status, 200) << path;
        const std::string type = responses["200"]["content"].begin().key();
        EXPECT_EQ(r->get_header_value("Content-Type").rfind(type, 0), 0u) << path << " " << type;
        if (type == "application/json") {
          const auto body = nlohmann::json::parse(r->body);
          const auto& schema = responses["200"]["content"]["application/json"]["schema"];
          if (schema.contains("required")) {
            for (const auto& key : schema["required"]) EXPECT_TRUE(body.contains(key)) << path << " " << key;
          }
        }
      } else {
        // POSTs: an empty JSON object is a documented 400.
        if (path == "/api/doors/{id}") path = "/api/doors/d1";
        auto r = Post(path, "{}");
        ASSERT_TRUE(r) << path;
        EXPECT_TRUE(responses.contains(std::to_string(r->status))) << path << " " << r->status;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 15);
}

TEST_F(ServerTest, Vda5050StateValidatesAgainstTheOfficialSchema) {
  const std::string schema = std::string(DOORNAV_SHARED_DATA_DIR) + "/vda5050-2.1.0/state.schema";
  if (!std::ifstream(schema)) GTEST_SKIP() << "shared data not present";
  if (std::system("python3 -c 'import jsonschema' 2>/dev/null") != 0) {
    FAIL() << "python3-jsonschema is missing (scripts/setup.sh installs it)";
  }
  Start("room-two-doors");
  auto r = Post("/api/goal", R"({"goal": [1.0, 1.0, 3.14], "via": [[8.5, 5.5, 1.57]]})");
  ASSERT_TRUE(r);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string out = ::testing::TempDir() + "doornav_vda_state.json";
  std::ofstream(out) << client_->Get("/api/fleet/vda5050/state")->body;
  const std::string cmd = "python3 " + SourcePath("tests/server/validate_vda5050.py") + " " + schema + " " + out;
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST_F(ServerTest, APlannerTimeoutIsAnsweredAndTheServerKeepsServing) {
  // A planner with no time at all (RRT-Connect checks its budget before
  // its first sample): every leg that is not a straight line times out, and
  // these goals lie behind walls.
  Start("room-two-doors", "", [](navigation::SessionOptions* o) {
    o->warmup_turn_rad = 0.0;
    o->planner.planner = "rrtconnect";
    o->planner.time_budget_s = 1e-9;
  });
  ExpectError(Post("/api/goal", R"({"goal": [8.5, 5.5, 1.57]})"), 503, "planner_timeout");
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");
  EXPECT_EQ(GetJson("/api/path")["status"], "failed");
  // And again: the session still takes commands.
  ExpectError(Post("/api/goal", R"({"goal": [3.0, 5.5, 1.57]})"), 503, "planner_timeout");
  auto door = Post("/api/doors/left", R"({"angle": 0.3})");
  ASSERT_TRUE(door);
  EXPECT_EQ(door->status, 200);
}

TEST_F(ServerTest, ASessionThatEndsLeavesTheServerAnsweringReads) {
  Start("corridor-partial");
  // An SSE client is connected when the session ends: its stream ends.
  httplib::Client sse("127.0.0.1", http_->port());
  sse.set_read_timeout(10, 0);
  std::atomic<int> events{0};
  std::thread reader([&] {
    sse.Get("/api/events", [&](const char* data, size_t n) {
      if (std::string(data, n).find("event: state") != std::string::npos) ++events;
      return true;
    });
  });
  for (int i = 0; i < 100 && events == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GT(events.load(), 0);
  const auto t0 = std::chrono::steady_clock::now();
  runner_->Stop();
  reader.join();  // returns once the server closed the stream
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  const auto state = GetJson("/api/state");
  EXPECT_EQ(state["doors"].size(), 10u);
  ExpectError(Post("/api/goal", R"({"goal": [5.0, 1.0, 0.0]})"), 503, "session_ended");
  ExpectError(Post("/api/doors/d1", R"({"angle": 0.3})"), 503, "session_ended");
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");
}

TEST_F(ServerTest, EventStreamsBeyondTheLimitAreRefused) {
  server_options_.max_sse_clients = 2;
  Start("corridor-partial");
  std::atomic<bool> stop{false};
  std::atomic<int> open{0};
  std::vector<std::unique_ptr<httplib::Client>> clients;
  std::vector<std::thread> readers;
  for (int i = 0; i < 2; ++i) {
    clients.push_back(std::make_unique<httplib::Client>("127.0.0.1", http_->port()));
    readers.emplace_back([&, c = clients.back().get()] {
      bool counted = false;
      c->Get("/api/events", [&](const char*, size_t) {
        if (!counted) ++open;
        counted = true;
        return !stop.load();
      });
    });
  }
  for (int i = 0; i < 200 && open < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(open.load(), 2);
  ExpectError(client_->Get("/api/events"), 503, "too_many_streams");
  EXPECT_EQ(GetJson("/api/health")["status"], "ok");  // the API stays reachable
  stop = true;
  for (auto& t : readers) t.join();
  // Streams that left make room again.
  for (int i = 0; i < 100; ++i) {
    auto m = client_->Get("/metrics");
    if (m && m->body.find("doornav_sse_clients 0") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  httplib::Client again("127.0.0.1", http_->port());
  bool got = false;
  again.Get("/api/events", [&](const char*, size_t) {
    got = true;
    return false;
  });
  EXPECT_TRUE(got);
}

TEST_F(ServerTest, AStopBeforeListeningIsNotLost) {
  // A SIGTERM right at start reaches Stop() before Listen() runs; httplib
  // alone would forget it and serve forever (seen under TSan).
  scenario_ = LoadScenario(SourcePath("maps/room-two-doors.scenario.json"));
  map_ = LoadRosMap(scenario_.map_file);
  navigation::SessionOptions o;
  o.particles = 200;
  auto session = std::make_unique<navigation::Session>(scenario_, map_.grid, o, 1);
  const localization::LikelihoodField& field = session->filter().field();
  runner_ = std::make_unique<SessionRunner>(std::move(session), 1.0);
  ServerOptions so;
  so.port = 0;
  so.web_dir = SourcePath("web");
  http_ = std::make_unique<HttpServer>(*runner_, map_.grid, field, so);
  ASSERT_TRUE(http_->Bind());
  http_->Stop();
  auto listened = std::async(std::launch::async, [this] { http_->Listen(); });
  EXPECT_EQ(listened.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  // And a stop racing a Listen() that has just begun is not lost either.
  for (int i = 0; i < 20; ++i) {
    auto h = std::make_unique<HttpServer>(*runner_, map_.grid, field, so);
    ASSERT_TRUE(h->Bind());
    auto f = std::async(std::launch::async, [&h] { h->Listen(); });
    h->Stop();
    ASSERT_EQ(f.wait_for(std::chrono::seconds(5)), std::future_status::ready) << "run " << i;
  }
}

TEST(ServeCommandTest, StartsPrintsItsAddressAndStopsCleanlyOnSigterm) {
  const std::string log = ::testing::TempDir() + "doornav_serve.log";
  const pid_t pid = doornav::testing::Spawn({DOORNAV_BINARY, "serve", "--port", "0", "--log-level", "warn"}, log);
  int port = 0;
  for (int i = 0; i < 100 && port == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(log);
    std::string line;
    std::getline(in, line);
    const size_t at = line.find("127.0.0.1:");
    if (at != std::string::npos) port = std::stoi(line.substr(at + 10));
  }
  ASSERT_GT(port, 0);
  httplib::Client c("127.0.0.1", port);
  auto r = c.Get("/api/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_TRUE(doornav::testing::WaitExit(pid, &status, 30)) << "serve did not stop within 30 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace doornav::server
