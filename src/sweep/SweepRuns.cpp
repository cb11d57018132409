#include "sweep/SweepRuns.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/AtomicFile.h"
#include "io/RunFiles.h"

extern char** environ;

namespace dembreak {

namespace {

std::optional<std::string> read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::optional<nlohmann::json> read_json(const std::filesystem::path& file) {
  const auto text = read_text(file);
  if (!text) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

/// The last `count` non-empty lines of a run's stderr.log, indented, for a failure report.
std::string last_lines(const std::filesystem::path& file, std::size_t count) {
  const auto text = read_text(file);
  if (!text) return "    (no stderr.log)";
  std::vector<std::string> lines;
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);) {
    // The progress line of a terminal run is one line redrawn with \r: keep its last state.
    if (const auto cr = line.find_last_of('\r'); cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") != std::string::npos) lines.push_back(line);
  }
  if (lines.empty()) return "    (stderr.log is empty)";
  std::string out;
  for (std::size_t k = lines.size() > count ? lines.size() - count : 0; k < lines.size(); ++k)
    out += (out.empty() ? "    " : "\n    ") + lines[k];
  return out;
}

std::string duration(double seconds) {
  if (seconds < 90.0) return fmt::format("{:.0f} s", seconds);
  if (seconds < 90.0 * 60.0) return fmt::format("{:.0f} min", seconds / 60.0);
  return fmt::format("{:.1f} h", seconds / 3600.0);
}

std::string describe(const SweepRun& run) { return fmt::format("{} {}", sweep_run_kind_name(run.kind), run.name); }

volatile std::sig_atomic_t signals_received = 0;
volatile std::sig_atomic_t last_signal = 0;

extern "C" void on_sweep_signal(int sig) {
  last_signal = sig;
  signals_received = signals_received + 1;
}

/// The sweep's handlers for SIGINT and SIGTERM for as long as it runs: they only count, and the
/// loop passes the signal on. No SA_RESTART, so that the loop's sleep ends at once.
class SignalScope {
 public:
  SignalScope() {
    signals_received = 0;
    last_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

/// Starts `argv` as this very binary (/proc/self/exe, read in the child before its exec: a binary
/// rebuilt while the sweep runs is not mixed in), with stdin and stdout on /dev/null and stderr
/// appended to `log`, in a process group of its own: a terminal's Ctrl-C then reaches the sweep
/// alone, which passes one signal on, since a second one stops a run at once, without its
/// checkpoint (app/Interrupt.h).
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log, std::string& error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none, defaults;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    error = fmt::format("cannot start '{}': {}", argv.front(), std::strerror(rc));
    return -1;
  }
  return pid;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

enum class State { pending, running, done, failed };

struct Child {
  pid_t pid = -1;
  std::size_t run = 0;
  std::chrono::steady_clock::time_point start;
  nlohmann::json record;  ///< case.json as written at the start
};

}  // namespace

bool sweep_run_complete(const SweepPlan& plan, const SweepRun& run) {
  const auto summary = read_json(run.dir / "summary.json");
  if (!summary || !summary->is_object()) return false;
  if (run.kind == SweepRunKind::genesis) return std::filesystem::is_regular_file(run.dir / plan.genesis_file);
  return summary->contains("breakout") && (*summary)["breakout"].is_object();
}

SweepFolder sweep_folder_state(const SweepRun& run, const SweepResolver& resolve) {
  const SweepResolution r = resolve(run);
  if (!r.text) return SweepFolder::unresolved;
  const auto written = read_text(run.dir / "scenario.resolved.toml");
  return written && *written == *r.text ? SweepFolder::current : SweepFolder::other;
}

std::optional<std::filesystem::path> sweep_resume_checkpoint(const SweepRun& run) {
  std::optional<std::filesystem::path> newest;
  std::filesystem::file_time_type newest_time{};
  for (const std::string_view name : {run_files::interrupted_checkpoint, run_files::periodic_checkpoint}) {
    const std::filesystem::path f = run.dir / name;
    std::error_code ec;
    const auto t = std::filesystem::last_write_time(f, ec);
    if (ec || !std::filesystem::is_regular_file(f, ec)) continue;
    if (!newest || t > newest_time) newest = f, newest_time = t;
  }
  return newest;
}

SweepOutcome execute_sweep(const SweepPlan& plan, const SweepExecution& ex, const SweepResolver& resolve) {
  SweepOutcome outcome;
  const SignalScope signals;
  const bool terminal = ex.progress && isatty(STDERR_FILENO);
  const std::size_t total = plan.runs.size(), cases = plan.case_runs.size();
  std::vector<State> state(total, State::pending);
  std::vector<Child> running;
  const auto started = std::chrono::steady_clock::now();
  std::size_t finished_here = 0;  // runs that ran to their end in this sweep (the ETA's rate)
  int forwarded = 0;
  bool stopping = false;

  const auto count = [&](State s, bool cases_only) {
    std::size_t n = 0;
    for (std::size_t k = cases_only ? total - cases : 0; k < total; ++k) n += state[k] == s;
    return n;
  };
  const auto clear_line = [&] {
    if (terminal) std::fprintf(stderr, "\r\033[K");
  };
  const auto progress_line = [&]() {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::size_t left = count(State::pending, false) + count(State::running, false);
    const std::string eta = finished_here > 0 ? duration(elapsed / static_cast<double>(finished_here) *
                                                         static_cast<double>(left))
                                              : std::string("?");
    return fmt::format("sweep: cases {}/{} done, runs {}/{} ({} running, {} failed), {} elapsed, ETA {}",
                       count(State::done, true), cases, count(State::done, false), total, running.size(),
                       count(State::failed, false), duration(elapsed), left == 0 ? std::string("0 s") : eta);
  };
  const auto note = [&](const std::string& line, bool always) {
    if (!ex.progress && !always) return;
    clear_line();
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  };
  const auto fail = [&](std::size_t k, int code, const std::string& message) {
    state[k] = State::failed;
    outcome.failures.push_back({k, code, message});
    note(code >= 0 ? fmt::format("sweep: {} FAILED (exit {}); the end of {}:\n{}", describe(plan.runs[k]), code,
                                 (plan.runs[k].dir / "stderr.log").string(), message)
                   : fmt::format("sweep: {} not run: {}", describe(plan.runs[k]), message),
         true);
  };

  const auto launch = [&](std::size_t k) {
    const SweepRun& run = plan.runs[k];
    const SweepFolder folder = sweep_folder_state(run, resolve);
    if (folder == SweepFolder::current && sweep_run_complete(plan, run)) {
      state[k] = State::done;
      ++outcome.done_before;
      note(fmt::format("sweep: {}: done before", describe(run)), false);
      return;
    }
    std::vector<std::string> argv = sweep_run_command(run, ex.exe, ex.threads_per_job);
    nlohmann::json record;
    // The same run stopped part-way (a signal, a kill, a failure): on from its newest checkpoint,
    // which ends as the whole run would (docs/user-guide.md, "Checkpoints and resuming").
    const auto checkpoint = folder == SweepFolder::current ? sweep_resume_checkpoint(run) : std::nullopt;
    if (checkpoint) {
      if (const auto before = read_json(run.dir / "case.json"); before && before->is_object()) record = *before;
      argv.erase(std::find(argv.begin(), argv.end(), "--overwrite"));
      argv.insert(argv.end(), {"--resume", checkpoint->string()});
      record["earlier_wall_clock_s"] = record.value("wall_clock_s", 0.0);
      record["resumed"] = record.value("resumed", 0) + 1;
      record["resumed_from"] = checkpoint->filename().string();
    } else {
      // Another run's outputs, or a start that left no checkpoint: begin afresh in an empty folder.
      std::error_code ec;
      std::filesystem::remove_all(run.dir, ec);
      std::filesystem::create_directories(run.dir, ec);
      if (ec) return fail(k, -1, fmt::format("cannot make its folder {}: {}", run.dir.string(), ec.message()));
      record = nlohmann::json::object();
      record["earlier_wall_clock_s"] = 0.0;
      record["resumed"] = 0;
    }
    nlohmann::json parameters = nlohmann::json::object();
    const SweepCase& c = plan.cases[run.case_index];
    for (std::size_t p = 0; p < plan.parameters.size(); ++p) {
      const SweepParameter& sp = plan.parameters[p];
      const bool takes = run.kind == SweepRunKind::case_run  ? true
                         : run.kind == SweepRunKind::control ? sp.genesis || sp.control
                                                             : sp.genesis;
      if (c.values[p] && takes) parameters[sp.name] = c.values[p]->toml;
    }
    record["sweep"] = plan.file.string();
    record["kind"] = sweep_run_kind_name(run.kind);
    record["name"] = run.name;
    record["parameters"] = parameters;
    record["command"] = sweep_run_command(run, ex.exe, ex.threads_per_job);
    record["started_utc"] = utc_now();
    record["exit_code"] = nullptr;
    write_file_atomically(run.dir / "case.json", record.dump(1) + "\n");
    std::string error;
    const pid_t pid = spawn(argv, run.dir / "stderr.log", error);
    if (pid < 0) return fail(k, -1, error);
    state[k] = State::running;
    running.push_back({pid, k, std::chrono::steady_clock::now(), std::move(record)});
    note(fmt::format("sweep: {}: {}", describe(run), checkpoint ? "resumed from " + checkpoint->string() : "started"),
         false);
  };

  const auto reap = [&] {
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      const auto it = std::find_if(running.begin(), running.end(), [&](const Child& c) { return c.pid == pid; });
      if (it == running.end()) continue;
      Child child = std::move(*it);
      running.erase(it);
      const SweepRun& run = plan.runs[child.run];
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - child.start).count();
      child.record["exit_code"] = code;
      child.record["wall_clock_s"] = child.record.value("earlier_wall_clock_s", 0.0) + seconds;
      write_file_atomically(run.dir / "case.json", child.record.dump(1) + "\n");
      const bool stopped = stopping && (code == 128 + SIGINT || code == 128 + SIGTERM);
      if (code == 0 && sweep_run_complete(plan, run)) {
        state[child.run] = State::done;
        ++outcome.ran;
        ++finished_here;
        note(fmt::format("sweep: {}: finished in {}", describe(run), duration(seconds)), false);
      } else if (stopped) {
        // Interrupted: it checkpointed and goes on from there next time.
        state[child.run] = State::pending;
        note(fmt::format("sweep: {}: stopped, resumes next time", describe(run)), false);
      } else if (code == 0) {
        fail(child.run, code, "it exited 0 but its summary.json (with its breakout block, or the genesis' specimen) "
                              "is missing");
      } else {
        fail(child.run, code, last_lines(run.dir / "stderr.log", 6));
      }
      if (ex.progress && !terminal) note(progress_line(), false);
    }
  };

  while (true) {
    if (signals_received != forwarded) {
      // SIGINT whatever arrived: a run already signalled directly (Slurm signals every process
      // of a job) takes a second, different signal as the same request, not as "stop at once".
      for (const Child& c : running) kill(c.pid, SIGINT);
      if (!stopping)
        note(fmt::format("sweep: signal {}: stopping; the {} running runs checkpoint and stop (a second signal stops "
                         "them at once)",
                         static_cast<int>(last_signal), running.size()),
             true);
      forwarded = signals_received;
      stopping = true;
    }
    for (std::size_t k = 0; k < total && !stopping && running.size() < ex.jobs; ++k) {
      if (state[k] != State::pending) continue;
      const SweepRun& run = plan.runs[k];
      const auto failed = std::find_if(run.needs.begin(), run.needs.end(),
                                       [&](std::size_t n) { return state[n] == State::failed; });
      if (failed != run.needs.end()) {
        fail(k, -1, fmt::format("its {} failed", describe(plan.runs[*failed])));
        continue;
      }
      if (std::all_of(run.needs.begin(), run.needs.end(), [&](std::size_t n) { return state[n] == State::done; }))
        launch(k);
    }
    reap();
    if (running.empty() && (stopping || count(State::pending, false) == 0)) break;
    if (terminal) {
      std::fprintf(stderr, "\r\033[K%s", progress_line().c_str());
      std::fflush(stderr);
    }
    const timespec pause{0, 200'000'000};
    nanosleep(&pause, nullptr);
  }
  // On a terminal the progress line stays, finished; elsewhere it was printed after the last run.
  if (terminal) std::fprintf(stderr, "\r\033[K%s\n", progress_line().c_str());
  outcome.signal = stopping ? static_cast<int>(last_signal) : 0;
  return outcome;
}

}  // namespace dembreak
