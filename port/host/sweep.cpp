// sweep.cpp - `demsim sweep` (sweep.h).
#include "sweep.h"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "errors.h"
#include "exp_file.h"
#include "experiment.h"
#include "files.h"
#include "keys.h"
#include "numfmt.h"
#include "signals.h"

namespace demsim {
namespace {

std::vector<std::string> split_on(const std::string& s, char sep) {
  std::vector<std::string> out;
  size_t a = 0;
  for (;;) {
    const size_t b = s.find(sep, a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) return out;
    a = b + 1;
  }
}

// The values of one SPEC: "v", "a,b,c", "a:b" (integers), "a:b:n".
std::vector<std::string> spec_values(const std::string& key, const std::string& spec) {
  if (spec.find(',') != std::string::npos) {
    std::vector<std::string> v = split_on(spec, ',');
    for (const std::string& x : v)
      if (x.empty()) throw UsageError("sweep: " + key + "=" + quoted(spec) + ": an empty value in the list");
    return v;
  }
  const std::vector<std::string> r = split_on(spec, ':');
  if (r.size() == 1) return {spec};
  if (r.size() == 2) {
    uint64_t a = 0, b = 0;
    if (parse_whole(r[0], 1ull << 40, a) || parse_whole(r[1], 1ull << 40, b) || b < a || b - a > 100000) {
      throw UsageError("sweep: " + key + "=" + quoted(spec) + ": a range a:b takes whole numbers a <= b (at most 100001 values)");
    }
    std::vector<std::string> v;
    for (uint64_t k = a; k <= b; ++k) v.push_back(std::to_string(k));
    return v;
  }
  if (r.size() == 3) {
    double a = 0, b = 0;
    uint64_t n = 0;
    if (parse_real(r[0], a) || parse_real(r[1], b) || parse_whole(r[2], 100000, n) || n < 2) {
      throw UsageError("sweep: " + key + "=" + quoted(spec) + ": a:b:n takes two numbers and a count n >= 2");
    }
    std::vector<std::string> v;
    for (uint64_t k = 0; k < n; ++k) v.push_back(format_double(a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1)));
    return v;
  }
  throw UsageError("sweep: " + key + "=" + quoted(spec) + ": not a value, a list a,b or a range a:b[:n]");
}

std::string key_of_arg(const std::string& a) { return a.substr(0, a.find('=')); }

bool is_dir(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

void make_dir(const std::string& p) {
  if (is_dir(p)) return;
  if (mkdir(p.c_str(), 0777) != 0) throw UsageError(p + ": cannot create the directory: " + std::strerror(errno));
}

std::string run_name(size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04zu", k + 1);
  return buf;
}

// Runs argv to its end with stdout to out_path (or /dev/null) and stderr to err_path;
// returns its pid (the caller waits).
pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path) {
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("sweep: fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int o = ::open(out_path.empty() ? "/dev/null" : out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    const int e = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (o < 0 || e < 0) _exit(126);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  return pid;
}

struct Job {
  size_t run;
  int stage;  // 0 running demsim run, 1 running demsim analyze
  pid_t pid;
};

}  // namespace

SweepGrid sweep_grid(const std::vector<std::string>& specs, const std::string& runs_file) {
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const std::string& s : specs) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("sweep: malformed argument " + quoted(s) + ": expected KEY=SPEC");
    const std::string key = s.substr(0, eq);
    for (const auto& ax : axes)
      if (ax.first == key) throw UsageError("sweep: key " + quoted(key) + " given twice");
    axes.push_back({key, spec_values(key, s.substr(eq + 1))});
  }
  std::vector<std::vector<std::string>> base(1);
  if (!runs_file.empty()) {
    std::string text;
    const std::string why = read_input(runs_file, text, InputKind::Text);
    if (!why.empty()) throw UsageError("runs=" + runs_file + ": cannot read: " + why);
    base.clear();
    size_t line_no = 0;
    for (const std::string& raw : split_on(text, '\n')) {
      ++line_no;
      std::string line = raw.substr(0, raw.find('#'));
      std::vector<std::string> run;
      for (const std::string& w : split_on(line, ' ')) {
        const std::string t(trim(w));
        if (t.empty()) continue;
        if (t.find('=') == std::string::npos) throw UsageError("runs=" + runs_file + ":" + std::to_string(line_no) + ": " + quoted(t) + " is not key=value");
        run.push_back(t);
      }
      if (!run.empty()) base.push_back(run);
    }
    if (base.empty()) throw UsageError("runs=" + runs_file + ": no runs");
  }
  SweepGrid g;
  for (const auto& b : base) {
    std::vector<std::vector<std::string>> acc{b};
    for (const auto& ax : axes) {
      std::vector<std::vector<std::string>> next;
      for (const auto& r : acc)
        for (const std::string& v : ax.second) {
          std::vector<std::string> x = r;
          bool replaced = false;
          for (std::string& kv : x)
            if (key_of_arg(kv) == ax.first) {
              kv = ax.first + "=" + v;
              replaced = true;
            }
          if (!replaced) x.push_back(ax.first + "=" + v);
          next.push_back(x);
        }
      acc.swap(next);
    }
    g.runs.insert(g.runs.end(), acc.begin(), acc.end());
  }
  // The varied keys: those whose values are not the same in every run, first seen first.
  std::map<std::string, std::string> first;
  std::vector<std::string> order;
  std::map<std::string, bool> differs;
  for (const auto& r : g.runs)
    for (const std::string& kv : r) {
      const std::string k = key_of_arg(kv);
      if (!first.count(k)) {
        first[k] = kv;
        order.push_back(k);
      } else if (first[k] != kv) {
        differs[k] = true;
      }
    }
  for (const auto& r : g.runs) {  // a key absent from some run varies too
    for (const std::string& k : order) {
      bool has = false;
      for (const std::string& kv : r) has = has || key_of_arg(kv) == k;
      if (!has) differs[k] = true;
    }
  }
  for (const std::string& k : order)
    if (differs[k]) g.varied.push_back(k);
  return g;
}

int execute_sweep(const std::vector<std::string>& args, const char* self_exe) {
  int jobs = 1;
  std::string out = "sweep", runs_file;
  std::vector<std::string> specs, analyze_keys;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "-j") {
      uint64_t n = 0;
      if (k + 1 >= args.size() || parse_whole(args[k + 1], 256, n) || n < 1) throw UsageError("sweep: -j N takes a count from 1 to 256");
      jobs = static_cast<int>(n);
      ++k;
    } else if (a.compare(0, 2, "-j") == 0) {
      uint64_t n = 0;
      if (parse_whole(a.substr(2), 256, n) || n < 1) throw UsageError("sweep: -jN takes a count from 1 to 256");
      jobs = static_cast<int>(n);
    } else if (a.compare(0, 4, "out=") == 0) {
      out = a.substr(4);
    } else if (a.compare(0, 5, "runs=") == 0) {
      runs_file = a.substr(5);
    } else if (a.compare(0, 8, "analyze.") == 0) {
      analyze_keys.push_back(a.substr(8));
    } else {
      if (output_key_of(a)) throw UsageError("sweep: " + quoted(a) + ": each run's files are the sweep's (DIR/NNNN/)");
      specs.push_back(a);
    }
  }
  if (out.empty()) throw UsageError("sweep: out= needs a directory");
  const SweepGrid g = sweep_grid(specs, runs_file);
  // Every run's keys checked before any starts (a bad key is a usage error, nothing run).
  for (size_t k = 0; k < g.runs.size(); ++k) {
    try {
      (void)plan_run(run_settings(g.runs[k]), /*read_init=*/false);
    } catch (const UsageError& e) {
      throw UsageError("sweep: run " + run_name(k) + ": " + e.what());
    }
  }
  make_dir(out);
  {  // runs.csv: each run's number and keys
    std::string t = "run,keys\n";
    for (size_t k = 0; k < g.runs.size(); ++k) {
      t += run_name(k) + ",";
      for (size_t j = 0; j < g.runs[k].size(); ++j) t += (j ? " " : "") + g.runs[k][j];
      t += "\n";
    }
    const std::string why = write_file_atomic(out + "/runs.csv", t);
    if (!why.empty()) throw UsageError("sweep: " + why);
  }
  const bool tty = isatty(2) != 0;
  catch_stop_signals();
  const auto t0 = std::chrono::steady_clock::now();
  size_t next = 0, done = 0, skipped = 0, failed = 0;
  std::vector<Job> running;
  auto finished = [&](size_t k) {
    struct stat st;
    return stat((out + "/" + run_name(k) + "/done").c_str(), &st) == 0;
  };
  auto progress = [&]() {
    if (!tty) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "\rsweep: %zu/%zu done (%zu skipped, %zu failed), %zu running, %.0f s ", done, g.runs.size(),
                 skipped, failed, running.size(), s);
    std::fflush(stderr);
  };
  auto start = [&](size_t k, int stage) {
    const std::string dir = out + "/" + run_name(k);
    if (stage == 0) {
      make_dir(dir);
      for (const char* f : {"done", "series.csv", "series.csv.run", "summary.csv", "analyze.err"}) std::remove((dir + "/" + f).c_str());
      std::vector<std::string> argv{self_exe, "run"};
      argv.insert(argv.end(), g.runs[k].begin(), g.runs[k].end());
      argv.push_back("series=" + dir + "/series.csv");
      running.push_back({k, 0, spawn(argv, "", dir + "/run.err")});
    } else {
      std::vector<std::string> argv{self_exe, "analyze", dir + "/series.csv", "format=csv"};
      argv.insert(argv.end(), analyze_keys.begin(), analyze_keys.end());
      running.push_back({k, 1, spawn(argv, dir + "/summary.csv", dir + "/analyze.err")});
    }
  };
  auto mark_done = [&](size_t k, const std::string& status) {
    const std::string why = write_file_atomic(out + "/" + run_name(k) + "/done", status + "\n");
    if (!why.empty()) throw RunError("sweep: " + why);
  };
  for (;;) {
    while (static_cast<int>(running.size()) < jobs && next < g.runs.size()) {
      if (finished(next)) {
        ++skipped;
        ++done;
        ++next;
        continue;
      }
      start(next++, 0);
    }
    progress();
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw RunError(std::string("sweep: wait: ") + std::strerror(errno));
    }
    if (pid == 0) {  // nothing ended yet: a signal to the sweep goes to its runs too
      if (const int sig = stop_signal()) {
        for (const Job& r : running) kill(r.pid, sig);
        while (wait(nullptr) > 0) {
        }
        if (tty) std::fputc('\n', stderr);
        std::fprintf(stderr, "demsim: sweep interrupted (%s); run it again to finish the %zu unfinished runs\n",
                     sig == SIGTERM ? "SIGTERM" : "SIGINT", g.runs.size() - done);
        return 128 + sig;
      }
      usleep(20000);
      continue;
    }
    size_t idx = 0;
    while (idx < running.size() && running[idx].pid != pid) ++idx;
    if (idx == running.size()) continue;
    const Job j = running[idx];
    running.erase(running.begin() + static_cast<long>(idx));
    if (WIFSIGNALED(status)) {  // interrupted: left unfinished, redone next time
      if (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM) {
        for (const Job& r : running) kill(r.pid, WTERMSIG(status));
        while (wait(nullptr) > 0) {
        }
        if (tty) std::fputc('\n', stderr);
        std::fprintf(stderr, "demsim: sweep interrupted; run it again to finish the %zu unfinished runs\n",
                     g.runs.size() - done);
        return 128 + WTERMSIG(status);
      }
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code == 130 || code == 143) {  // demsim itself caught the signal
      for (const Job& r : running) kill(r.pid, SIGTERM);
      while (wait(nullptr) > 0) {
      }
      if (tty) std::fputc('\n', stderr);
      std::fprintf(stderr, "demsim: sweep interrupted; run it again to finish the %zu unfinished runs\n", g.runs.size() - done);
      return code;
    }
    if (j.stage == 0) {
      struct stat st;
      const bool rows = stat((out + "/" + run_name(j.run) + "/series.csv").c_str(), &st) == 0 && st.st_size > 0;
      if (code == 0 || (code == 1 && rows)) {
        start(j.run, 1);  // analyze what it wrote (a failed run's rows too)
        if (code != 0) ++failed;
        if (code != 0) {
          const std::string why = write_file_atomic(out + "/" + run_name(j.run) + "/exit", std::to_string(code) + "\n");
          (void)why;
        }
      } else {
        ++failed;
        ++done;
        mark_done(j.run, "exit " + std::to_string(code));
      }
    } else {
      ++done;
      struct stat st;
      const bool had_exit = stat((out + "/" + run_name(j.run) + "/exit").c_str(), &st) == 0;
      mark_done(j.run, had_exit ? "failed" : code == 0 ? "ok" : "analyze failed");
    }
  }
  if (tty) std::fputc('\n', stderr);

  // summary.csv: a row per finished run, the analyze columns after its keys.
  std::string header, body;
  for (size_t k = 0; k < g.runs.size(); ++k) {
    const std::string dir = out + "/" + run_name(k);
    std::string status, summary, exit_text;
    (void)read_input(dir + "/done", status, InputKind::Text);
    (void)read_input(dir + "/summary.csv", summary, InputKind::Text);
    (void)read_input(dir + "/exit", exit_text, InputKind::Text);
    while (!status.empty() && status.back() == '\n') status.pop_back();
    std::string row = run_name(k);
    for (const std::string& v : g.varied) {
      std::string val;
      for (const std::string& kv : g.runs[k])
        if (key_of_arg(kv) == v) val = kv.substr(kv.find('=') + 1);
      row += "," + val;
    }
    const size_t nl = summary.find('\n');
    std::string sum_row;
    if (nl != std::string::npos) {
      if (header.empty()) header = summary.substr(0, nl);
      sum_row = summary.substr(nl + 1);
      while (!sum_row.empty() && sum_row.back() == '\n') sum_row.pop_back();
    }
    while (!exit_text.empty() && exit_text.back() == '\n') exit_text.pop_back();
    row += "," + (status == "ok" ? std::string("ok") : exit_text.empty() ? status : "exit " + exit_text);
    body += row + (sum_row.empty() ? "" : "," + sum_row) + "\n";
  }
  std::string head = "run";
  for (const std::string& v : g.varied) head += "," + v;
  head += ",status";
  if (!header.empty()) head += "," + header;
  const std::string why = write_file_atomic(out + "/summary.csv", head + "\n" + body);
  if (!why.empty()) throw RunError("sweep: " + why);
  std::fprintf(stderr, "demsim: sweep: %zu runs (%zu skipped as finished, %zu failed): %s/summary.csv\n", g.runs.size(),
               skipped, failed, out.c_str());
  return failed ? kExitRunError : 0;
}

}  // namespace demsim
