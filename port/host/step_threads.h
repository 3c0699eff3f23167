// step_threads.h - the host's executor for dem_step_parallel: T threads (the caller's
// included) that run a stage's chunks and return when all are done. The kernel decides
// what a chunk is and adds their results in a fixed order, so T changes the speed and
// never the bits (dem.h, "Stepping on several threads").
#ifndef DEMSIM_STEP_THREADS_H
#define DEMSIM_STEP_THREADS_H

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "dem.h"

class StepThreads {
 public:
  // threads >= 1: the calling thread and threads - 1 workers.
  explicit StepThreads(unsigned threads, uint32_t min_items = 0);
  ~StepThreads();
  StepThreads(const StepThreads&) = delete;
  StepThreads& operator=(const StepThreads&) = delete;

  const dem_executor* executor() const { return &ex_; }
  unsigned threads() const { return ex_.threads; }

  // dem_step_parallel with this pool and a scratch sized for w (grown on demand).
  dem_status step(dem_world* w, uint32_t n, uint32_t* out_done);
  // Sizes (and touches) the scratch for w now, outside a timed loop.
  void reserve(const dem_world* w);

 private:
  static void run(dem_chunk_fn* fn, void* task, uint32_t n_chunks, void* user);
  void run_stage(dem_chunk_fn* fn, void* task, uint32_t base, uint32_t n);
  void drain(unsigned t);
  void work(unsigned t);

  dem_executor ex_;
  std::vector<std::thread> workers_;
  std::vector<uint64_t> scratch_;  // 8-aligned
  std::mutex m_;
  std::condition_variable wake_;
  // The job of the current stage: chunks [base_, base_ + n_) of the caller's run (a run
  // of more than 32 chunks is several stages). claim_ holds (stage << 32 | taken), one bit
  // per chunk of the stage: a thread takes chunk c by setting its bit, which fails once
  // a later stage is published, so a thread that comes late never runs another stage's
  // chunk and no stage waits for a thread that takes none. Between stages every bit is
  // set, so while the next job's fields are written no chunk can be taken.
  // Affinity: thread t (the caller is 0) takes its own share of the chunks first, the
  // same discs every stage (the kernel cuts every stage of a step alike), so each core
  // keeps its discs in its cache; then it takes what is left of the others'.
  std::atomic<dem_chunk_fn*> fn_{nullptr};
  std::atomic<void*> task_{nullptr};
  std::atomic<uint32_t> base_{0};
  std::atomic<uint32_t> n_{0};
  static constexpr uint32_t kStageChunks = 32;
  static constexpr uint32_t kAllTaken = 0xffffffffu;
  std::atomic<uint64_t> claim_{kAllTaken};
  std::atomic<uint32_t> done_{0};      // chunks finished in this stage
  std::atomic<uint32_t> sleepers_{0};  // workers waiting on wake_
  bool stop_ = false;                  // under m_
};

#endif
