#include "app/Sweep.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <thread>

#include "app/Scenario.h"
#include "core/Error.h"
#include "io/AtomicFile.h"
#include "stage/StageSupport.h"
#include "sweep/SweepPlan.h"
#include "sweep/SweepRuns.h"
#include "sweep/SweepTable.h"

namespace dembreak {

namespace {

/// One sweep at a time in an output folder: two would start the same runs into the same folders.
/// (Across machines, share the work with --print-commands instead.)
class SweepLock {
 public:
  explicit SweepLock(const std::filesystem::path& out) : path_(out / ".sweep.lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd_ < 0) throw InputError(fmt_error("cannot open the sweep's lock file", path_, std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(fmt::format("another `dembreak sweep` is running in '{}' (it holds {}); wait for it, or give "
                                   "this one another --out",
                                   out.string(), path_.string()));
    }
  }
  ~SweepLock() { ::close(fd_); }
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// The figures of tools/plot_sweep.py from sweep.csv into <out>/figures; false when it failed.
bool plot_figures(const SweepPlan& plan, bool quiet) {
  const std::string cmd = shell_command({plot_python(), (tools_dir() / "plot_sweep.py").string(),
                                         (plan.out / "sweep.csv").string(), (plan.out / "figures").string()}) +
                          (quiet ? " --quiet" : "");
  const int rc = std::system(cmd.c_str());
  if (rc == 0) return true;
  std::fprintf(stderr,
               "dembreak: sweep: the figures failed (status %d): %s; they need python3 with matplotlib (Debian: "
               "python3-matplotlib; or set DEMBREAK_PYTHON), or give --no-figures\n",
               rc, cmd.c_str());
  return false;
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  if (o.threads_per_job < 1) throw InputError("--threads-per-job must be at least 1");
  const std::filesystem::path out = o.out.empty() ? std::filesystem::path("out") / o.file.stem() : o.out;
  const SweepPlan plan = plan_sweep(o.file, out);
  // The runs are this binary, so that a sweep runs the dembreak it was started as.
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");

  if (o.print_commands) {
    const std::map<std::string, SweepRunKind> phases{
        {"genesis", SweepRunKind::genesis}, {"controls", SweepRunKind::control}, {"cases", SweepRunKind::case_run}};
    for (const SweepRun& run : plan.runs)
      if (o.phase.empty() || phases.at(o.phase) == run.kind)
        std::cout << shell_command(sweep_run_command(run, exe, o.threads_per_job)) << '\n';
    return 0;
  }

  std::filesystem::create_directories(plan.out);
  // A run's scenario resolves the same until its inputs change: kept once resolved (the launch
  // and the table ask for it). One that cannot be resolved yet (its genesis has not run) is asked
  // again.
  std::map<std::filesystem::path, std::string> resolved;
  const SweepResolver resolve = [&](const SweepRun& run) -> SweepResolution {
    if (const auto it = resolved.find(run.dir); it != resolved.end()) return {it->second, ""};
    try {
      const Scenario sc = load_scenario(run.scenario, run.overrides);
      return {resolved.emplace(run.dir, resolved_scenario_text(sc)).first->second, ""};
    } catch (const std::exception& e) {
      return {std::nullopt, e.what()};
    }
  };

  int code = 0;
  if (!o.collect) {
    const SweepLock lock(plan.out);
    SweepExecution ex;
    ex.exe = exe;
    ex.threads_per_job = o.threads_per_job;
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    ex.jobs = o.jobs > 0 ? o.jobs : std::max<std::size_t>(1, cores / static_cast<std::size_t>(o.threads_per_job));
    ex.progress = !o.quiet;
    const SweepOutcome r = execute_sweep(plan, ex, resolve);
    if (r.signal != 0) {
      std::fprintf(stderr,
                   "dembreak: sweep stopped by signal %d; run the same command again to continue: finished runs are "
                   "kept, stopped ones resume from their checkpoints\n",
                   r.signal);
      return 128 + r.signal;
    }
    if (!o.quiet)
      std::printf("sweep: %zu runs run, %zu done before, %zu failed\n", r.ran, r.done_before, r.failures.size());
    if (!r.failures.empty()) {
      code = sweep_failed_exit_code;
      std::string list;
      for (const SweepFailure& f : r.failures)
        list += fmt::format("\n  {} {} ({})", sweep_run_kind_name(plan.runs[f.run].kind), plan.runs[f.run].name,
                            f.exit_code >= 0 ? fmt::format("exit {}", f.exit_code) : std::string("not run"));
      std::fprintf(stderr, "dembreak: sweep: %zu runs failed (their stderr.log in their folders):%s\n",
                   r.failures.size(), list.c_str());
    }
  }
  const SweepTable table = collect_sweep(plan, resolve);
  write_file_atomically(plan.out / "sweep.csv", table.csv);
  if (!o.quiet)
    for (const std::string& n : table.notes) std::fprintf(stderr, "sweep: %s\n", n.c_str());
  if (!o.quiet)
    std::printf("sweep: %zu of %zu cases in %s\n", table.rows, plan.case_runs.size(),
                (plan.out / "sweep.csv").string().c_str());
  std::fflush(stdout);
  if (o.figures && table.rows > 0 && !plot_figures(plan, o.quiet)) code = sweep_failed_exit_code;
  return code;
}

}  // namespace dembreak
