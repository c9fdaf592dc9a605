// Runs the real `crawler` program (CRAWLER_EXE) as a child process for the tests in tests/app
// (and reads and writes the files it works on). The one process runner of these tests:
//   - stdout and stderr captured through pipes, stdin /dev/null; or all three on a
//     pseudo-terminal (`terminal`: what a user at a terminal sees, stderr mixed into stdout);
//   - the environment of this process, with variables removed or set (`unset_env`, `set_env`);
//   - a hang guard (a generous kill time, not a timing check);
//   - the conditions a user meets that a test must create on purpose: another working folder, a
//     file-size limit (RLIMIT_FSIZE: every write past it fails with EFBIG, "File too large", as
//     on a full disk), a signal sent once stdout shows a line;
//   - a Child that keeps running while the test watches it (its output, its files) and
//     signals or kills it at a moment the test chooses.
// runCrawler(run) is Child(run).wait().
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace crawler::testing {

struct Invocation {
  std::vector<std::string> args;
  std::filesystem::path cwd;      // empty: this process's
  double guard_seconds = 300.0;   // killed (SIGKILL) after this: `hung`
  long file_size_limit = -1;      // bytes, RLIMIT_FSIZE; -1: none
  int signal = 0;                 // runCrawler: sent once stdout contains `signal_after`
  std::string signal_after;
  // The child's environment: this process's without the variables named in `unset_env`, with
  // those of `set_env` (NAME, VALUE) set.
  std::vector<std::string> unset_env;
  std::vector<std::pair<std::string, std::string>> set_env;
  // stdin, stdout and stderr on a pseudo-terminal of this size instead of /dev/null and pipes;
  // everything the child writes is then in Outcome::out (and "\n" arrives as "\r\n").
  bool terminal = false;
  unsigned short terminal_rows = 40, terminal_cols = 160;
};

struct Outcome {
  bool exited = false;  // by exit(), not by a signal or the guard
  int code = -1;        // exit code when exited
  int signal = 0;       // the signal that ended it, when not exited
  bool hung = false;
  std::string out, err;
  // exit code 2 or `code`, exactly one line on stderr that starts "crawler: " and holds `text`
  bool oneLineError(int expected_code, const std::string& text) const {
    return exited && code == expected_code && !err.empty() && err.back() == '\n' &&
           err.find('\n') == err.size() - 1 && err.rfind("crawler: ", 0) == 0 &&
           err.find(text) != std::string::npos;
  }
  // ended by exit code 0
  bool ok() const { return exited && code == 0; }
  // ended by `sig` sent by the test (not by the hang guard)
  bool killedBy(int sig) const { return !exited && !hung && signal == sig; }
};

// A running `crawler` child. Its output is read into out() and err() whenever the test waits on
// it (so a full pipe never stalls it). Destroying a Child that still runs kills it (SIGKILL).
class Child {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Child(const Invocation& run)
      : deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(run.guard_seconds))) {
    // everything the child needs is made before fork(): it only makes system calls
    std::vector<std::string> argv_s{CRAWLER_EXE};
    argv_s.insert(argv_s.end(), run.args.begin(), run.args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e) {
      const std::string entry(*e);
      const std::string name = entry.substr(0, entry.find('='));
      bool drop = false;
      for (const std::string& u : run.unset_env) drop = drop || u == name;
      for (const auto& s : run.set_env) drop = drop || s.first == name;
      if (!drop) env_s.push_back(entry);
    }
    for (const auto& s : run.set_env) env_s.push_back(s.first + "=" + s.second);
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    const std::string cwd = run.cwd.string();
    const long limit = run.file_size_limit;

    auto exec = [&]() {  // in the child
      if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
      if (limit >= 0) {
        // ignored, SIGXFSZ does not kill: the write fails with EFBIG (kept across exec)
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit lim{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
        ::setrlimit(RLIMIT_FSIZE, &lim);
      }
      ::execve(argv[0], argv.data(), envp.data());
      ::_exit(127);
    };
    if (run.terminal) {
      winsize ws{};
      ws.ws_row = run.terminal_rows;
      ws.ws_col = run.terminal_cols;
      int master = -1;
      pid_ = ::forkpty(&master, nullptr, nullptr, &ws);
      if (pid_ == 0) exec();
      if (pid_ > 0) fds_.push_back({master, &outcome_.out});
      return;
    }
    int out[2], err[2];
    if (::pipe(out) != 0) return;
    if (::pipe(err) != 0) {
      ::close(out[0]);
      ::close(out[1]);
      return;
    }
    pid_ = ::fork();
    if (pid_ == 0) {
      const int in = ::open("/dev/null", O_RDONLY);
      ::dup2(in, 0);
      ::dup2(out[1], 1);
      ::dup2(err[1], 2);
      ::close(out[0]);
      ::close(err[0]);
      exec();
    }
    ::close(out[1]);
    ::close(err[1]);
    if (pid_ < 0) {
      ::close(out[0]);
      ::close(err[0]);
      return;
    }
    fds_.push_back({out[0], &outcome_.out});
    fds_.push_back({err[0], &outcome_.err});
  }

  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    for (const auto& f : fds_)
      if (f.first >= 0) ::close(f.first);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  bool running() const { return started() && !reaped_; }
  const std::string& out() const { return outcome_.out; }
  const std::string& err() const { return outcome_.err; }

  // Sends `sig` to the child while it runs (not after it was reaped: its pid may be reused).
  void kill(int sig) {
    if (running()) ::kill(pid_, sig);
  }

  // Reads the child's output and checks for its end, every 0.5 ms or so, until `until()` holds
  // (returns true; the child keeps running) or the child has ended (false: outcome() holds how).
  // Past the guard time the child is killed: false, outcome().hung.
  template <class Until>
  bool runUntil(Until until) {
    while (true) {
      if (!running()) return false;
      if (endedNow()) return false;
      if (until()) return true;
      if (Clock::now() > deadline_) {
        hang();
        return false;
      }
      pump(500);
    }
  }

  // Until the child has ended and its output is read (the guard kills it: `hung`).
  const Outcome& wait() {
    if (!running()) return outcome_;
    while (anyOpen()) {
      if (Clock::now() > deadline_) {
        hang();
        return outcome_;
      }
      pump(100000);
    }
    reap(0);
    return outcome_;
  }
  // How it ended (meaningful once runUntil returned false or wait returned).
  const Outcome& outcome() const { return outcome_; }

 private:
  bool anyOpen() const {
    for (const auto& f : fds_)
      if (f.first >= 0) return true;
    return false;
  }

  // Waits up to `micros` for output, reads what there is; EOF (or, on a pty master, EIO once
  // the child has gone) closes that stream.
  void pump(long micros) {
    std::vector<pollfd> p;
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < fds_.size(); ++i)
      if (fds_[i].first >= 0) {
        p.push_back({fds_[i].first, POLLIN, 0});
        idx.push_back(i);
      }
    const timespec t{micros / 1000000, (micros % 1000000) * 1000};
    if (p.empty()) {
      ::nanosleep(&t, nullptr);
      return;
    }
    if (::ppoll(p.data(), p.size(), &t, nullptr) <= 0) return;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      auto& f = fds_[idx[k]];
      char buf[4096];
      const ssize_t n = ::read(f.first, buf, sizeof buf);
      if (n > 0) {
        f.second->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(f.first);
        f.first = -1;
      }
    }
  }

  // Whether the child has ended (then reaped, its remaining output read).
  bool endedNow() {
    if (!reap(WNOHANG)) return false;
    while (anyOpen() && Clock::now() <= deadline_) pump(100000);
    return true;
  }

  // waitpid with `flags`; true once the child is reaped (and outcome_ says how it ended).
  bool reap(int flags) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, flags);
    if (r != pid_) return false;
    reaped_ = true;
    outcome_.exited = !outcome_.hung && WIFEXITED(status);
    outcome_.code = outcome_.exited ? WEXITSTATUS(status) : -1;
    outcome_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    return true;
  }

  void hang() {
    outcome_.hung = true;
    ::kill(pid_, SIGKILL);
    reap(0);
  }

  Clock::time_point deadline_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::vector<std::pair<int, std::string*>> fds_;
  Outcome outcome_;
};

inline Outcome runCrawler(const Invocation& run) {
  Child c(run);
  if (!c.started()) return {};
  if (run.signal) {
    if (c.runUntil([&] { return c.out().find(run.signal_after) != std::string::npos; }))
      c.kill(run.signal);
  }
  return c.wait();
}

inline Outcome runCrawler(std::vector<std::string> args) {
  Invocation run;
  run.args = std::move(args);
  return runCrawler(run);
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` into `p`, its folder created first.
inline void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace crawler::testing
