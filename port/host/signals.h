// signals.h - SIGINT and SIGTERM during a run: the handler only records the signal; the
// run loop checks it between steps, finishes the step's rows, flushes and fsyncs its
// outputs, writes the checkpoint if one was asked for, says how to resume, and exits
// 128 + the signal (130 for SIGINT, 143 for SIGTERM). A second signal kills at once
// (the handlers are reset when they first run).
#ifndef DEMSIM_SIGNALS_H
#define DEMSIM_SIGNALS_H

namespace demsim {

// Installs the handlers (once per process; later calls do nothing).
void catch_stop_signals();

// The signal received since catch_stop_signals (SIGINT or SIGTERM), or 0.
int stop_signal();

}  // namespace demsim

#endif
