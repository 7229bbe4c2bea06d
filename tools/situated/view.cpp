// `situated view`: a Foxglove WebSocket server (foxglove.websocket.v1) bridging every registered
// topic of one domain and namespace, as the CDR bytes DDS carries with the project's IDL as the
// omgidl schema (the same channels as `situated record`'s MCAP files); clients may publish
// /goal. The page served at http://HOST:PORT/ reads the same WebSocket.
//
// One thread: the WebSocket endpoint is polled between waits on the DDS readers, so sessions
// need no locks. The protocol itself (messages, sessions, each client's queue) is
// situated/view/protocol.hpp, tested without sockets; a client that does not read has the
// oldest of its waiting messages dropped beyond --max-buffered bytes.
#include "view.hpp"

#include "command.hpp"
#include "goal_point.hpp"

#include "situated/dds/config.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/serialized.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/dds/waitset.hpp"
#include "situated/dds/writer.hpp"
#include "situated/graph/graph.hpp"
#include "situated/msgs/borrow.hpp"
#include "situated/msgs/schema.hpp"
#include "situated/msgs/json.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/view/page.hpp"
#include "situated/view/cdr.hpp"
#include "situated/view/protocol.hpp"
#include "situated/workspace/workspace.hpp"
#include "situated/view/ws_endpoint.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace situated::tools {
namespace {

namespace topics = msgs::topics;
using Clock = std::chrono::steady_clock;

struct ViewOptions {
  uint16_t port = 8765;
  std::string bind = "127.0.0.1";
  dds_domainid_t domain = 0;
  std::string ns;
  bool lockstep = false;
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  size_t max_clients = 16;
  size_t max_buffered = 8u << 20;  // bytes waiting for one client before its messages are dropped
  std::string workspace;           // served as /map.json (nav_msgs/OccupancyGrid JSON); empty: none
  bool sim_time = false;           // the robot's simulated clock (of /ground_truth) as the server's time
  std::string sequence;            // POST /goal?x=X&y=Y: the robot's recorded sequence (situated up's sequence.json)
  std::string graph;               // ... and the true graph the point is read on (graph.json)
};

// "x=1.5&y=2&yaw=0.3" -> the point; throws std::invalid_argument naming the bad field.
PointQuery point_of_query(const std::string& query) {
  std::map<std::string, double> v;
  size_t at = 0;
  while (at < query.size()) {
    const size_t end = std::min(query.find('&', at), query.size());
    const std::string kv = query.substr(at, end - at);
    const size_t eq = kv.find('=');
    if (eq != std::string::npos) {
      const std::vector<double> n = parse_numbers(kv.substr(eq + 1), kv.substr(0, eq));
      if (n.size() != 1) throw std::invalid_argument(kv.substr(0, eq) + ": one number expected");
      v[kv.substr(0, eq)] = n[0];
    }
    at = end + 1;
  }
  if (!v.count("x") || !v.count("y")) throw std::invalid_argument("give x and y (m): /goal?x=X&y=Y[&yaw=YAW]");
  PointQuery q{v["x"], v["y"], std::nullopt};
  if (v.count("yaw")) q.yaw = v["yaw"];
  return q;
}

// One bridged topic: its reader, and its channel while a writer is matched. Clients of /json
// get the same channel as JSON (the messages of `situated echo`), read by a second reader made
// when the first of them subscribes.
struct Bridged {
  view::Channel channel;
  std::optional<dds::SerializedReader> reader;  // none yet: deferred (see held_topic)
  std::string ros_name;  // registry name, "/scan"
  const dds_topic_descriptor_t* descriptor = nullptr;
  std::string dds_name;
  dds::QosProfile qos;
  bool advertised = false;
  uint64_t messages = 0;
  std::unique_ptr<msgs::AnyTopicReader> json_reader;
};

struct Client {
  view::Session session;
  bool json = false;  // connected to /json: messages as JSON
  view::OutQueue queue;
  std::set<uint32_t> map_sent;  // subscriptions to /map that have the map (it is latched)
};

// A channel the view makes itself (for Foxglove's 3D panel): /map, the workspace as
// nav_msgs/OccupancyGrid; /tf, the true pose (/ground_truth) as map -> base_link and the
// scanner on the robot's centre as base_link -> base_scan.
struct Made {
  view::Channel channel;
  bool advertised = false;
};

// A client's frames leave its queue while less than this waits in its connection.
constexpr size_t kLowWater = 256u << 10;  // bytes

// What `situated goal` refuses, refused from clients too: an id of 0, an empty p_d, a value
// that is not finite. (A decoded Goal of the wire: the checks see the C struct.)
void check_goal(const void* sample) {
  const msgs::Goal& g = *static_cast<const msgs::Goal*>(sample);
  if (g.id == 0) throw std::invalid_argument("id must be > 0");
  const std::span<const float> p = msgs::as_span(g.p), context = msgs::as_span(g.context);
  if (g.active && p.empty()) throw std::invalid_argument("p (the goal's sensory image) is empty");
  for (size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p[i])) throw std::invalid_argument("p[" + std::to_string(i) + "] is not finite");
  for (size_t i = 0; i < context.size(); ++i)
    if (!std::isfinite(context[i])) throw std::invalid_argument("context[" + std::to_string(i) + "] is not finite");
}

// The topic's reader QoS, with room for bursts: a latched topic's writers keep 1 sample (what a
// late joiner gets), but a plan NEW followed at once by CONTINUE must both reach the viewer.
dds::QosProfile reader_qos(const topics::Info& info, bool lockstep) {
  dds::QosProfile q = dds::QosProfile::reader_for(info.qos(lockstep));
  if (q.depth > 0) q.depth = std::max(q.depth, 64);
  return q;
}

// The OccupancyGrid JSON of workspace::occupancy_json as the grid of the /map message.
view::Grid grid_of(const nlohmann::json& j) {
  view::Grid g;
  g.width = j.at("width").get<uint32_t>();
  g.height = j.at("height").get<uint32_t>();
  g.resolution = j.at("resolution").get<double>();
  g.origin_x = j.at("origin").at(0).get<double>();
  g.origin_y = j.at("origin").at(1).get<double>();
  g.origin_yaw = j.at("origin").at(2).get<double>();
  for (const nlohmann::json& v : j.at("data")) g.data.push_back(static_cast<int8_t>(v.get<int>()));
  return g;
}

view::Channel as_json(view::Channel c) {
  c.encoding = "json";
  c.schema_encoding = "jsonschema";
  c.schema = "{}";
  return c;
}


uint64_t now_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

std::string session_id() {
  std::random_device rd;
  return std::to_string(now_ns()) + "-" + std::to_string(rd());
}

class ViewServer {
 public:
  ViewServer(const ViewOptions& o, dds::ShutdownGuard& guard)
      : o_(o), participant_(o.domain), waitset_(participant_, &guard), guard_(guard) {
    uint32_t id = 0;
    for (const topics::Info& info : topics::all()) {
      const std::string dds_name = dds::ros_topic_name(o.ns, info.name);
      const std::string ros_name = dds_name.substr(2);  // "rt/robot1/scan" -> "/robot1/scan"
      const msgs::Schema schema = msgs::schema_of(info.type_name);
      view::Channel ch{++id, ros_name, "cdr", schema.name, schema.text, schema.encoding};
      bridged_.push_back(std::make_unique<Bridged>(Bridged{std::move(ch), std::nullopt, std::string(info.name),
                                                           info.descriptor, dds_name,
                                                           reader_qos(info, o.lockstep), false, 0, nullptr}));
      if (!(o.lockstep && held_topic(info.name))) open_reader(*bridged_.back());
      if (info.name == topics::kGoal) {
        publishable_.push_back({ros_name, std::string(info.type_name)});
        goal_ = std::make_unique<dds::SerializedWriter>(participant_, info.descriptor, dds_name, info.qos(false));
      }
    }
    const auto made = [&](std::string_view name, const msgs::Schema& schema) {
      return Made{{++id, dds::ros_topic_name(o.ns, name).substr(2), "cdr", schema.name, schema.text, schema.encoding}};
    };
    tf_ = made("/tf", msgs::tf_message_schema());
    map_ = made("/map", msgs::occupancy_grid_schema());
    if (!o.workspace.empty()) {
      const workspace::Workspace ws =
          workspace::load_workspace(workspace::resolve_workspace(o.workspace, workspace::default_search_dirs()).string());
      const nlohmann::json grid = workspace::occupancy_json(ws, 0.02);
      map_json_ = grid.dump();
      map_cdr_ = view::occupancy_grid_cdr(grid_of(grid), view::stamp_of_ns(now_ns()), "map");
    }
    endpoint_ = std::make_unique<view::WsEndpoint>(
        o.bind, o.port, std::string(view::kSubprotocol),
        view::WsEndpoint::Handlers{[this] { return clients_.size() < o_.max_clients; },
                                   [this](const std::string& method, const std::string& resource) {
                                     return http(method, resource);
                                   },
                                   [this](uint64_t c, const std::string& resource) { open(c, resource); },
                                   [this](uint64_t c) { forget(c); },
                                   [this](uint64_t c, const std::string& m, bool binary) { message(c, m, binary); }});
  }

  uint16_t port() const { return endpoint_->port(); }

  // A lock-step branch detector holds the robot until enough readers hear /branch_event
  // (wait_event_subscribers: the encoder and the experiment), a lock-step simulator until enough
  // hear /ground_truth (wait_truth_subscribers: the experiment). The view must not be one of
  // them, or the robot would start before the experiment listens: with --lockstep it joins both
  // only once the branch detector's /health says it is ready (running).
  static bool held_topic(std::string_view ros_name) {
    return ros_name == topics::kBranchEvent || ros_name == topics::kGroundTruth;
  }

  void open_reader(Bridged& b) {
    b.reader.emplace(participant_, b.descriptor, b.dds_name, b.qos);
    waitset_.attach_reader(b.reader->handle());
  }

  void open_held_readers() {
    if (truth_) return;  // opened already (with the held bridged readers)
    health_.take_each([&](const msgs::Health& h, const dds_sample_info_t&) {
      if (h.state == msgs::health::kReady && h.service != nullptr && std::string_view(h.service) == "branch_detector")
        held_open_ = true;
    });
    if (!held_open_) return;
    truth_.emplace(participant_, dds::ros_topic_name(o_.ns, topics::kGroundTruth),
                   dds::QosProfile::reader_for(topics::qos(topics::kGroundTruth, o_.lockstep)));
    for (auto& b : bridged_)
      if (!b->reader) open_reader(*b);
  }

  void run() {
    const auto start = Clock::now();
    const auto deadline = o_.duration_s > 0.0 ? start + std::chrono::duration_cast<Clock::duration>(
                                                            std::chrono::duration<double>(o_.duration_s))
                                              : Clock::time_point::max();
    auto next_check = start;
    while (!guard_.requested() && Clock::now() < deadline) {
      endpoint_->poll();
      if (Clock::now() >= next_check) {
        open_held_readers();
        update_channels();
        next_check = Clock::now() + std::chrono::milliseconds(100);
      }
      forward();
      send_time();
      flush();
      endpoint_->poll();
      if (!waitset_.wait(std::chrono::milliseconds(5))) break;
    }
    endpoint_->close_all("server stopping");
    for (int i = 0; i < 100 && endpoint_->clients() > 0; ++i) {
      endpoint_->poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    uint64_t total = 0, dropped = 0;
    for (const auto& b : bridged_) total += b->messages;
    for (const auto& [c, client] : clients_) dropped += client.queue.dropped();
    dropped += dropped_by_gone_;
    std::cerr << "situated view: stopped; " << total << " messages bridged, " << dropped
              << " dropped for slow clients\n";
  }

 private:
  view::WsEndpoint::HttpReply http(const std::string& method, const std::string& resource) {
    if (method == "POST" && resource.rfind("/goal?", 0) == 0) return goal_at(resource.substr(6));
    if (resource == "/" || resource == "/index.html") return {200, "text/html; charset=utf-8", std::string(view::page_html())};
    if (resource == "/favicon.ico") return {204, "image/x-icon", ""};
    if (resource == "/map.json") {
      if (map_json_.empty()) return {404, "text/plain; charset=utf-8", "no map: situated view was started without --workspace\n"};
      return {200, "application/json", map_json_};
    }
    return {};
  }

  // POST /goal?x=X&y=Y[&yaw=YAW]: the goal of `situated goal --point X,Y[,YAW] --sequence S --graph G`,
  // published on /goal; the reply is the goal as JSON, or 400 with what is wrong.
  view::WsEndpoint::HttpReply goal_at(const std::string& query) {
    try {
      if (o_.sequence.empty() || o_.graph.empty())
        throw std::invalid_argument("goals by point need situated view --sequence FILE --graph FILE (situated up --view gives them)");
      const PointQuery q = point_of_query(query);
      const nlohmann::json doc = read_json(o_.sequence, "--sequence");
      const graph::Graph truth = graph::graph_from_json(read_json(o_.graph, "--graph"));
      const PointGoal pg = goal_at_point(truth, q, recorded_events(doc, o_.sequence));
      const graph::Node& n = truth.nodes.at(static_cast<size_t>(pg.node));
      const std::vector<float> p(pg.p.begin(), pg.p.end());
      const std::string source = "point " + std::to_string(q.x) + "," + std::to_string(q.y) + " (view): node " +
                                 std::to_string(pg.node);
      msgs::Goal g{};
      g.id = ++goal_id_;
      g.active = true;
      msgs::borrow(g.p, p);
      msgs::borrow(g.source, source);
      goal_writer_.write(g);
      const nlohmann::json reply{{"goal", g.id}, {"node", pg.node}, {"x", n.x}, {"y", n.y}, {"heading", n.heading},
                                 {"p", p}, {"events", pg.events}};
      return {200, "application/json", reply.dump()};
    } catch (const std::exception& e) {
      return {400, "text/plain; charset=utf-8", std::string(e.what()) + "\n"};
    }
  }

  static nlohmann::json read_json(const std::string& path, const char* option) {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(std::string(option) + ": cannot read " + path + " (yet)");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) throw std::invalid_argument(path + ": not JSON");
    return j;
  }

  void open(uint64_t c, const std::string& resource) {
    const bool wants_json = resource.rfind("/json", 0) == 0;
    clients_.emplace(c, Client{view::Session(publishable_), wants_json, view::OutQueue(o_.max_buffered), {}});
    std::vector<std::string> capabilities{"clientPublish"};
    if (o_.sim_time) capabilities.push_back("time");
    endpoint_->send_text(c, view::server_info_message({"situated view", capabilities, {"cdr"}, session_}));
    std::vector<view::Channel> now;
    for (const auto& b : bridged_)
      if (b->advertised) now.push_back(wants_json ? as_json(b->channel) : b->channel);
    for (const Made* m : {&map_, &tf_})
      if (m->advertised && !wants_json) now.push_back(m->channel);
    if (!now.empty()) endpoint_->send_text(c, view::advertise_message(now));
  }

  bool channel_exists(uint32_t id, bool wants_json) const {
    if (!wants_json)
      for (const Made* m : {&map_, &tf_})
        if (m->channel.id == id && m->advertised) return true;
    return std::any_of(bridged_.begin(), bridged_.end(), [&](const auto& b) { return b->channel.id == id && b->advertised; });
  }

  // /map is latched: every new subscription to it gets the map.
  void send_map(Client& client) {
    for (uint32_t sub : client.session.subscriptions(map_.channel.id))
      if (client.map_sent.insert(sub).second) client.queue.push(view::message_data(sub, now_ns(), map_cdr_));
  }

  void message(uint64_t c, const std::string& payload, bool binary) {
    const auto it = clients_.find(c);
    if (it == clients_.end()) return;
    view::Session& s = it->second.session;
    if (!binary) {
      const bool wants_json = it->second.json;
      const auto exists = [this, wants_json](uint32_t id) { return channel_exists(id, wants_json); };
      for (const std::string& status : s.on_text(payload, exists)) endpoint_->send_text(c, status);
      if (wants_json) make_json_readers(s);
      else send_map(it->second);
      return;
    }
    const auto result = s.on_binary({reinterpret_cast<const uint8_t*>(payload.data()), payload.size()});
    if (const std::string* status = std::get_if<std::string>(&result)) {
      endpoint_->send_text(c, *status);
      return;
    }
    const view::ClientMessage& cm = std::get<view::ClientMessage>(result);
    try {
      goal_->write(cm.payload, check_goal);  // /goal is the one publishable topic
    } catch (const std::exception& e) {
      endpoint_->send_text(c, view::status_message(view::StatusLevel::Error, cm.topic + ": " + e.what()));
    }
  }

  // Channels appear while a writer of their topic is matched, and disappear with the last one.
  void update_channels() {
    std::vector<view::Channel> added;
    std::vector<uint32_t> removed;
    for (auto& b : bridged_) {
      const bool live = b->reader && b->reader->matched() > 0;
      if (live == b->advertised) continue;
      b->advertised = live;
      if (live) added.push_back(b->channel);
      else removed.push_back(b->channel.id);
    }
    std::vector<view::Channel> added_json;
    for (const view::Channel& ch : added) added_json.push_back(as_json(ch));
    // The made channels, for cdr clients: /map with a workspace, /tf while /ground_truth is.
    std::vector<view::Channel> added_made;
    std::vector<uint32_t> removed_made;
    const bool truth_live = truth_ && truth_->matched() > 0;
    for (auto [m, live] : {std::pair{&map_, !map_cdr_.empty()}, std::pair{&tf_, truth_live}}) {
      if (live == m->advertised) continue;
      m->advertised = live;
      (live ? added_made.push_back(m->channel) : removed_made.push_back(m->channel.id));
    }
    for (auto& [c, client] : clients_) {
      std::vector<view::Channel> add = client.json ? added_json : added;
      std::vector<uint32_t> gone = removed;
      if (!client.json) {
        add.insert(add.end(), added_made.begin(), added_made.end());
        gone.insert(gone.end(), removed_made.begin(), removed_made.end());
      }
      for (uint32_t id : gone) client.session.channel_removed(id);
      if (!add.empty()) endpoint_->send_text(c, view::advertise_message(add));
      if (!gone.empty()) endpoint_->send_text(c, view::unadvertise_message(gone));
    }
  }

  // A JSON reader for every channel a JSON client subscribed to, made once.
  void make_json_readers(const view::Session& s) {
    for (auto& b : bridged_) {
      if (b->json_reader || !b->reader || s.subscriptions(b->channel.id).empty()) continue;
      b->json_reader = std::make_unique<msgs::AnyTopicReader>(participant_, b->ros_name, o_.ns, b->qos);
      b->json_reader->attach_to(waitset_);
    }
  }

  void forward() {
    // Every true pose first (not 64 at a time): the simulated clock of --sim-time is the newest.
    while (truth_ && truth_->take_each([&](const msgs::Odometry& m, const dds_sample_info_t& info) {
      sim_now_ = std::max<uint64_t>(sim_now_, static_cast<uint64_t>(m.header.stamp.sec) * 1000000000ull + m.header.stamp.nanosec);
      if (!tf_.advertised) return;
      const auto& p = m.pose.pose;
      const std::string base = m.child_frame_id != nullptr && *m.child_frame_id ? m.child_frame_id : "base_link";
      const std::vector<view::Transform> tf{
          {m.header.frame_id != nullptr && *m.header.frame_id ? m.header.frame_id : "map", base, p.position.x,
           p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w},
          {base, "base_scan"}};
      const uint64_t stamp = static_cast<uint64_t>(m.header.stamp.sec) * 1000000000ull + m.header.stamp.nanosec;
      const std::vector<uint8_t> cdr = view::tf_message_cdr(tf, view::stamp_of_ns(stamp));
      send_to(tf_.channel.id, false, stamp_of(info), cdr);
    }) > 0) {
    }
    for (auto& b : bridged_) {
      if (!b->reader) continue;
      b->reader->take_each([&](std::span<const uint8_t> cdr, const dds_sample_info_t& info) {
        ++b->messages;
        send_to(b->channel.id, false, stamp_of(info), cdr);
      });
      if (!b->json_reader) continue;
      b->json_reader->take_each([&](const nlohmann::json& message, const dds_sample_info_t& info) {
        const std::string text = message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
        send_to(b->channel.id, true, stamp_of(info), {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
      });
    }
  }

  // A message's timestamp: with --sim-time the robot's simulated clock (the latest /ground_truth
  // stamp), else when DDS says it was written.
  uint64_t stamp_of(const dds_sample_info_t& info) const {
    if (o_.sim_time) return sim_now_;
    return info.source_timestamp > 0 ? static_cast<uint64_t>(info.source_timestamp) : now_ns();
  }

  // --sim-time: the server's time to every client as the simulated clock advances (at most every
  // 50 ms of wall time).
  void send_time() {
    if (!o_.sim_time || sim_now_ == sent_time_ || Clock::now() < next_time_) return;
    next_time_ = Clock::now() + std::chrono::milliseconds(50);
    sent_time_ = sim_now_;
    const std::vector<uint8_t> frame = view::time_message(sim_now_);
    for (auto& [c, client] : clients_) endpoint_->send_binary(c, frame.data(), frame.size());
  }

  // One message to every subscription of the channel among the clients of that encoding.
  void send_to(uint32_t channel, bool wants_json, uint64_t stamp, std::span<const uint8_t> payload) {
    for (auto& [c, client] : clients_) {
      if (client.json != wants_json) continue;
      for (uint32_t sub : client.session.subscriptions(channel)) client.queue.push(view::message_data(sub, stamp, payload));
    }
  }

  // Each client's queue into its connection, as far as the connection keeps up.
  void flush() {
    for (auto& [c, client] : clients_)
      while (!client.queue.empty() && endpoint_->buffered(c) < kLowWater) {
        endpoint_->send_binary(c, client.queue.front().data(), client.queue.front().size());
        client.queue.pop();
      }
  }

  void forget(uint64_t c) {
    const auto it = clients_.find(c);
    if (it == clients_.end()) return;
    dropped_by_gone_ += it->second.queue.dropped();
    clients_.erase(it);
  }

  ViewOptions o_;
  dds::Participant participant_;
  dds::WaitSet waitset_;
  dds::ShutdownGuard& guard_;
  std::vector<std::unique_ptr<Bridged>> bridged_;
  std::vector<view::Publishable> publishable_;
  std::unique_ptr<dds::SerializedWriter> goal_;
  std::map<uint64_t, Client> clients_;
  std::string session_ = session_id();
  std::string map_json_;
  uint64_t sim_now_ = 0, sent_time_ = 0;  // ns, the simulated clock (--sim-time)
  Clock::time_point next_time_{};
  std::vector<uint8_t> map_cdr_;  // the /map message (empty: no --workspace)
  Made map_, tf_;
  std::optional<dds::Reader<msgs::Odometry>> truth_;  // the true pose (/tf): held like the bridged /ground_truth
  uint64_t dropped_by_gone_ = 0;  // frames dropped for clients since gone
  dds::Reader<msgs::Health> health_{participant_, dds::ros_topic_name(o_.ns, topics::kHealth),
                                    dds::QosProfile::reader_for(topics::qos(topics::kHealth, false))};
  bool held_open_ = !o_.lockstep;
  // Goals by point: ids from the clock, as `situated goal` gives them, then increasing.
  uint32_t goal_id_ = static_cast<uint32_t>(
      std::chrono::system_clock::now().time_since_epoch() / std::chrono::milliseconds(1));
  dds::Writer<msgs::Goal> goal_writer_{participant_, dds::ros_topic_name(o_.ns, topics::kGoal), topics::qos(topics::kGoal, false)};
  std::unique_ptr<view::WsEndpoint> endpoint_;  // last: its handlers use the members above
};

int run_view(const ViewOptions& o) {
  try {
    dds::ShutdownGuard guard;  // first, before DDS starts any thread
    ViewServer server(o, guard);
    std::cout << "situated view: ws://" << o.bind << ':' << server.port() << "/ (Foxglove WebSocket), page http://"
              << o.bind << ':' << server.port() << "/, domain " << o.domain
              << (o.ns.empty() ? "" : ", namespace " + o.ns) << std::endl;
    server.run();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "situated view: " << e.what() << '\n';
    return kExitFailure;
  }
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* c = app.add_subcommand(
      "view", "Watch the robot live: a Foxglove WebSocket server of every topic, and a page at http://BIND:PORT/");
  c->add_option("--port", o->port, "TCP port (0: any free one, printed at start)")->capture_default_str();
  c->add_option("--bind", o->bind,
                "address to listen on (default loopback; another address opens the robot's topics and /goal to that network)")
      ->capture_default_str();
  add_domain_option(*c, o->domain);
  c->add_option("--namespace", o->ns, "ROS namespace of the topics, e.g. /robot1");
  c->add_option("--workspace", o->workspace,
                "the robot's workspace (deploy/workspaces name or path), drawn by the page (served as /map.json)");
  c->add_option("--sequence", o->sequence,
                "the robot's recorded sequence (sequence.json of situated up): with --graph, a click on the page's map "
                "gives the goal of `situated goal --point X,Y`");
  c->add_option("--graph", o->graph, "the true graph the clicked point is read on (graph.json of situated up)");
  c->add_flag("--sim-time", o->sim_time,
              "the server's time (capability time) and every message's timestamp are the robot's simulated clock, "
              "the latest /ground_truth stamp (lock-step runs faster than the wall clock)");
  c->add_flag("--lockstep", o->lockstep,
              "the services run on the lock-step clock: the sensor topics' reliable QoS, and /branch_event joined only "
              "once the branch detector runs (env SITUATED_LOCKSTEP=1)")
      ->envname("SITUATED_LOCKSTEP");
  c->add_option("-d,--duration", o->duration_s, "stop after S seconds (default 0: until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--max-clients", o->max_clients, "clients at once; more are refused")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--max-buffered", o->max_buffered, "bytes of messages waiting for one client beyond which its oldest are dropped")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->footer(
      "ws://BIND:PORT/ serves Foxglove and Lichtblick (Open connection, Foxglove WebSocket); ws://BIND:PORT/json the\n"
      "same channels with the messages as JSON (encoding json: what `situated echo` prints), which the page reads.\n"
      "\n"
      "Channels: every registered topic of the domain and namespace while a writer of it is matched, as\n"
      "message encoding cdr with the project's IDL as an omgidl schema (the channels of `situated record`).\n"
      "Clients may publish /goal (capability clientPublish, encoding cdr, schema situated_msgs::msg::dds_::Goal_);\n"
      "a payload that is not a valid Goal gets an error status and is not published.\n"
      "\n"
      "Exit status:\n"
      "  0  stopped at the end of --duration or on SIGINT/SIGTERM\n"
      "  1  cannot listen on the address, or a DDS error");
  set_action(*c, [o] { return run_view(*o); });
}

}  // namespace situated::tools
