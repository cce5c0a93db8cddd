// `doornav serve`: the live session behind the HTTP API and the web viewer.

#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "app/command.h"
#include "core/error.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "navigation/session.h"
#include "server/http_server.h"
#include "server/mqtt_bridge.h"
#include "server/session_runner.h"

namespace doornav::app {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct ServeArgs {
  std::string scenario;
  std::string bind = "127.0.0.1";
  int port = 8080;
  std::string token;
  std::string web_dir;
  double speed = 1.0;
  int particles = 3000;
  bool ignore_doors = false;
  int64_t seed = -1;
  std::string mqtt;  // HOST:PORT of a broker, empty: no MQTT
  std::string manufacturer = "doornav";
  std::string serial = "sim-001";
};


int RunServe(const ServeArgs& args) {
  const std::string scenario_path =
      args.scenario.empty() ? Shipped("maps/corridor-partial.scenario.json") : args.scenario;
  const Scenario scenario = LoadScenario(scenario_path);
  const RosMap map = LoadRosMap(scenario.map_file);
  navigation::SessionOptions options;
  options.particles = args.particles;
  options.ignore_doors = args.ignore_doors;
  const uint64_t seed = args.seed >= 0 ? static_cast<uint64_t>(args.seed) : scenario.seed;
  auto session = std::make_unique<navigation::Session>(scenario, map.grid, options, seed);
  const localization::LikelihoodField& field = session->filter().field();
  server::SessionRunner runner(std::move(session), args.speed);

  server::ServerOptions so;
  so.bind = args.bind;
  so.port = args.port;
  so.token = !args.token.empty() ? args.token : (std::getenv("DOORNAV_TOKEN") ? std::getenv("DOORNAV_TOKEN") : "");
  so.web_dir = args.web_dir.empty() ? Shipped("web") : args.web_dir;
  so.map_name = scenario.name.empty() ? std::filesystem::path(scenario.map_file).stem().string()
                                      : scenario.name;
  so.fleet.map_id = std::filesystem::path(scenario.map_file).stem().string();
  so.fleet.manufacturer = args.manufacturer;
  so.fleet.serial_number = args.serial;
  so.vehicle = std::make_shared<server::Vda5050Vehicle>(so.fleet);
  std::unique_ptr<server::MqttBridge> mqtt;
  if (!args.mqtt.empty()) {
    mqtt = std::make_unique<server::MqttBridge>(runner, so.vehicle, server::ParseMqttAddress(args.mqtt));
  }
  server::HttpServer http(runner, map.grid, field, so);
  if (!http.Bind()) {
    std::fprintf(stderr, "doornav serve: %s\n", http.error().c_str());
    return 1;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  runner.Start();
  if (mqtt) mqtt->Start();
  std::printf("doornav serve: http://%s:%d/ (scenario %s)%s\n", so.bind.c_str(), http.port(),
              scenario_path.c_str(), so.token.empty() ? "" : ", POST needs the token");
  if (mqtt) std::printf("doornav serve: VDA 5050 on mqtt://%s as %s\n", args.mqtt.c_str(), mqtt->Topic("").c_str());
  std::fflush(stdout);
  std::thread watcher([&] {
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    spdlog::info("stopping");
    http.Stop();
  });
  http.Listen();
  g_stop = true;
  watcher.join();
  if (mqtt) mqtt->Stop();
  runner.Stop();
  return 0;
}

}  // namespace

void AddServeCommand(CLI::App* app, Runner* run) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* sub = app->add_subcommand(
      "serve", "Run a live navigation session in real time behind the HTTP API and web viewer");
  sub->add_option("scenario", args->scenario,
                  "Scenario JSON (default: the shipped maps/corridor-partial.scenario.json)");
  sub->add_option("--bind", args->bind, "Address to listen on (default 127.0.0.1: this machine only)");
  sub->add_option("--port", args->port, "Port (0: any free port, printed at start)")
      ->check(CLI::Range(0, 65535));
  sub->add_option("--token", args->token,
                  "Require 'Authorization: Bearer TOKEN' on every POST (or set DOORNAV_TOKEN)");
  sub->add_option("--web", args->web_dir, "Folder of the web viewer (default: the shipped web/)");
  sub->add_option("--speed", args->speed, "Simulated seconds per second")->check(CLI::Range(0.1, 20.0));
  sub->add_option("--particles", args->particles, "Filter particles")->check(CLI::Range(100, 100000));
  sub->add_flag("--ignore-doors", args->ignore_doors, "Plan without door states");
  sub->add_option("--seed", args->seed, "Seed (default: the scenario's)");
  sub->add_option("--mqtt", args->mqtt,
                  "Join an MQTT broker at HOST:PORT as a VDA 5050 2.1 vehicle (topics uagv/v2/M/S/...)");
  sub->add_option("--manufacturer", args->manufacturer, "VDA 5050 manufacturer (default doornav)");
  sub->add_option("--serial", args->serial, "VDA 5050 serialNumber (default sim-001)");
  sub->callback([run, args] { *run = [args] { return RunServe(*args); }; });
}

}  // namespace doornav::app
