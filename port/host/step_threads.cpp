// step_threads.cpp - StepThreads: a stage is published by bumping a generation counter;
// every thread takes chunks from a shared counter until none is left; the caller
// returns when all chunks are done and every worker has checked in (so no worker still
// reads this stage's job when the next one is written). Workers spin a little between
// stages (a step's serial parts are short) and then sleep.
#include "step_threads.h"

StepThreads::StepThreads(unsigned threads, uint32_t min_items) {
  if (threads < 1) threads = 1;
  ex_.run = &StepThreads::run;
  ex_.user = this;
  ex_.threads = threads;
  ex_.min_items = min_items;
  for (unsigned t = 1; t < threads; ++t) workers_.emplace_back([this] { work(); });
}

StepThreads::~StepThreads() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
    gen_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

dem_status StepThreads::step(dem_world* w, uint32_t n, uint32_t* out_done) {
  const size_t need = dem_step_scratch_bytes(w);
  if (scratch_.size() * sizeof(uint64_t) < need) scratch_.assign((need + 7) / 8, 0);
  return dem_step_parallel(w, n, out_done, &ex_, scratch_.data(), scratch_.size() * sizeof(uint64_t));
}

void StepThreads::drain() {
  for (;;) {
    const uint32_t c = next_.fetch_add(1, std::memory_order_relaxed);
    if (c >= n_) return;
    fn_(task_, c);
    done_.fetch_add(1, std::memory_order_release);
  }
}

void StepThreads::run(dem_chunk_fn* fn, void* task, uint32_t n_chunks, void* user) {
  StepThreads& p = *static_cast<StepThreads*>(user);
  p.fn_ = fn;
  p.task_ = task;
  p.n_ = n_chunks;
  p.next_.store(0, std::memory_order_relaxed);
  p.done_.store(0, std::memory_order_relaxed);
  p.arrived_.store(0, std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(p.m_);  // a sleeping worker sees the new generation
    p.gen_.fetch_add(1, std::memory_order_release);
  }
  p.wake_.notify_all();
  p.drain();
  const uint32_t workers = static_cast<uint32_t>(p.workers_.size());
  for (unsigned spin = 0; p.done_.load(std::memory_order_acquire) < n_chunks ||
                          p.arrived_.load(std::memory_order_acquire) < workers;
       ++spin) {
    if (spin > 64) std::this_thread::yield();
  }
}

void StepThreads::work() {
  uint64_t seen = 0;
  for (;;) {
    uint64_t g = gen_.load(std::memory_order_acquire);
    for (unsigned spin = 0; g == seen && spin < 20000; ++spin) {
      if (spin > 256) std::this_thread::yield();
      g = gen_.load(std::memory_order_acquire);
    }
    if (g == seen) {
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return gen_.load(std::memory_order_acquire) != seen; });
      g = gen_.load(std::memory_order_acquire);
    }
    seen = g;
    if (stop_) return;
    drain();
    arrived_.fetch_add(1, std::memory_order_release);
  }
}
