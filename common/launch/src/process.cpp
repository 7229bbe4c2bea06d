#include "situated/launch/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace situated::launch {

Process::Process(const ProcessSpec& spec) : name_(spec.name) {
  std::vector<std::string> argv_s;
  argv_s.push_back(spec.program);
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) env_s.emplace_back(*e);
  // A situated service ends with the process that started it, even one that crashed
  // (service::run_service asks the kernel for SIGTERM when this PID goes away).
  std::vector<std::string> env_extra{"SITUATED_PARENT_PID=" + std::to_string(getpid())};
  env_extra.insert(env_extra.end(), spec.env.begin(), spec.env.end());
  for (const auto& kv : env_extra) {
    const std::string key = kv.substr(0, kv.find('=') + 1);
    std::erase_if(env_s, [&](const std::string& e) { return e.rfind(key, 0) == 0; });
    env_s.push_back(kv);
  }
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!spec.log_file.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, spec.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  // Children start with the default signal mask, whatever the parent blocks.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  short flags = POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF;
  if (spec.own_process_group) {
    posix_spawnattr_setpgroup(&attr, 0);
    flags |= POSIX_SPAWN_SETPGROUP;
  }
  posix_spawnattr_setflags(&attr, flags);
  const int rc = posix_spawn(&pid_, spec.program.c_str(), &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + spec.name + " (" + spec.program + "): " + std::strerror(rc));
}

Process::~Process() {
  if (pid_ > 0 && !exit_code_) stop(std::chrono::milliseconds(3000));
}

Process::Process(Process&& o) noexcept : name_(std::move(o.name_)), pid_(o.pid_), exit_code_(o.exit_code_) { o.pid_ = -1; }
Process& Process::operator=(Process&& o) noexcept {
  if (this != &o) {
    if (pid_ > 0 && !exit_code_) stop();
    name_ = std::move(o.name_);
    pid_ = o.pid_;
    exit_code_ = o.exit_code_;
    o.pid_ = -1;
  }
  return *this;
}

void Process::reap(int status) {
  if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) exit_code_ = 128 + WTERMSIG(status);
  else exit_code_ = -1;
}

bool Process::running() {
  if (pid_ <= 0 || exit_code_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reap(status);
    return false;
  }
  return r == 0;
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

int Process::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return -1;
  if (running()) {
    ::kill(pid_, SIGTERM);
    if (!wait(grace)) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      if (waitpid(pid_, &status, 0) == pid_) reap(status);
    }
  }
  return exit_code_.value_or(-1);
}

std::string executable_dir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

std::string find_binary(const std::string& name) {
  if (const char* d = std::getenv("SITUATED_BIN_DIR"); d && *d) {
    const std::string p = std::string(d) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  const std::string p = executable_dir() + "/" + name;
  if (::access(p.c_str(), X_OK) == 0) return p;
  throw std::runtime_error("cannot find the executable '" + name + "' next to " + executable_dir() +
                           " (set SITUATED_BIN_DIR)");
}

ProcessSpec service_spec(const std::string& name, std::vector<std::string> args, const std::string& log_dir) {
  std::filesystem::create_directories(log_dir);
  ProcessSpec s;
  s.name = name;
  s.program = find_binary(name);
  s.args = std::move(args);
  s.log_file = (std::filesystem::path(log_dir) / (name + ".log")).string();
  std::filesystem::remove(s.log_file);
  return s;
}

}  // namespace situated::launch
