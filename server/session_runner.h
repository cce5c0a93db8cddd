#ifndef DOORNAV_SERVER_SESSION_RUNNER_H_
#define DOORNAV_SERVER_SESSION_RUNNER_H_

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "navigation/session.h"

namespace doornav::server {

// One published instant: the snapshot and its /api/state JSON, built once by
// the session thread and never mutated after (handlers share it read-only).
struct Published {
  std::shared_ptr<const navigation::SessionSnapshot> snapshot;
  std::string state_json;
};

// Runs a Session in real time on its own thread. Handlers talk to it only
// through Submit() (a command run on the session thread between steps, its
// result handed back through a future) and Latest() (the last published
// snapshot); they never touch the filter or the planner.
class SessionRunner {
 public:
  // `speed` is simulated seconds per wall-clock second.
  SessionRunner(std::unique_ptr<navigation::Session> session, double speed = 1.0);
  ~SessionRunner();

  void Start();
  void Stop();

  std::shared_ptr<const Published> Latest() const { return std::atomic_load(&latest_); }

  // Blocks until a snapshot newer than `sequence` is published or the
  // timeout passes; returns the latest either way (null once stopped).
  std::shared_ptr<const Published> WaitNewer(uint64_t sequence, double timeout_s) const;

  // Runs fn(session) on the session thread; the future holds its result.
  template <typename R>
  std::future<R> Submit(std::function<R(navigation::Session&)> fn) {
    // The snapshot is republished before the future is ready, so a client
    // that reads right after its POST sees the command's effect.
    auto task = std::make_shared<std::packaged_task<R()>>([this, fn = std::move(fn)] {
      R result = fn(*session_);
      Publish();
      return result;
    });
    std::future<R> f = task->get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      commands_.emplace_back([task] { (*task)(); });
    }
    return f;
  }

  bool running() const { return running_.load(); }
  // Counters for /metrics.
  uint64_t steps() const { return steps_.load(); }
  double step_ms() const { return step_ms_.load(); }

 private:
  void Loop();
  void Publish();

  std::unique_ptr<navigation::Session> session_;
  double speed_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  mutable std::condition_variable published_cv_;
  std::deque<std::function<void()>> commands_;
  std::shared_ptr<const Published> latest_;
  std::atomic<uint64_t> steps_{0};
  std::atomic<double> step_ms_{0.0};
};

// The JSON of GET /api/state for a snapshot.
std::string StateJson(const navigation::SessionSnapshot& s);

}  // namespace doornav::server

#endif  // DOORNAV_SERVER_SESSION_RUNNER_H_
