// Runs the real `crawler` program (CRAWLER_EXE) as a child process for the tests in tests/app
// (and reads and writes the files it works on):
// stdout and stderr captured through pipes, stdin /dev/null, a hang guard (a generous kill
// time, not a timing check), and the conditions a user meets that a test must create on
// purpose: another working folder, a file-size limit (RLIMIT_FSIZE: every write past it fails
// with EFBIG, "File too large", as on a full disk), and a signal sent once stdout shows a line.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace crawler::testing {

struct Invocation {
  std::vector<std::string> args;
  std::filesystem::path cwd;      // empty: this process's
  double guard_seconds = 300.0;   // killed (SIGKILL) after this: `hung`
  long file_size_limit = -1;      // bytes, RLIMIT_FSIZE; -1: none
  int signal = 0;                 // sent once stdout contains `signal_after`
  std::string signal_after;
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
};

inline Outcome runCrawler(const Invocation& run) {
  std::vector<std::string> s{CRAWLER_EXE};
  s.insert(s.end(), run.args.begin(), run.args.end());
  std::vector<char*> argv;
  for (auto& a : s) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out[2], err[2];
  Outcome r;
  if (::pipe(out) != 0 || ::pipe(err) != 0) return r;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    ::close(out[0]);
    ::close(err[0]);
    if (!run.cwd.empty() && ::chdir(run.cwd.c_str()) != 0) ::_exit(126);
    if (run.file_size_limit >= 0) {
      // ignored, SIGXFSZ does not kill: the write fails with EFBIG (kept across exec)
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit lim{static_cast<rlim_t>(run.file_size_limit),
                       static_cast<rlim_t>(run.file_size_limit)};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(run.guard_seconds));
  bool open_out = true, open_err = true, signalled = false;
  while (open_out || open_err) {
    if (Clock::now() > deadline) {
      r.hung = true;
      break;
    }
    pollfd p[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
    if (::poll(p, 2, 100) <= 0) continue;
    for (int k = 0; k < 2; ++k) {
      const bool is_open = k == 0 ? open_out : open_err;
      if (!is_open || !(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = ::read(p[k].fd, buf, sizeof buf);
      if (n > 0)
        (k == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      else
        (k == 0 ? open_out : open_err) = false;
    }
    if (run.signal && !signalled && r.out.find(run.signal_after) != std::string::npos) {
      ::kill(pid, run.signal);
      signalled = true;
    }
  }
  ::close(out[0]);
  ::close(err[0]);
  int status = 0;
  if (r.hung) ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  r.exited = !r.hung && WIFEXITED(status);
  r.code = r.exited ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return r;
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

inline Outcome runCrawler(std::vector<std::string> args) {
  Invocation run;
  run.args = std::move(args);
  return runCrawler(run);
}

}  // namespace crawler::testing
