#include "situated/view/ws_endpoint.hpp"

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <vector>

namespace situated::view {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
}  // namespace

struct WsEndpoint::Impl {
  Server server;
  std::string subprotocol;
  Handlers handlers;
  uint64_t next_id = 1;
  std::map<Handle, uint64_t, std::owner_less<Handle>> ids;
  std::map<uint64_t, Handle> handles;

  void forget(Handle h) {
    const auto it = ids.find(h);
    if (it == ids.end()) return;
    const uint64_t id = it->second;
    handles.erase(id);
    ids.erase(it);
    if (handlers.close) handlers.close(id);
  }

  bool validate(Handle h) {
    Server::connection_ptr con = server.get_con_from_hdl(h);
    const std::vector<std::string>& asked = con->get_requested_subprotocols();
    if (std::find(asked.begin(), asked.end(), subprotocol) == asked.end()) {
      con->set_status(websocketpp::http::status_code::bad_request, "subprotocol " + subprotocol + " required");
      return false;
    }
    if (handlers.admit && !handlers.admit()) {
      con->set_status(websocketpp::http::status_code::service_unavailable, "too many clients");
      return false;
    }
    con->select_subprotocol(subprotocol);
    return true;
  }

  void http(Handle h) {
    Server::connection_ptr con = server.get_con_from_hdl(h);
    const HttpReply reply = handlers.http ? handlers.http(con->get_request().get_method(), con->get_resource()) : HttpReply{};
    con->set_body(reply.body);
    con->append_header("Content-Type", reply.content_type);
    con->set_status(static_cast<websocketpp::http::status_code::value>(reply.status));
  }
};

WsEndpoint::WsEndpoint(const std::string& bind, uint16_t port, std::string subprotocol, Handlers handlers)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.subprotocol = std::move(subprotocol);
  m.handlers = std::move(handlers);
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  m.server.init_asio();
  m.server.set_reuse_addr(true);
  m.server.set_validate_handler([&m](Handle h) { return m.validate(h); });
  m.server.set_http_handler([&m](Handle h) { m.http(h); });
  m.server.set_open_handler([&m](Handle h) {
    const uint64_t id = m.next_id++;
    m.ids[h] = id;
    m.handles[id] = h;
    if (m.handlers.open) m.handlers.open(id, m.server.get_con_from_hdl(h)->get_resource());
  });
  m.server.set_close_handler([&m](Handle h) { m.forget(h); });
  m.server.set_fail_handler([&m](Handle h) { m.forget(h); });
  m.server.set_message_handler([&m](Handle h, Server::message_ptr msg) {
    const auto it = m.ids.find(h);
    if (it == m.ids.end() || !m.handlers.message) return;
    m.handlers.message(it->second, msg->get_payload(), msg->get_opcode() == websocketpp::frame::opcode::binary);
  });
  websocketpp::lib::asio::error_code ec;
  const auto address = websocketpp::lib::asio::ip::make_address(bind, ec);
  if (ec) throw std::runtime_error("'" + bind + "' is not an IP address");
  m.server.listen(websocketpp::lib::asio::ip::tcp::endpoint(address, port), ec);
  if (ec) throw std::runtime_error("cannot listen on " + bind + ":" + std::to_string(port) + ": " + ec.message());
  m.server.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept on " + bind + ":" + std::to_string(port) + ": " + ec.message());
}

WsEndpoint::~WsEndpoint() {
  websocketpp::lib::error_code ec;
  if (impl_->server.is_listening()) impl_->server.stop_listening(ec);
}

uint16_t WsEndpoint::port() const {
  websocketpp::lib::asio::error_code ec;
  return impl_->server.get_local_endpoint(ec).port();
}

void WsEndpoint::poll() { impl_->server.poll(); }

void WsEndpoint::send_text(uint64_t client, const std::string& text) {
  const auto it = impl_->handles.find(client);
  if (it == impl_->handles.end()) return;
  websocketpp::lib::error_code ec;
  impl_->server.send(it->second, text, websocketpp::frame::opcode::text, ec);
}

void WsEndpoint::send_binary(uint64_t client, const uint8_t* data, size_t size) {
  const auto it = impl_->handles.find(client);
  if (it == impl_->handles.end()) return;
  websocketpp::lib::error_code ec;
  impl_->server.send(it->second, data, size, websocketpp::frame::opcode::binary, ec);
}

size_t WsEndpoint::buffered(uint64_t client) const {
  const auto it = impl_->handles.find(client);
  if (it == impl_->handles.end()) return 0;
  websocketpp::lib::error_code ec;
  Server::connection_ptr con = impl_->server.get_con_from_hdl(it->second, ec);
  return ec || !con ? 0 : con->get_buffered_amount();
}

void WsEndpoint::close_all(const std::string& reason) {
  websocketpp::lib::error_code ec;
  if (impl_->server.is_listening()) impl_->server.stop_listening(ec);
  for (const auto& [id, h] : impl_->handles) impl_->server.close(h, websocketpp::close::status::going_away, reason, ec);
}

size_t WsEndpoint::clients() const { return impl_->handles.size(); }

}  // namespace situated::view
