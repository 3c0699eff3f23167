// step_threads.cpp - StepThreads: a stage is published in claim_ (its number and a bit per
// chunk taken); every thread takes chunks by compare-and-swap, its own share first, until
// none is left; the caller returns when all of the stage's chunks are done. A worker that
// is late (this machine's other core busy) costs nothing: a stage needs no thread but the
// caller. Workers spin a little between stages (a step's serial parts are short), then
// sleep.
#include "step_threads.h"

namespace {

// The bits below bit n (n <= 32) of a stage's taken mask.
inline uint32_t bits_below(uint32_t n) { return n >= 32 ? 0xffffffffu : (1u << n) - 1; }

// Spins of a worker waiting for the next stage before it yields: a pause is about 20 ns
// on this project's machines, so about 0.7 ms, longer than a step's serial parts up to
// 1e5 discs.
constexpr unsigned kSpins = 1u << 15;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  __asm__ __volatile__("yield");
#endif
}

}  // namespace

StepThreads::StepThreads(unsigned threads, uint32_t min_items) {
  if (threads < 1) threads = 1;
  ex_.run = &StepThreads::run;
  ex_.user = this;
  ex_.threads = threads;
  ex_.min_items = min_items;
  for (unsigned t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

StepThreads::~StepThreads() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
    claim_.store((((claim_.load() >> 32) + 1) << 32) | kAllTaken, std::memory_order_seq_cst);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void StepThreads::reserve(const dem_world* w) {
  const size_t need = dem_step_scratch_bytes(w);
  if (scratch_.size() * sizeof(uint64_t) < need) scratch_.assign((need + 7) / 8, 0);
}

dem_status StepThreads::step(dem_world* w, uint32_t n, uint32_t* out_done) {
  reserve(w);
  return dem_step_parallel(w, n, out_done, &ex_, scratch_.data(), scratch_.size() * sizeof(uint64_t));
}

// Takes and runs the chunks of the stage published in claim_ until none is left: thread
// t's share [n t / T, n (t + 1) / T) first, in order, then the others' from the last.
void StepThreads::drain(unsigned t) {
  uint64_t s = claim_.load(std::memory_order_acquire);
  for (;;) {
    const uint32_t taken = static_cast<uint32_t>(s);
    if (taken == kAllTaken) return;
    // The job's fields are the stage's of s while one of its chunks is untaken: the stage
    // cannot end, and the next be written, before that chunk is done.
    dem_chunk_fn* fn = fn_.load(std::memory_order_relaxed);
    void* task = task_.load(std::memory_order_relaxed);
    const uint32_t base = base_.load(std::memory_order_relaxed);
    const uint32_t n = n_.load(std::memory_order_relaxed);
    const unsigned threads = ex_.threads;
    const uint32_t own0 = static_cast<uint32_t>(uint64_t(n) * t / threads);
    const uint32_t own1 = static_cast<uint32_t>(uint64_t(n) * (t + 1) / threads);
    const uint32_t own = bits_below(own1) & ~bits_below(own0);
    const uint32_t free_own = ~taken & own, free_any = ~taken;
    const uint32_t c = free_own ? static_cast<uint32_t>(__builtin_ctz(free_own))
                                : 31u - static_cast<uint32_t>(__builtin_clz(free_any));
    if (!claim_.compare_exchange_weak(s, s | (uint64_t(1) << c), std::memory_order_acq_rel, std::memory_order_acquire))
      continue;
    fn(task, base + c);
    done_.fetch_add(1, std::memory_order_release);
    s = claim_.load(std::memory_order_acquire);
  }
}

void StepThreads::run_stage(dem_chunk_fn* fn, void* task, uint32_t base, uint32_t n) {
  fn_.store(fn, std::memory_order_relaxed);
  task_.store(task, std::memory_order_relaxed);
  base_.store(base, std::memory_order_relaxed);
  n_.store(n, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  const uint64_t stage = (claim_.load(std::memory_order_relaxed) >> 32) + 1;
  const uint32_t untaken = ~bits_below(n);  // bits beyond n: taken
  // Publishes the fields above. Sequentially consistent with the sleepers count: either
  // a worker going to sleep sees this stage, or this sees the worker and wakes it.
  claim_.store(stage << 32 | untaken, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) != 0) {
    std::lock_guard<std::mutex> lock(m_);
    wake_.notify_all();
  }
  drain(0);
  for (unsigned spin = 0; done_.load(std::memory_order_acquire) < n; ++spin) {
    if (spin < kSpins) cpu_relax();
    else std::this_thread::yield();
  }
  // Closed: a thread that read this stage's claim with a chunk left (and then lost it)
  // must not pair it with the next job's fields while they are rewritten.
  claim_.store(stage << 32 | kAllTaken, std::memory_order_seq_cst);
}

void StepThreads::run(dem_chunk_fn* fn, void* task, uint32_t n_chunks, void* user) {
  StepThreads& p = *static_cast<StepThreads*>(user);
  for (uint32_t base = 0; base < n_chunks; base += kStageChunks) {
    const uint32_t n = n_chunks - base < kStageChunks ? n_chunks - base : kStageChunks;
    p.run_stage(fn, task, base, n);
  }
}

void StepThreads::work(unsigned t) {
  uint64_t seen = claim_.load(std::memory_order_acquire) >> 32;
  for (;;) {
    uint64_t stage = claim_.load(std::memory_order_acquire) >> 32;
    // Spin first (a pause a turn): a yield is a system call, which costs a virtual
    // machine's guest microseconds, and a worker that comes late to a stage finds its
    // share taken by the others and its discs moved to their caches.
    for (unsigned spin = 0; stage == seen && spin < kSpins + 4096; ++spin) {
      if (spin < kSpins) cpu_relax();
      else std::this_thread::yield();
      stage = claim_.load(std::memory_order_acquire) >> 32;
    }
    if (stage == seen) {  // a long serial part, or no steps: sleep
      std::unique_lock<std::mutex> lock(m_);
      sleepers_.fetch_add(1, std::memory_order_seq_cst);
      wake_.wait(lock, [&] { return stop_ || (claim_.load(std::memory_order_seq_cst) >> 32) != seen; });
      sleepers_.fetch_sub(1, std::memory_order_seq_cst);
      stage = claim_.load(std::memory_order_acquire) >> 32;
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      if (stop_) return;
    }
    seen = stage;
    drain(t);
  }
}
