// Threads made once and reused by every render of a run. Besides saving the thread start per
// image of a batch, this matters because creating a thread blocks while the dynamic loader is
// busy (glibc holds its TLS lock through a dlopen), and the phong executable loads OpenImageIO
// on a thread of its own (image/image_library.h): a render that created its threads then
// would wait ~0.3 s for them. So main() makes the pool before that loading starts.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace phong {

class WorkerPool {
 public:
  // `threads` in all, the caller of run() included: threads − 1 workers (none for 1);
  // threads ≤ 0: one per hardware thread.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls job() on every worker and on the calling thread, and returns when all have returned.
  // job shares out its own work (render: tiles from an atomic counter). One run at a time.
  void run(const std::function<void()>& job);

 private:
  void work();

  std::vector<std::jthread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void()>* job_ = nullptr;
  unsigned long generation_ = 0;  // counts runs, so a worker takes each one once
  int busy_ = 0;                  // workers still in the current run
  bool stopping_ = false;
};

}  // namespace phong
