#pragma once
// Child processes started by situated (experiments, tests, the launcher): each is ended only
// by its own PID, SIGTERM first and SIGKILL after a grace period, and always reaped.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace situated::launch {

struct ProcessSpec {
  std::string name;                  // for messages
  std::string program;               // path of the executable
  std::vector<std::string> args;     // without argv[0]
  std::string log_file;              // stdout and stderr go here ("" : inherit)
  std::vector<std::string> env;      // extra "KEY=VALUE" entries
  bool own_process_group = false;    // in a process group of its own: a terminal's Ctrl-C reaches only
                                     // the launcher, which then stops it in order
};

class Process {
 public:
  explicit Process(const ProcessSpec& spec);  // starts it; throws std::runtime_error if it can't
  ~Process();                                 // stop() if still running
  Process(Process&&) noexcept;
  Process& operator=(Process&&) noexcept;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  bool running();                                  // reaps it if it has exited
  std::optional<int> exit_code() const { return exit_code_; }  // 128+signal if killed
  // SIGTERM, wait up to grace, then SIGKILL; returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  // Waits for it to exit by itself; nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);

 private:
  void reap(int status);
  std::string name_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

// Directory of the running executable (to find sibling binaries in build/<preset>/bin).
std::string executable_dir();
// A sibling binary of the running executable, or of SITUATED_BIN_DIR when set.
std::string find_binary(const std::string& name);
// A situated binary (found by find_binary) with its output in <log_dir>/<name>.log; an old log
// of that name is removed first.
ProcessSpec service_spec(const std::string& name, std::vector<std::string> args, const std::string& log_dir);

}  // namespace situated::launch
