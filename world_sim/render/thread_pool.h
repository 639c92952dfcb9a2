#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace murmur::render {

/// Fixed set of worker threads running one parallel loop at a time. parallelFor may be called
/// from several threads; calls are serialised.
class ThreadPool {
 public:
  /// threads: total threads including the caller (1 = run inline, no workers started).
  explicit ThreadPool(int threads);
  /// Joins the workers.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Calls fn(i) for every i in [0, count), spread over the threads; returns when all are done.
  void parallelFor(std::size_t count, const std::function<void(std::size_t)>& fn);
  /// Total threads including the caller.
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void workerLoop();
  void drain();

  std::vector<std::thread> workers_;
  std::mutex call_mutex_;  // one parallelFor at a time
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::size_t generation_ = 0;
  int busy_ = 0;
  bool stop_ = false;
};

}  // namespace murmur::render
