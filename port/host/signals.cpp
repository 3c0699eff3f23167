// signals.cpp - SIGINT and SIGTERM recorded for the run loop (signals.h).
#include "signals.h"

#include <csignal>

namespace demsim {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_stop_signal(int sig) { g_signal = sig; }

}  // namespace

void catch_stop_signals() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESTART: a write interrupted by the signal goes on (rows stay whole);
  // SA_RESETHAND: a second signal has the default effect (the user insists).
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return static_cast<int>(g_signal); }

}  // namespace demsim
