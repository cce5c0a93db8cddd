#ifndef DOORNAV_SERVER_HTTP_SERVER_H_
#define DOORNAV_SERVER_HTTP_SERVER_H_

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "server/session_runner.h"
#include "server/vda5050.h"
#include "server/views.h"

namespace httplib {
class Server;
}

namespace doornav::server {

struct ServerOptions {
  std::string bind = "127.0.0.1";  // loopback unless told otherwise
  int port = 8080;                 // 0 picks a free port
  std::string token;               // when set, every POST needs "Authorization: Bearer <token>"
  std::string web_dir;             // static files for GET / (the viewer)
  std::string map_name = "map";
  double sse_rate_hz = 10.0;       // at most this many state events per second per client
  double heartbeat_s = 5.0;        // an SSE comment at least this often
  size_t max_body_bytes = 1 << 20;
  // Every connection holds a worker while it is open (keep-alive, SSE).
  int worker_threads = 160;
  // Event streams at once; more are refused with 503 too_many_streams so
  // that streams cannot take every worker.
  int max_sse_clients = 100;
  FleetIdentity fleet;
  // The VDA 5050 vehicle whose state GET /api/fleet/vda5050/state shows;
  // shared with the MQTT bridge when there is one (else made from `fleet`).
  std::shared_ptr<Vda5050Vehicle> vehicle;
};

// The HTTP API of DESIGN.md on cpp-httplib, over a running SessionRunner.
class HttpServer {
 public:
  HttpServer(SessionRunner& runner, const OccupancyGrid& grid,
             const localization::LikelihoodField& field, ServerOptions options);
  ~HttpServer();

  // Binds the socket; false (and a message in error()) if it cannot.
  bool Bind();
  int port() const { return port_; }
  const std::string& error() const { return error_; }
  // Serves until Stop(); returns when stopped.
  void Listen();
  void Stop();

  std::string Metrics() const;
  static nlohmann::json OpenApi();

 private:
  void Routes();
  void Count(const std::string& route, int status);

  SessionRunner& runner_;
  const OccupancyGrid& grid_;
  const localization::LikelihoodField& field_;
  ServerOptions options_;
  std::unique_ptr<httplib::Server> svr_;
  int port_ = 0;
  std::string error_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> listen_entered_{false};
  std::atomic<bool> listen_done_{false};
  std::atomic<uint64_t> vda_header_{0};
  std::atomic<int> sse_clients_{0};
  std::string static_map_png_;
  mutable std::mutex metrics_mutex_;
  std::map<std::pair<std::string, int>, uint64_t> requests_;
};

}  // namespace doornav::server

#endif  // DOORNAV_SERVER_HTTP_SERVER_H_
