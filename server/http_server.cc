#include "server/http_server.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/json_io.h"
#include "server/requests.h"

namespace doornav::server {

namespace {

void SendError(httplib::Response& res, int status, const std::string& code,
               const std::string& message) {
  res.status = status;
  res.set_content(json{{"error", {{"code", code}, {"message", message}}}}.dump(),
                  "application/json");
}

void SendJson(httplib::Response& res, const json& j) { res.set_content(j.dump(), "application/json"); }

// Compares in time that depends only on the lengths, so the token cannot be
// guessed byte by byte from response times.
bool SameSecret(const std::string& given, const std::string& expected) {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (size_t i = 0; i < given.size(); ++i) {
    diff |= static_cast<unsigned char>(given[i] ^ expected[i % std::max<size_t>(1, expected.size())]);
  }
  return diff == 0;
}

// Commands need a running session; reads keep showing its last snapshot.
void SendSessionEnded(httplib::Response& res) {
  SendError(res, 503, "session_ended", "the session has ended; only its last state is served");
}

// The route pattern a request path belongs to, for the metrics' labels.
std::string RouteOf(const std::string& path) {
  static const char* kRoutes[] = {"/api/health", "/api/state", "/api/map", "/api/map.png",
                                  "/api/doors", "/api/pose", "/api/particles", "/api/path",
                                  "/api/goal", "/api/events", "/metrics", "/api/openapi.json",
                                  "/api/fleet/vda5050/state", "/api/fleet/rmf/doors", "/"};
  for (const char* r : kRoutes) {
    if (path == r) return r;
  }
  if (path.rfind("/api/doors/", 0) == 0) return "/api/doors/{id}";
  if (path.rfind("/api/", 0) == 0) return "other";
  return "static";
}

}  // namespace

HttpServer::HttpServer(SessionRunner& runner, const OccupancyGrid& grid,
                       const localization::LikelihoodField& field, ServerOptions options)
    : runner_(runner),
      grid_(grid),
      field_(field),
      options_(std::move(options)),
      svr_(std::make_unique<httplib::Server>()) {
  if (!options_.vehicle) options_.vehicle = std::make_shared<Vda5050Vehicle>(options_.fleet);
  static_map_png_ = MapPng(grid_, nullptr, false);
  // SSE clients each hold a worker while connected: a generous pool.
  svr_->new_task_queue = [n = options_.worker_threads] { return new httplib::ThreadPool(n); };
  svr_->set_payload_max_length(options_.max_body_bytes);
  svr_->set_keep_alive_max_count(1000);
  // Small JSON answers on keep-alive connections: without this, Nagle and
  // delayed ACKs add ~40 ms to many of them.
  svr_->set_tcp_nodelay(true);
  Routes();
}

HttpServer::~HttpServer() { Stop(); }

bool HttpServer::Bind() {
  if (options_.port == 0) {
    port_ = svr_->bind_to_any_port(options_.bind);
    if (port_ <= 0) {
      error_ = "cannot bind " + options_.bind;
      return false;
    }
  } else {
    if (!svr_->bind_to_port(options_.bind, options_.port)) {
      error_ = "cannot bind " + options_.bind + ":" + std::to_string(options_.port) +
               " (in use, or not an address of this machine)";
      return false;
    }
    port_ = options_.port;
  }
  return true;
}

void HttpServer::Listen() {
  listen_entered_ = true;
  if (!stopping_) svr_->listen_after_bind();
  listen_done_ = true;
}

void HttpServer::Stop() {
  // httplib's stop() does nothing until listen has marked itself running,
  // so a stop that comes early (a SIGTERM right at start) would be lost and
  // Listen() would serve forever: wait for it to run (or to have returned).
  stopping_ = true;
  if (!listen_entered_) return;  // Listen() will see stopping_ and not start
  while (!listen_done_ && !svr_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  svr_->stop();
}

void HttpServer::Count(const std::string& route, int status) {
  std::lock_guard<std::mutex> lock(metrics_mutex_);
  ++requests_[{route, status}];
}

std::string HttpServer::Metrics() const {
  const auto p = runner_.Latest();
  const navigation::SessionSnapshot& s = *p->snapshot;
  std::ostringstream out;
  auto gauge = [&](const char* name, const char* help, double v) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " gauge\n"
        << name << " " << v << "\n";
  };
  auto counter = [&](const char* name, const char* help, double v) {
    out << "# HELP " << name << " " << help << "\n# TYPE " << name << " counter\n"
        << name << " " << v << "\n";
  };
  counter("doornav_session_steps_total", "Session steps (laser periods) run.",
          static_cast<double>(runner_.steps()));
  gauge("doornav_session_step_seconds", "Wall time of the last session step.",
        runner_.step_ms() / 1000.0);
  gauge("doornav_sim_time_seconds", "Simulated time of the session.", s.t_s);
  counter("doornav_filter_updates_total", "Door-aware filter updates.",
          static_cast<double>(s.filter_updates));
  gauge("doornav_filter_update_seconds", "Duration of the last filter update.",
        s.update_ms / 1000.0);
  gauge("doornav_particles", "Particles in the filter.", s.particle_count);
  gauge("doornav_pose_converged", "1 when the pose estimate has converged.", s.estimate.converged);
  counter("doornav_plans_total", "Planner runs.", static_cast<double>(s.plans));
  gauge("doornav_planner_seconds", "Duration of the last plan.", s.plan_ms / 1000.0);
  counter("doornav_replans_total", "Replans while driving.", s.replans);
  counter("doornav_collisions_total", "Collisions of the simulated robot.", s.collisions);
  gauge("doornav_sse_clients", "Connected Server-Sent Events clients.", sse_clients_.load());
  out << "# HELP doornav_http_requests_total HTTP requests by route and status.\n"
      << "# TYPE doornav_http_requests_total counter\n";
  std::lock_guard<std::mutex> lock(metrics_mutex_);
  for (const auto& [key, n] : requests_) {
    out << "doornav_http_requests_total{route=\"" << key.first << "\",status=\"" << key.second
        << "\"} " << n << "\n";
  }
  return out.str();
}

void HttpServer::Routes() {
  httplib::Server& s = *svr_;
  if (!options_.web_dir.empty() && !s.set_mount_point("/", options_.web_dir)) {
    spdlog::warn("web viewer folder {} not found: GET / will answer 404", options_.web_dir);
  }
  s.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    Count(RouteOf(req.path), res.status);
  });
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const int st = res.status;
    const std::string code = st == 404 ? "not_found" : st == 413 ? "payload_too_large"
                             : st == 405 ? "method_not_allowed" : "error";
    SendError(res, st, code, st == 404 ? "no route " + req.path
                             : st == 413 ? "request body over the size limit"
                                         : "request failed");
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    SendError(res, 500, "internal", what);
  });
  // Every POST needs the token when one is set.
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (req.method == "POST" && !options_.token.empty() &&
        !SameSecret(req.get_header_value("Authorization"), "Bearer " + options_.token)) {
      SendError(res, 401, "unauthorized", "POST requests need 'Authorization: Bearer <token>'");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  s.Get("/api/health", [](const httplib::Request&, httplib::Response& res) {
    SendJson(res, {{"status", "ok"}});
  });
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(runner_.Latest()->state_json, "application/json");
  });
  s.Get("/api/map", [this](const httplib::Request&, httplib::Response& res) {
    SendJson(res, MapJson(grid_, options_.map_name));
  });
  s.Get("/api/map.png", [this](const httplib::Request& req, httplib::Response& res) {
    const auto p = runner_.Latest();
    if (req.get_param_value("likelihood") == "1") {
      res.set_content(LikelihoodPng(grid_, field_, *p->snapshot), "image/png");
    } else if (req.get_param_value("doors") == "1") {
      res.set_content(MapPng(grid_, p->snapshot.get(), true), "image/png");
    } else {
      res.set_content(static_map_png_, "image/png");
    }
    res.set_header("Cache-Control", "no-cache");
  });
  s.Get("/api/doors", [this](const httplib::Request&, httplib::Response& res) {
    SendJson(res, DoorsJson(*runner_.Latest()->snapshot));
  });
  s.Get("/api/pose", [this](const httplib::Request&, httplib::Response& res) {
    SendJson(res, PoseJson(*runner_.Latest()->snapshot));
  });
  s.Get("/api/particles", [this](const httplib::Request& req, httplib::Response& res) {
    size_t max = 2000;
    if (req.has_param("max")) {
      const std::string v = req.get_param_value("max");
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 1 || n > 100000) {
        return SendError(res, 400, "bad_request", "max must be a whole number in [1, 100000]");
      }
      max = static_cast<size_t>(n);
    }
    SendJson(res, ParticlesJson(*runner_.Latest()->snapshot, max));
  });
  s.Get("/api/path", [this](const httplib::Request&, httplib::Response& res) {
    SendJson(res, PathJson(*runner_.Latest()->snapshot));
  });
  s.Post("/api/goal", [this](const httplib::Request& req, httplib::Response& res) {
    GoalBody body;
    try {
      body = ParseGoalBody(req.body);
    } catch (const BodyError& e) {
      return SendError(res, 400, e.code(), e.what());
    }
    const Pose2 goal = body.goal;
    const std::vector<Pose2> via = body.via;
    for (const Pose2& p : via) {
      if (!grid_.ContainsWorld(p.translation())) {
        return SendError(res, 422, "invalid_goal", "a via point lies outside the map");
      }
    }
    if (!grid_.ContainsWorld(goal.translation())) {
      return SendError(res, 422, "invalid_goal", "the goal lies outside the map");
    }
    if (!runner_.running()) return SendSessionEnded(res);
    auto fut = runner_.Submit<planning::PlanResult>(
        [goal, via](navigation::Session& s) { return s.SetGoal(goal, via); });
    if (fut.wait_for(std::chrono::seconds(15)) != std::future_status::ready) {
      return SendError(res, 503, "busy", "the session did not answer in time");
    }
    const planning::PlanResult r = fut.get();
    switch (r.status) {
      case planning::PlanStatus::kSuccess:
        return SendJson(res, {{"accepted", true}, {"plan", PlanJson(r)}});
      case planning::PlanStatus::kInvalidGoal:
        return SendError(res, 422, "invalid_goal", r.message);
      case planning::PlanStatus::kInvalidStart:
        return SendError(res, 409, "invalid_start", r.message);
      case planning::PlanStatus::kNoPath:
        return SendError(res, 409, "no_path", r.message);
      case planning::PlanStatus::kBlockedByDoor: {
        std::string doors;
        for (const std::string& d : r.blocking_doors) doors += (doors.empty() ? "" : ", ") + d;
        return SendError(res, 409, "blocked_by_door",
                         r.message + (doors.empty() ? "" : " (" + doors + ")"));
      }
      case planning::PlanStatus::kTimeout:
        return SendError(res, 503, "planner_timeout", r.message);
    }
  });
  s.Post(R"(/api/doors/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    double angle = 0.0;
    try {
      angle = ParseDoorBody(req.body);
    } catch (const BodyError& e) {
      return SendError(res, 400, e.code(), e.what());
    }
    if (!runner_.running()) return SendSessionEnded(res);
    auto fut = runner_.Submit<bool>(
        [id, angle](navigation::Session& s) { return s.CommandDoor(id, angle); });
    if (fut.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
      return SendError(res, 503, "busy", "the session did not answer in time");
    }
    if (!fut.get()) return SendError(res, 404, "unknown_door", "no door '" + id + "'");
    SendJson(res, {{"id", id}, {"commanded_angle", angle}});
  });
  s.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    // Each stream holds a worker thread: beyond the limit, refuse, so the
    // API stays reachable.
    if (sse_clients_.fetch_add(1) >= options_.max_sse_clients) {
      --sse_clients_;
      return SendError(res, 503, "too_many_streams",
                       "at most " + std::to_string(options_.max_sse_clients) + " event streams at once");
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    auto last_seq = std::make_shared<uint64_t>(0);
    auto last_sent = std::make_shared<std::chrono::steady_clock::time_point>();
    auto last_any = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, last_seq, last_sent, last_any](size_t, httplib::DataSink& sink) {
          using clock = std::chrono::steady_clock;
          // The stream ends with the server or the session.
          if (stopping_ || !runner_.running()) return false;
          // Rate limit: at most sse_rate_hz events a second.
          const auto min_gap = std::chrono::duration<double>(1.0 / options_.sse_rate_hz);
          const auto wait = *last_sent + std::chrono::duration_cast<clock::duration>(min_gap) - clock::now();
          if (wait > clock::duration::zero()) std::this_thread::sleep_for(wait);
          const auto p = runner_.WaitNewer(*last_seq, 0.5);
          if (stopping_) return false;
          if (p && p->snapshot->sequence > *last_seq) {
            *last_seq = p->snapshot->sequence;
            *last_sent = *last_any = clock::now();
            const std::string msg = "event: state\nid: " + std::to_string(*last_seq) + "\ndata: " +
                                    p->state_json + "\n\n";
            return sink.write(msg.data(), msg.size());
          }
          if (clock::now() - *last_any > std::chrono::duration<double>(options_.heartbeat_s)) {
            *last_any = clock::now();
            static const std::string beat = ": heartbeat\n\n";
            return sink.write(beat.data(), beat.size());
          }
          return sink.is_writable();
        },
        [this](bool) { --sse_clients_; });
  });
  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(Metrics(), "text/plain; version=0.0.4");
  });
  s.Get("/api/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    SendJson(res, OpenApi());
  });
  s.Get("/api/fleet/vda5050/state", [this](const httplib::Request&, httplib::Response& res) {
    SendJson(res, options_.vehicle->State(*runner_.Latest()->snapshot, ++vda_header_));
  });
  s.Get("/api/fleet/rmf/doors", [this](const httplib::Request&, httplib::Response& res) {
    SendJson(res, RmfDoors(*runner_.Latest()->snapshot));
  });
}

}  // namespace doornav::server
