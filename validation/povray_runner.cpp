// POV-Ray process handling with fork/execvp and waitpid.
#include "validation/povray_runner.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string_view>
#include <thread>

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace phong {

namespace fs = std::filesystem;

fs::path find_povray() {
  if (const char* env = std::getenv("PHONG_POVRAY"); env && *env) return fs::path(env);
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir) / "povray";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

namespace {

// The POV-Ray processes running, for end_povray_runs: a slot holds a pid (0: free) from just
// after its fork until just before it is reaped, so a pid found here is never one the system
// has given to another process since. `forking` counts the runs between deciding to fork and
// recording the pid, which end_povray_runs waits out; `ending` (set by it) stops new forks.
constinit std::atomic<pid_t> running[kRecordedPovrayRuns]{};
constinit std::atomic<int> forking{0};
constinit std::atomic<bool> ending{false};

std::atomic<pid_t>* record_run(pid_t pid) {
  for (std::atomic<pid_t>& slot : running) {
    pid_t free = 0;
    if (slot.compare_exchange_strong(free, pid)) return &slot;
  }
  return nullptr;
}

// Waits for `pid` to end and returns its status (-1 if it was reaped elsewhere: by
// end_povray_runs): until it may be reaped (WNOWAIT), when its slot is freed, then reaps it.
int wait_for_run(pid_t pid, std::atomic<pid_t>* slot) {
  siginfo_t info{};
  while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) != 0)
    if (errno != EINTR) break;
  if (slot != nullptr) slot->store(0);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return status;
}

std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "\n  | " + all[i];
  return out;
}

// POV-Ray 3.7 gives up when its render thread has not started within a fixed time, which
// happens on a loaded machine ("Timed out waiting for worker thread startup", exit status 1,
// nothing rendered): such a run is started again, up to this many times in all.
constexpr int kStartupAttempts = 3;
constexpr std::string_view kStartupTimeout = "Timed out waiting for worker thread startup";

bool startup_timed_out(const fs::path& log) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(kStartupTimeout) != std::string::npos) return true;
  return false;
}

Diagnostics run_povray_once(const fs::path& povray, std::vector<std::string>& args, const fs::path& input,
                            const fs::path& output, const fs::path& log, int attempt) {
  std::vector<char*> argv;
  std::string program = povray.string();
  argv.push_back(program.data());
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return {{log.string(), "cannot create the POV-Ray log file"}};
  // From the decision to fork until the pid is recorded, end_povray_runs waits (`forking`), and
  // this thread takes no signal: a handler running end_povray_runs here would wait for itself.
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &previous);
  ++forking;
  const pid_t pid = ending ? -1 : fork();
  if (pid == 0) {
    // A process group of its own, killed whole by end_povray_runs; a terminal's Ctrl-C reaches
    // phong alone, which ends it. Every signal handled as exec will leave it (phong's handlers
    // back to the default, ignored ones ignored) before any is let in.
    setpgid(0, 0);
    for (int s = 1; s < NSIG; ++s) {
      struct sigaction action {};
      if (sigaction(s, nullptr, &action) != 0 || action.sa_handler == SIG_IGN || action.sa_handler == SIG_DFL)
        continue;
      action.sa_handler = SIG_DFL;
      action.sa_flags &= ~SA_SIGINFO;
      sigaction(s, &action, nullptr);
    }
    sigprocmask(SIG_SETMASK, &previous, nullptr);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    const int null_in = open("/dev/null", O_RDONLY);
    if (null_in >= 0) dup2(null_in, STDIN_FILENO);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  std::atomic<pid_t>* slot = nullptr;
  if (pid > 0) {
    setpgid(pid, pid);  // as the child does, so that a kill of the group cannot come first
    slot = record_run(pid);
  }
  --forking;
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  close(fd);
  if (pid < 0)
    return {{povray.string(), ending ? "not started: phong is ending" : "cannot start POV-Ray (fork failed)"}};
  const int status = wait_for_run(pid, slot);
  if (status < 0) return {{povray.string(), "POV-Ray was ended by phong"}};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    return {{povray.string(), "cannot run POV-Ray (is the Debian package povray installed?); log " + log.string()}};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                                : "exited with status " + std::to_string(WEXITSTATUS(status));
    const std::string attempts = attempt > 1 ? " (attempt " + std::to_string(attempt) + ")" : "";
    return {{input.string(), "POV-Ray " + how + attempts + "; log " + log.string() + ":" + log_tail(log, 12)}};
  }
  if (!fs::exists(output)) return {{input.string(), "POV-Ray wrote no image; log " + log.string() + ":" + log_tail(log, 12)}};
  return {};
}

}  // namespace

void end_povray_runs() {
  ending = true;
  // Runs on other threads between their fork and its record: a few instructions each.
  while (forking > 0) {
  }
  for (const std::atomic<pid_t>& slot : running)
    if (const pid_t pid = slot.load(); pid > 0) kill(-pid, SIGKILL);
  for (const std::atomic<pid_t>& slot : running)
    if (const pid_t pid = slot.load(); pid > 0) waitpid(pid, nullptr, 0);
}

Diagnostics run_povray(const fs::path& povray, std::vector<std::string> args, const fs::path& input,
                       const fs::path& output, const fs::path& log) {
  for (int attempt = 1;; ++attempt) {
    Diagnostics errors = run_povray_once(povray, args, input, output, log, attempt);
    if (errors.empty() || attempt == kStartupAttempts || !startup_timed_out(log)) return errors;
  }
}

void run_povray_jobs(const fs::path& povray, std::vector<PovrayJob>& jobs, int concurrency,
                     const std::function<void()>& done) {
  std::atomic<std::size_t> next{0};
  std::mutex report;
  const auto work = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      PovrayJob& job = jobs[i];
      job.errors = run_povray(povray, job.args, job.input, job.output, job.log);
      if (done) {
        const std::lock_guard lock(report);
        done();
      }
    }
  };
  const auto threads = std::min(jobs.size(), static_cast<std::size_t>(std::max(concurrency, 1)));
  std::vector<std::jthread> runners;
  for (std::size_t t = 1; t < threads; ++t) runners.emplace_back(work);
  work();
}

}  // namespace phong
