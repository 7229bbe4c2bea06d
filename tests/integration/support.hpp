#pragma once
// Shared by the integration tests: per-test output folders and services started by PID.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <thread>
#include <fstream>
#include <string>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include "situated/launch/process.hpp"

namespace situated::test {

// build/<preset>/test-runs/<name>, emptied.
inline std::filesystem::path out_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(SITUATED_BIN_DIR) / ".." / "test-runs" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The last `lines` lines of the `files` most recently written *.log files under `root` (the
// services' logs of a run), each under its path: what a failed or hung run was doing.
inline std::string log_tails(const std::filesystem::path& root, size_t lines = 12, size_t files = 8) {
  namespace fs = std::filesystem;
  std::vector<std::pair<fs::file_time_type, fs::path>> logs;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file() && it->path().extension() == ".log") logs.emplace_back(it->last_write_time(), it->path());
  std::sort(logs.begin(), logs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  if (logs.size() > files) logs.resize(files);
  std::string out;
  for (const auto& [when, path] : logs) {
    std::vector<std::string> text;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
      text.push_back(line);
      if (text.size() > lines) text.erase(text.begin());
    }
    out += "== " + path.string() + "\n";
    for (const std::string& line : text) out += line + "\n";
  }
  return out;
}

// Polls done() every `period` until it is true (true) or `timeout` has passed (false).
inline bool wait_for(const std::function<bool()>& done, std::chrono::milliseconds timeout,
                     std::chrono::milliseconds period = std::chrono::milliseconds(100)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(period);
  }
  return true;
}

// Starts the service <name> of this build with its output in out/<name>.log; stopped by its
// PID when the returned Process goes out of scope.
inline launch::Process start_service(const std::string& name, const std::filesystem::path& out,
                                     std::vector<std::string> args) {
  return launch::Process(launch::service_spec(name, std::move(args), out.string()));
}

// Runs `situated ARGS...` of this build with its output in out/<log_name>; stopped by its PID
// when the returned Process goes out of scope.
inline launch::Process start_situated(const std::filesystem::path& out, const std::string& log_name,
                                      std::vector<std::string> args) {
  return launch::Process(launch::ProcessSpec{"situated", launch::find_binary("situated"), std::move(args),
                                             (out / log_name).string(), {}});
}

// One HTTP exchange with 127.0.0.1:port on a fresh TCP connection: what the server sent until
// it closed (ask for "Connection: close") or 5 s passed. With fd, it stops at the end of the
// headers and the socket stays open (a WebSocket handshake), returned in *fd.
inline std::string http_exchange(uint16_t port, const std::string& request, int* fd = nullptr) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval tv{5, 0};
  ::setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    return "";
  }
  (void)!::write(s, request.data(), request.size());
  std::string got;
  char buf[4096];
  while (fd == nullptr || got.find("\r\n\r\n") == std::string::npos) {
    const ssize_t n = ::read(s, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
  }
  if (fd) *fd = s;
  else ::close(s);
  return got;
}

}  // namespace situated::test
