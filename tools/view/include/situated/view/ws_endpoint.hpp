#pragma once
// A WebSocket and HTTP endpoint on one port (websocketpp over standalone asio), polled from the
// caller's thread. websocketpp does not compile as C++20, so this header is plain C++17 and
// hides it: clients are numbers, messages strings.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace situated::view {

class WsEndpoint {
 public:
  struct HttpReply {
    int status = 404;
    std::string content_type = "text/plain; charset=utf-8";
    std::string body = "not found\n";
  };
  struct Handlers {
    std::function<bool()> admit;                       // may another client connect?
    std::function<HttpReply(const std::string& method, const std::string& resource)> http;  // plain HTTP
    std::function<void(uint64_t client, const std::string& resource)> open;  // resource: "/", "/json", ...
    std::function<void(uint64_t client)> close;
    std::function<void(uint64_t client, const std::string& payload, bool binary)> message;
  };

  // Listens on bind:port (0: any free port); a WebSocket client must ask for `subprotocol`.
  // Throws std::runtime_error naming the address if it can't.
  WsEndpoint(const std::string& bind, uint16_t port, std::string subprotocol, Handlers handlers);
  ~WsEndpoint();
  WsEndpoint(const WsEndpoint&) = delete;
  WsEndpoint& operator=(const WsEndpoint&) = delete;

  uint16_t port() const;
  void poll();  // runs what is ready, without blocking
  void send_text(uint64_t client, const std::string& text);
  void send_binary(uint64_t client, const uint8_t* data, size_t size);
  // Bytes handed to the connection and not yet written to its socket (0: no such client).
  size_t buffered(uint64_t client) const;
  void close_all(const std::string& reason);  // stop listening, close every client
  size_t clients() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace situated::view
