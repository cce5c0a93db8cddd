#ifndef DOORNAV_SERVER_MQTT_BRIDGE_H_
#define DOORNAV_SERVER_MQTT_BRIDGE_H_

// The VDA 5050 2.1 fleet interface over MQTT (libmosquitto). Topics are
// uagv/v2/<manufacturer>/<serialNumber>/<topic>:
//   connection     published, retained: ONLINE on connect, OFFLINE on a
//                  clean stop, CONNECTIONBROKEN as the broker-held last will
//   state          published on every relevant change and at least every
//                  state_interval_s, and at once after a (re)connect
//   visualization  published at visualization_rate_hz
//   order          subscribed: drives the session (see vda5050.h)
//   instantActions subscribed: cancelOrder, startPause, stopPause, stateRequest
//
// Two threads of its own: libmosquitto's network thread (connects,
// reconnects with exponential backoff, takes messages) and a worker that
// hands messages to the vehicle and the session and publishes. The session
// thread never waits on either: commands reach it through
// SessionRunner::Submit and messages leave from the latest snapshot.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "server/session_runner.h"
#include "server/vda5050.h"

struct mosquitto;
struct mosquitto_message;

namespace doornav::server {

struct MqttOptions {
  std::string host = "127.0.0.1";
  int port = 1883;
  int keepalive_s = 10;  // the broker declares us gone after 1.5× this
  double visualization_rate_hz = 10.0;
  double state_interval_s = 30.0;  // VDA 5050: at least every 30 s
  // Reconnect backoff: 1, 4, 9, ... seconds up to this many.
  int reconnect_max_s = 8;
  // Messages larger than this are refused unread (validationError); more
  // than max_inbound waiting are dropped, oldest first (a flooding master).
  size_t max_payload_bytes = 1 << 20;
  size_t max_inbound = 256;
};

// Parses "HOST:PORT"; throws InputError naming the value.
MqttOptions ParseMqttAddress(const std::string& address);

class MqttBridge {
 public:
  MqttBridge(SessionRunner& runner, std::shared_ptr<Vda5050Vehicle> vehicle, MqttOptions options);
  ~MqttBridge();

  // Starts connecting (returns at once; a broker that is down is retried).
  void Start();
  // Publishes OFFLINE, disconnects cleanly and joins the threads.
  void Stop();

  bool connected() const { return connected_.load(); }
  uint64_t published() const { return published_.load(); }
  std::string Topic(const std::string& leaf) const;

 private:
  struct Inbound {
    std::string topic, payload;
    size_t size = 0;  // the payload's size as received (payload empty when too large)
  };
  static void OnConnect(mosquitto* m, void* self, int rc);
  static void OnDisconnect(mosquitto* m, void* self, int rc);
  static void OnMessage(mosquitto* m, void* self, const mosquitto_message* msg);
  static void OnPublish(mosquitto* m, void* self, int mid);
  void Work();
  // Starts a connection attempt; on failure schedules the next one.
  void TryConnect();
  void Handle(const Inbound& in);
  // Publishes `payload` to `leaf`; returns the message id (0 on failure).
  int Publish(const std::string& leaf, const std::string& payload, int qos, bool retain);

  SessionRunner& runner_;
  std::shared_ptr<Vda5050Vehicle> vehicle_;
  MqttOptions options_;
  mosquitto* mosq_ = nullptr;
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{false};
  std::atomic<bool> announce_{false};  // (re)connected: publish connection + state
  std::atomic<uint64_t> published_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Inbound> inbound_;
  std::mutex publish_mutex_;
  std::condition_variable published_cv_;
  int last_acked_mid_ = 0;
  // headerIds count per topic (VDA 5050 Sec. 6.4).
  std::atomic<uint64_t> connection_header_{0};
  uint64_t state_header_ = 0, visualization_header_ = 0;
  bool started_ = false;
  bool connect_started_ = false;  // a connection got going (then libmosquitto reconnects)
  int connect_backoff_s_ = 0;
  std::chrono::steady_clock::time_point next_connect_;
};

}  // namespace doornav::server

#endif  // DOORNAV_SERVER_MQTT_BRIDGE_H_
