#include "server/session_runner.h"

#include <chrono>

#include "server/views.h"

namespace doornav::server {

SessionRunner::SessionRunner(std::unique_ptr<navigation::Session> session, double speed)
    : session_(std::move(session)), speed_(speed) {
  Publish();
}

SessionRunner::~SessionRunner() { Stop(); }

void SessionRunner::Start() {
  if (running_.exchange(true)) return;
  stop_ = false;
  thread_ = std::thread([this] { Loop(); });
}

void SessionRunner::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  running_ = false;
  published_cv_.notify_all();
}

void SessionRunner::Publish() {
  auto p = std::make_shared<Published>();
  p->snapshot = session_->Snapshot();
  p->state_json = StateJson(*p->snapshot);
  std::shared_ptr<const Published> c = std::move(p);
  std::atomic_store(&latest_, c);
  {
    // Taking the lock orders the store before a waiter's predicate check.
    std::lock_guard<std::mutex> lock(mutex_);
  }
  published_cv_.notify_all();
}

std::shared_ptr<const Published> SessionRunner::WaitNewer(uint64_t sequence, double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  published_cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    const auto l = std::atomic_load(&latest_);
    return stop_.load() || (l && l->snapshot->sequence > sequence);
  });
  return std::atomic_load(&latest_);
}

void SessionRunner::Loop() {
  using clock = std::chrono::steady_clock;
  const double period_s = 1.0 / session_->scenario().laser.rate_hz / speed_;
  auto next = clock::now();
  while (!stop_) {
    std::deque<std::function<void()>> commands;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      commands.swap(commands_);
    }
    for (auto& c : commands) c();
    const auto t0 = clock::now();
    session_->Step();
    step_ms_ = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    ++steps_;
    Publish();
    next += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(period_s));
    const auto now = clock::now();
    if (next < now) next = now;  // fell behind: do not try to catch up in a burst
    // Sleep in short slices; commands that arrive meanwhile run at once (a
    // goal is planned within milliseconds, not at the next tick).
    while (!stop_ && clock::now() < next) {
      std::this_thread::sleep_for(std::min<clock::duration>(next - clock::now(),
                                                            std::chrono::milliseconds(5)));
      std::deque<std::function<void()>> pending;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        pending.swap(commands_);
      }
      for (auto& c : pending) c();
    }
  }
  // Run what is queued so no handler waits forever.
  std::deque<std::function<void()>> commands;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands.swap(commands_);
  }
  for (auto& c : commands) c();
}

}  // namespace doornav::server
