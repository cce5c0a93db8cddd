#ifndef DOORNAV_LOCALIZATION_PARALLEL_H_
#define DOORNAV_LOCALIZATION_PARALLEL_H_

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace doornav::localization {

// A small fixed pool for the particle loops: ParallelFor splits [0, n) into
// one contiguous chunk per thread (the caller runs the first), so results do
// not depend on scheduling. Threads persist across calls; nothing allocates
// per call.
class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls fn(begin, end) on disjoint chunks covering [0, n) and waits.
  void ParallelFor(int n, const std::function<void(int, int)>& fn);

 private:
  void WorkerLoop(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  const std::function<void(int, int)>* job_ = nullptr;
  int job_n_ = 0;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace doornav::localization

#endif  // DOORNAV_LOCALIZATION_PARALLEL_H_
