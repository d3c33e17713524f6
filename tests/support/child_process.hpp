#pragma once
// Real child processes for integration tests (the one helper of every test folder): spawn with arguments and
// extra environment, wait with a timeout, signal, and capture the output into a file or read it from a pipe.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace bikesim::test {

// Where a child's stdout and stderr go when not to a log file: a pipe this process reads (read_line(),
// wait_for_output(), output()); with_stderr = false leaves stderr on ours (so a test's log still shows it).
struct PipeOutput {
  bool with_stderr = true;
};

// A real child process: posix_spawn with arguments and extra environment, its output to a log file or a pipe,
// signals, waits with a timeout. The destructor kills (SIGKILL) and reaps a child still running.
class ChildProcess {
 public:
  // `env` entries "KEY=VALUE" are added to (and override) the current environment. stdout/stderr go to
  // `log_path` when given.
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env = {},
               const std::string& log_path = "") {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!log_path.empty()) {
      posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
    start(argv, env, actions);
  }
  // (PipeOutput first: a call with a braced second argument can only mean the environment of the other one.)
  ChildProcess(PipeOutput pipe, const std::vector<std::string>& argv,
               const std::vector<std::string>& env = {}) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    if (pipe.with_stderr) posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    out_fd_ = fds[0];
    try {
      start(argv, env, actions);
    } catch (...) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw;
    }
    ::close(fds[1]);
    fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (!exited_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    if (out_fd_ >= 0) ::close(out_fd_);
  }

  [[nodiscard]] pid_t pid() const { return pid_; }
  void signal(int sig) const { ::kill(pid_, sig); }

  // The exit status (WEXITSTATUS; 128 + signal when killed), or nothing on timeout.
  std::optional<int> wait_for(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      pump();  // a full pipe would stop the child
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) return reaped(status);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }
  // As wait_for(), but a child still running after `timeout` is killed (SIGKILL): then 128 + SIGKILL.
  int wait(std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    if (const auto code = wait_for(timeout)) return *code;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pump();
    return reaped(status);
  }
  [[nodiscard]] bool running() {
    int status = 0;
    if (exited_) return false;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return true;
    reaped(status);  // never kill a reaped (and maybe reused) pid later
    return false;
  }

  // With PipeOutput: everything the child wrote so far (read without blocking).
  const std::string& output() {
    pump();
    return output_;
  }
  // With PipeOutput: waits until `text` appears in the output; false on timeout or when the child closed it
  // first.
  bool wait_for_output(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const bool eof = pump();
      if (output_.find(text) != std::string::npos) return true;
      if (eof) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  // With PipeOutput: the next line of the output (without its newline), or empty after `timeout` / at the
  // end.
  std::string read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (const auto nl = output_.find('\n', line_start_); nl != std::string::npos) {
        std::string line = output_.substr(line_start_, nl - line_start_);
        line_start_ = nl + 1;
        return line;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now())
              .count();
      if (left <= 0 || out_fd_ < 0) return {};
      pollfd p{out_fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left)) > 0) pump();
    }
  }

 private:
  void start(const std::vector<std::string>& argv, const std::vector<std::string>& env,
             posix_spawn_file_actions_t& actions) {
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry(*e);
      bool overridden = false;
      for (const auto& extra : env)
        if (entry.substr(0, entry.find('=') + 1) == extra.substr(0, extra.find('=') + 1)) overridden = true;
      if (!overridden) environment.push_back(entry);
    }
    environment.insert(environment.end(), env.begin(), env.end());
    std::vector<char*> args, envp;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const auto& e : environment) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);
    const int e = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (e != 0) throw std::runtime_error("cannot start " + argv.at(0) + ": " + std::strerror(e));
  }
  int reaped(int status) {
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // Reads what the pipe holds without blocking; true once it reached the end (or there is no pipe).
  bool pump() {
    if (out_fd_ < 0) return true;
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(out_fd_, buf, sizeof(buf));
      if (n > 0) {
        output_.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) {
        ::close(out_fd_);
        out_fd_ = -1;
        return true;
      }
      return false;  // EAGAIN: nothing more now
    }
  }

  pid_t pid_ = -1;
  bool exited_ = false;
  int out_fd_ = -1;
  std::string output_;
  std::size_t line_start_ = 0;  // read_line()'s position in output_
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A unique name for files of this test process (shm, sockets, logs).
inline std::string unique_name(const std::string& stem) {
  return stem + "-" + std::to_string(::getpid()) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count() % 1000000007);
}

// Waits until the file `path` contains `text` (a log line of a child process).
inline bool wait_for_text(const std::string& path, const std::string& text,
                          std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// A program run to its end: its exit status (-1: still running after the timeout, then killed) and what it
// wrote to stdout and stderr.
struct ProgramRun {
  int status = -1;
  std::string output;
};

// Runs `argv` for at most `timeout`, its output through a log file /tmp/<stem>-<unique>.log (removed
// afterwards).
inline ProgramRun run_program(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                              const std::string& stem) {
  const std::string log = "/tmp/" + unique_name(stem) + ".log";
  ProgramRun r;
  {
    ChildProcess p(argv, {}, log);
    r.status = p.wait_for(timeout).value_or(-1);
  }  // a child still running is killed here, before its log is read
  r.output = read_file(log);
  std::remove(log.c_str());
  return r;
}

}  // namespace bikesim::test
