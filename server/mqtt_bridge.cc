#include "server/mqtt_bridge.h"

#include <mosquitto.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>

#include "core/error.h"

namespace doornav::server {

namespace {

using Clock = std::chrono::steady_clock;

// How long the worker waits for the session to take a command; the session
// thread runs commands between steps, so this passes only if it has stopped.
constexpr auto kCommandTimeout = std::chrono::seconds(30);

template <typename R>
bool Wait(std::future<R>& f) {
  return f.wait_for(kCommandTimeout) == std::future_status::ready;
}

}  // namespace

MqttOptions ParseMqttAddress(const std::string& address) {
  MqttOptions o;
  const size_t colon = address.rfind(':');
  const std::string bad = "--mqtt: '" + address + "' is not HOST:PORT";
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) throw InputError(bad);
  o.host = address.substr(0, colon);
  size_t used = 0;
  try {
    o.port = std::stoi(address.substr(colon + 1), &used);
  } catch (const std::exception&) {
    throw InputError(bad);
  }
  if (used != address.size() - colon - 1 || o.port < 1 || o.port > 65535) {
    throw InputError("--mqtt: port '" + address.substr(colon + 1) + "' is not in 1..65535");
  }
  return o;
}

MqttBridge::MqttBridge(SessionRunner& runner, std::shared_ptr<Vda5050Vehicle> vehicle, MqttOptions options)
    : runner_(runner), vehicle_(std::move(vehicle)), options_(std::move(options)) {}

MqttBridge::~MqttBridge() { Stop(); }

std::string MqttBridge::Topic(const std::string& leaf) const {
  const FleetIdentity& id = vehicle_->identity();
  return "uagv/v2/" + id.manufacturer + "/" + id.serial_number + "/" + leaf;
}

void MqttBridge::Start() {
  static std::once_flag init;
  std::call_once(init, [] { mosquitto_lib_init(); });
  const FleetIdentity& id = vehicle_->identity();
  const std::string client_id = "doornav-" + id.manufacturer + "-" + id.serial_number;
  mosq_ = mosquitto_new(client_id.c_str(), /*clean_session=*/true, this);
  if (!mosq_) throw std::runtime_error("mqtt: cannot create a client");
  const std::string will = vehicle_->Connection("CONNECTIONBROKEN", ++connection_header_).dump();
  mosquitto_will_set(mosq_, Topic("connection").c_str(), static_cast<int>(will.size()), will.data(), 1, true);
  mosquitto_connect_callback_set(mosq_, &MqttBridge::OnConnect);
  mosquitto_disconnect_callback_set(mosq_, &MqttBridge::OnDisconnect);
  mosquitto_message_callback_set(mosq_, &MqttBridge::OnMessage);
  mosquitto_publish_callback_set(mosq_, &MqttBridge::OnPublish);
  mosquitto_reconnect_delay_set(mosq_, 1, static_cast<unsigned>(options_.reconnect_max_s), true);
  mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1);
  TryConnect();
  mosquitto_loop_start(mosq_);
  stop_ = false;
  worker_ = std::thread([this] { Work(); });
  started_ = true;
}

void MqttBridge::Stop() {
  if (!started_) return;
  started_ = false;
  stop_ = true;
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (connected_) {
    // OFFLINE reaches the broker before the clean disconnect (which, unlike
    // a dropped connection, does not release the last will).
    const std::string off = vehicle_->Connection("OFFLINE", ++connection_header_).dump();
    const int mid = Publish("connection", off, 1, true);
    std::unique_lock<std::mutex> lock(publish_mutex_);
    published_cv_.wait_for(lock, std::chrono::seconds(2), [&] { return mid == 0 || last_acked_mid_ == mid; });
  }
  mosquitto_disconnect(mosq_);
  mosquitto_loop_stop(mosq_, false);
  mosquitto_destroy(mosq_);
  mosq_ = nullptr;
  connected_ = false;
}

void MqttBridge::TryConnect() {
  const int rc = mosquitto_connect_async(mosq_, options_.host.c_str(), options_.port, options_.keepalive_s);
  if (rc == MOSQ_ERR_SUCCESS) {
    connect_started_ = true;
    return;
  }
  // libmosquitto's thread retries only a connection that once got going;
  // until then the worker asks again, backing off.
  if (connect_backoff_s_ == 0) {
    spdlog::warn("mqtt: broker {}:{} not reachable yet ({}); retrying", options_.host, options_.port,
                 rc == MOSQ_ERR_ERRNO ? std::strerror(errno) : mosquitto_strerror(rc));
  }
  connect_backoff_s_ = std::clamp(2 * connect_backoff_s_, 1, options_.reconnect_max_s);
  next_connect_ = Clock::now() + std::chrono::seconds(connect_backoff_s_);
}

int MqttBridge::Publish(const std::string& leaf, const std::string& payload, int qos, bool retain) {
  int mid = 0;
  const int rc = mosquitto_publish(mosq_, &mid, Topic(leaf).c_str(), static_cast<int>(payload.size()),
                                   payload.data(), qos, retain);
  if (rc != MOSQ_ERR_SUCCESS) return 0;
  ++published_;
  return mid;
}

void MqttBridge::OnConnect(mosquitto* m, void* self, int rc) {
  auto* b = static_cast<MqttBridge*>(self);
  if (rc != 0) {
    spdlog::warn("mqtt: broker refused the connection: {}", mosquitto_connack_string(rc));
    return;
  }
  mosquitto_subscribe(m, nullptr, b->Topic("order").c_str(), 0);
  mosquitto_subscribe(m, nullptr, b->Topic("instantActions").c_str(), 0);
  const std::string on = b->vehicle_->Connection("ONLINE", ++b->connection_header_).dump();
  b->Publish("connection", on, 1, true);
  spdlog::info("mqtt: connected to {}:{} as {}", b->options_.host, b->options_.port, b->Topic(""));
  b->connected_ = true;
  b->announce_ = true;
  b->wake_.notify_all();
}

void MqttBridge::OnDisconnect(mosquitto*, void* self, int rc) {
  auto* b = static_cast<MqttBridge*>(self);
  b->connected_ = false;
  if (rc != 0 && !b->stop_) spdlog::warn("mqtt: connection lost; reconnecting");
}

void MqttBridge::OnMessage(mosquitto*, void* self, const mosquitto_message* msg) {
  auto* b = static_cast<MqttBridge*>(self);
  const size_t size = static_cast<size_t>(msg->payloadlen);
  Inbound in{msg->topic, "", size};
  if (size <= b->options_.max_payload_bytes) in.payload.assign(static_cast<const char*>(msg->payload), size);
  {
    std::lock_guard<std::mutex> lock(b->mutex_);
    if (b->inbound_.size() >= b->options_.max_inbound) {
      b->inbound_.pop_front();
      spdlog::warn("mqtt: more than {} messages waiting; dropped the oldest", b->options_.max_inbound);
    }
    b->inbound_.push_back(std::move(in));
  }
  b->wake_.notify_all();
}

void MqttBridge::OnPublish(mosquitto*, void* self, int mid) {
  auto* b = static_cast<MqttBridge*>(self);
  {
    std::lock_guard<std::mutex> lock(b->publish_mutex_);
    b->last_acked_mid_ = mid;
  }
  b->published_cv_.notify_all();
}

void MqttBridge::Handle(const Inbound& in) {
  const auto latest = runner_.Latest();
  VehicleCommand c;
  const bool known = in.topic == Topic("order") || in.topic == Topic("instantActions");
  if (known && in.size > options_.max_payload_bytes) {
    vehicle_->RefuseMessage(in.topic.substr(in.topic.rfind('/') + 1),
                            "payload: " + std::to_string(in.size) + " bytes, more than the " +
                                std::to_string(options_.max_payload_bytes) + " taken");
    return;
  }
  if (in.topic == Topic("order")) {
    c = vehicle_->OnOrder(in.payload, *latest->snapshot);
  } else if (in.topic == Topic("instantActions")) {
    c = vehicle_->OnInstantActions(in.payload, *latest->snapshot);
  } else {
    return;
  }
  if (c.cancel) {
    auto f = runner_.Submit<int>([](navigation::Session& s) {
      s.CancelGoal();
      return 0;
    });
    Wait(f);
  }
  if (c.pause) {
    auto f = runner_.Submit<int>([p = *c.pause](navigation::Session& s) {
      s.SetPaused(p);
      return 0;
    });
    Wait(f);
  }
  if (c.goal) {
    auto f = runner_.Submit<planning::PlanResult>(
        [goal = *c.goal, via = c.via](navigation::Session& s) { return s.SetGoal(goal, via); });
    if (Wait(f)) {
      const planning::PlanResult r = f.get();
      spdlog::info("mqtt: order planned: {} ({:.1f} m)", planning::PlanStatusName(r.status), r.length_m);
    }
    vehicle_->OnPlanned();
  }
}

void MqttBridge::Work() {
  const auto vis_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.visualization_rate_hz));
  const auto state_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.state_interval_s));
  auto next_vis = Clock::now();
  auto last_state = Clock::now() - state_period;
  std::string last_signature;
  while (!stop_) {
    if (!connect_started_ && Clock::now() >= next_connect_) TryConnect();
    std::deque<Inbound> inbound;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_until(lock, next_vis, [&] { return stop_ || !inbound_.empty() || announce_; });
      inbound.swap(inbound_);
    }
    bool force = !inbound.empty();  // every order and action is answered by a state
    for (const Inbound& in : inbound) Handle(in);
    const auto latest = runner_.Latest();
    if (!latest) continue;
    const navigation::SessionSnapshot& s = *latest->snapshot;
    vehicle_->Track(s);
    if (!connected_) continue;
    if (announce_.exchange(false)) force = true;
    const auto now = Clock::now();
    if (now >= next_vis) {
      Publish("visualization", vehicle_->Visualization(s, ++visualization_header_).dump(), 0, false);
      next_vis += vis_period;
      if (next_vis < now) next_vis = now + vis_period;
    }
    std::string signature = vehicle_->StateSignature(s);
    if (force || signature != last_signature || now - last_state >= state_period) {
      if (Publish("state", vehicle_->State(s, ++state_header_).dump(), 0, false) != 0) {
        last_signature = std::move(signature);
        last_state = now;
      }
    }
  }
}

}  // namespace doornav::server
