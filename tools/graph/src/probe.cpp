#include "situated/graph/probe.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "situated/core/random.hpp"
#include "situated/geometry/free_pose.hpp"

namespace situated::graph {

namespace {
constexpr double kPi = std::numbers::pi;

double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * kPi)); }

// builtin_interfaces/Time round trip (as situated/msgs/stamp.hpp): whole seconds + nanoseconds.
double wire_stamp(double seconds) {
  double whole = std::floor(seconds);
  int64_t ns = std::llround((seconds - whole) * 1e9);
  if (ns >= 1000000000) {
    whole += 1.0;
    ns -= 1000000000;
  }
  return whole + 1e-9 * static_cast<double>(ns);
}

// nav_msgs/Odometry carries the yaw as a quaternion; the branch detector reads it back.
double wire_yaw(double theta) {
  const double z = std::sin(0.5 * theta), w = std::cos(0.5 * theta);
  return std::atan2(2.0 * (w * z), 1.0 - 2.0 * (z * z));
}

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("graph.probe.") + field + ": " + why);
}
}  // namespace

ChainConfig default_chain_config() { return ChainConfig{}; }

ChainState initial_chain_state(const ChainConfig& cfg, const geometry::Pose2& start, uint64_t detector_seed) {
  branch_detector::DetectorConfig dc = cfg.detector;
  dc.seed = detector_seed;
  return ChainState{world_simulator::initial_state(cfg.sim, start), branch_detector::Detector(dc)};
}

Chain::Chain(const geometry::World& world, const ChainConfig& cfg, ChainState state)
    : world_(world), cfg_(cfg), state_(std::move(state)) {
  world_simulator::validate(cfg_.sim);
  sensor_driver::validate(cfg_.profile);
}

std::optional<ChainEvent> Chain::cycle(bool keep_before) {
  std::optional<ChainState> before;
  if (keep_before) before = state_;
  world_simulator::SimState& s = state_.sim;
  const world_simulator::RangeFinderConfig& rf = cfg_.sim.range_finder;
  // world_simulator: the scan, as sensor_msgs/LaserScan carries it (float angles and limits).
  const std::vector<float> ranges = world_simulator::scan(cfg_.sim, world_, s);
  sensor_driver::ScanView view;
  view.angle_min = static_cast<float>(world_simulator::beam_angle(rf, 0));
  view.angle_increment = static_cast<float>(rf.arc / (rf.beams - 1));
  view.range_min = static_cast<float>(rf.range_min);
  view.range_max = static_cast<float>(rf.range_max);
  view.ranges = ranges;
  // sensor_driver: the range profile (situated_msgs/RangeProfile: float angles).
  const sensor_driver::Profile p = sensor_driver::make_profile(view, cfg_.profile);
  const branch_detector::ProfileView pv{wire_stamp(s.time), static_cast<float>(p.angle_min),
                                        static_cast<float>(p.angle_increment), p.ranges, p.profile, p.maxima};
  // branch_detector: odometry of the same stamp.
  const branch_detector::Odometry odom{s.odom.x, s.odom.y, wire_yaw(s.odom.theta), s.linear};
  const branch_detector::StepResult r = state_.detector.step(pv, odom);
  const Pose pose{s.pose.x, s.pose.y, s.pose.theta};
  const double path = s.path;
  world_simulator::set_setpoint(s, r.command);
  world_simulator::step(cfg_.sim, world_, s);
  ++scans_;
  if (!r.event) return std::nullopt;
  ChainEvent e;
  e.event = *r.event;
  e.pose = pose;
  e.path = path;
  e.before = std::move(before);
  return e;
}

std::optional<ChainEvent> Chain::run_to_event(int max_scans, bool keep_before, std::vector<Point>* trail,
                                              double trail_spacing) {
  for (int k = 0; k < max_scans; ++k) {
    if (trail && (trail_last_ < 0.0 || state_.sim.path - trail_last_ >= trail_spacing)) {
      trail->push_back({state_.sim.pose.x, state_.sim.pose.y});
      trail_last_ = state_.sim.path;
    }
    if (auto e = cycle(keep_before)) {
      if (trail) trail->push_back({e->pose.x, e->pose.y});
      trail_last_ = -1.0;
      return e;
    }
  }
  return std::nullopt;
}

ProbeConfig default_probe_config() { return ProbeConfig{}; }

void validate(const ProbeConfig& c) {
  require(c.starts >= 1, "starts", "must be >= 1");
  require(c.start_clearance >= 0.0 && std::isfinite(c.start_clearance), "start_clearance", "must be >= 0 m");
  require(c.wander_events >= 0, "wander_events", "must be >= 0");
  require(c.warmup_events >= 0, "warmup_events", "must be >= 0");
  require(c.trials_per_decision >= 1, "trials_per_decision", "must be >= 1");
  require(c.max_rounds >= 1, "max_rounds", "must be >= 1");
  require(c.max_scans_per_event >= 1, "max_scans_per_event", "must be >= 1");
  require(c.cluster.radius > 0.0 && std::isfinite(c.cluster.radius), "cluster.radius", "must be > 0 m");
  require(c.cluster.heading > 0.0 && c.cluster.heading <= kPi, "cluster.heading", "must be in (0, pi] rad");
  require(c.heading_gap > 0.0 && c.heading_gap <= c.cluster.heading, "heading_gap", "must be in (0, cluster.heading] rad");
  require(c.min_mode_events >= 1, "min_mode_events", "must be >= 1");
  world_simulator::validate(c.chain.sim);
  sensor_driver::validate(c.chain.profile);
  branch_detector::validate(c.chain.detector);
}

namespace {

struct Visit {
  Pose pose;
  NodeKind kind = NodeKind::Branch;
  int node = -1;
  std::array<int, 2> trials_from{0, 0};  // trials started here, per decision
  std::optional<ChainState> before;
  double focus_after = 0.0;  // rad, robot frame: the focus after the wandering decision taken here (wander only)
};

struct Trial {
  int from = -1;      // visit
  int decision = 0;
  int to = -1;        // visit, -1: stuck
  double distance = 0.0;
  std::vector<Point> trail;
  double focus = 0.0;  // rad, robot frame at `from`: the focus after its decision
};

struct Centre {
  NodeKind kind = NodeKind::Branch;
  double x = 0.0, y = 0.0, heading = 0.0;
  // Sums of the members.
  double sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0;
  int n = 0;
  int place = -1;  // the place (position cluster) of a node
  void add(const Pose& p) {
    sx += p.x;
    sy += p.y;
    sc += std::cos(p.yaw);
    ss += std::sin(p.yaw);
    ++n;
    x = sx / n;
    y = sy / n;
    heading = std::atan2(ss, sc);
  }
};

class Prober {
 public:
  Prober(const geometry::World& world, const ProbeConfig& cfg, const std::function<void(const std::string&)>& progress)
      : world_(world), cfg_(cfg), progress_(progress) {
    cfg_.chain.sim.range_finder.noise_sigma = 0.0;
    cfg_.chain.sim.range_finder.noise_proportional = 0.0;
    cfg_.chain.sim.range_finder.dropout_probability = 0.0;
    cfg_.chain.sim.slip_sigma = 0.0;
  }

  ProbeResult run(const std::string& name, const std::optional<geometry::Pose2>& ws_start) {
    const auto t0 = std::chrono::steady_clock::now();
    wander(ws_start);
    int round = 0;
    for (; round < cfg_.max_rounds; ++round) {
      recluster();
      const int added = force();
      say("round " + std::to_string(round + 1) + ": " + std::to_string(live_nodes()) + " nodes, " +
          std::to_string(visits_.size()) + " events, " + std::to_string(trials_.size()) + " trials, " +
          std::to_string(added) + " new trials");
      if (added == 0) break;
    }
    stats_.rounds = round + 1;
    ProbeResult r = build(name);
    stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.stats = stats_;
    return r;
  }

 private:
  void say(const std::string& s) const {
    if (progress_) progress_(s);
  }

  std::vector<geometry::Pose2> start_poses(const std::optional<geometry::Pose2>& ws_start) const {
    std::vector<geometry::Pose2> poses;
    if (ws_start) poses.push_back(*ws_start);
    geometry::FreePoseConfig fc = geometry::free_pose_config_defaults();
    fc.clearance_m = cfg_.start_clearance;
    fc.heading = geometry::HeadingChoice::kRandom;
    Rng rng(cfg_.seed);
    while (static_cast<int>(poses.size()) < cfg_.starts) {
      fc.seed = rng.next_u64();
      try {
        poses.push_back(geometry::pick_free_pose(world_, fc));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("graph probe: no start pose with " + fmt(cfg_.start_clearance) +
                                 " m clearance (start_clearance): " + e.what());
      }
    }
    return poses;
  }

  void count_collisions(const Chain& c) { stats_.collisions += static_cast<int>(c.state().sim.collisions); }

  void wander(const std::optional<geometry::Pose2>& ws_start) {
    const std::vector<geometry::Pose2> poses = start_poses(ws_start);
    Rng rng(cfg_.seed ^ 0x5eedull);
    for (size_t i = 0; i < poses.size(); ++i) {
      Chain chain(world_, cfg_.chain, initial_chain_state(cfg_.chain, poses[i], rng.next_u64()));
      int prev = -1;
      uint8_t prev_decision = 0;
      double prev_path = 0.0;
      std::vector<Point> trail;
      for (int k = 0; k < cfg_.warmup_events + cfg_.wander_events; ++k) {
        trail.clear();
        std::optional<ChainEvent> e = chain.run_to_event(cfg_.max_scans_per_event, true, &trail);
        if (!e) break;
        if (k < cfg_.warmup_events) continue;
        const int v = add_visit(*e);
        visits_[static_cast<size_t>(v)].focus_after = chain.state().detector.focus_angle();
        ++stats_.wander_events;
        if (prev >= 0)
          add_trial(prev, prev_decision, v, e->path - prev_path, std::move(trail), visits_[static_cast<size_t>(prev)].focus_after);
        prev = v;
        prev_decision = e->event.kind == branch_detector::EventKind::Terminal ? 0 : e->event.decision;
        prev_path = e->path;
      }
      stats_.scans += chain.scans();
      count_collisions(chain);
      recluster();
      say("start " + std::to_string(i + 1) + "/" + std::to_string(poses.size()) + " at (" + fmt(poses[i].x) + ", " +
          fmt(poses[i].y) + ", " + fmt(poses[i].theta) + "): " + std::to_string(visits_.size()) + " events, " +
          std::to_string(live_nodes()) + " nodes");
    }
  }

  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
  }

  int add_visit(ChainEvent& e) {
    Visit v;
    v.pose = e.pose;
    v.kind = e.event.kind == branch_detector::EventKind::Terminal ? NodeKind::Terminal : NodeKind::Branch;
    v.before = std::move(e.before);
    visits_.push_back(std::move(v));
    return static_cast<int>(visits_.size()) - 1;
  }

  void add_trial(int from, int decision, int to, double distance, std::vector<Point> trail, double focus) {
    visits_[static_cast<size_t>(from)].trials_from[static_cast<size_t>(decision)]++;
    trials_.push_back({from, decision, to, distance, std::move(trail), focus});
  }

  int live_nodes() const {
    int n = 0;
    for (const Centre& c : centres_) n += c.n > 0 ? 1 : 0;
    return n;
  }

  // Nodes from scratch over all events so far, in two stages:
  //  1. places: per kind, leader clustering of the positions (running means, gate
  //     cluster.radius), then members to the nearest centre until nothing moves (an event no
  //     centre takes founds a new one);
  //  2. arrival headings: within a place, the headings sorted around the circle are cut at every
  //     gap of at least heading_gap (and a run longer than cluster.heading is cut there too).
  void recluster() {
    std::vector<Centre> places;
    std::vector<int> place_of(visits_.size(), -1);
    auto nearest_place = [&](const Visit& v) {
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (size_t c = 0; c < places.size(); ++c) {
        if (places[c].n == 0 || places[c].kind != v.kind) continue;
        const double d = std::hypot(v.pose.x - places[c].x, v.pose.y - places[c].y);
        if (d <= cfg_.cluster.radius && d < best_d) {
          best_d = d;
          best = static_cast<int>(c);
        }
      }
      return best;
    };
    auto found = [&](const Visit& v) {
      places.push_back(Centre{});
      places.back().kind = v.kind;
      places.back().add(v.pose);
      return static_cast<int>(places.size()) - 1;
    };
    for (size_t i = 0; i < visits_.size(); ++i) {
      int c = nearest_place(visits_[i]);
      if (c < 0) c = found(visits_[i]);
      else places[static_cast<size_t>(c)].add(visits_[i].pose);
      place_of[i] = c;
    }
    for (int it = 0; it < 50; ++it) {
      std::vector<Centre> fresh(places.size());
      for (size_t c = 0; c < places.size(); ++c) fresh[c].kind = places[c].kind;
      for (size_t i = 0; i < visits_.size(); ++i) fresh[static_cast<size_t>(place_of[i])].add(visits_[i].pose);
      places = std::move(fresh);
      int moved = 0;
      for (size_t i = 0; i < visits_.size(); ++i) {
        int c = nearest_place(visits_[i]);
        if (c == place_of[i]) continue;
        if (c < 0) c = found(visits_[i]);
        place_of[i] = c;
        ++moved;
      }
      if (moved == 0) break;
    }

    std::vector<std::vector<int>> members(places.size());
    for (size_t i = 0; i < visits_.size(); ++i) members[static_cast<size_t>(place_of[i])].push_back(static_cast<int>(i));
    centres_.clear();
    int n_places = 0;
    for (const std::vector<int>& m : members) {
      if (m.empty()) continue;
      const int place = n_places++;
      std::vector<std::pair<double, int>> h;  // heading in [-pi, pi), visit
      for (int i : m) h.push_back({std::remainder(visits_[static_cast<size_t>(i)].pose.yaw, 2.0 * kPi), i});
      std::sort(h.begin(), h.end());
      // Start the walk after the widest gap (the wrap-around gap counts), so no run wraps.
      size_t first = 0;
      double widest = h.front().first + 2.0 * kPi - h.back().first;
      for (size_t k = 1; k < h.size(); ++k)
        if (h[k].first - h[k - 1].first > widest) {
          widest = h[k].first - h[k - 1].first;
          first = k;
        }
      // Runs of headings (unwrapped along the walk) between gaps of at least heading_gap.
      struct Run {
        double lo = 0.0, hi = 0.0;  // rad, unwrapped
        std::vector<int> visits;
      };
      std::vector<Run> runs;
      double unwrapped = 0.0, prev = 0.0;
      for (size_t k = 0; k < h.size(); ++k) {
        const auto& [yaw, i] = h[(first + k) % h.size()];
        double gap = yaw - prev;  // >= 0 but across the wrap
        if (gap < 0.0) gap += 2.0 * kPi;
        unwrapped = k == 0 ? yaw : unwrapped + gap;
        if (k == 0 || gap >= cfg_.heading_gap || unwrapped - runs.back().lo > cfg_.cluster.heading)
          runs.push_back({unwrapped, unwrapped, {}});
        runs.back().hi = unwrapped;
        runs.back().visits.push_back(i);
        prev = yaw;
      }
      // A run of fewer than min_mode_events events (an outlier, not a mode) joins the neighbour
      // across the smaller gap, if the two together stay within cluster.heading.
      for (bool merged = true; merged && runs.size() > 1;) {
        merged = false;
        for (size_t r = 0; r < runs.size() && !merged; ++r) {
          if (static_cast<int>(runs[r].visits.size()) >= cfg_.min_mode_events) continue;
          const double gap_prev = r > 0 ? runs[r].lo - runs[r - 1].hi : std::numeric_limits<double>::infinity();
          const double gap_next = r + 1 < runs.size() ? runs[r + 1].lo - runs[r].hi : std::numeric_limits<double>::infinity();
          const size_t into = gap_prev <= gap_next ? r - 1 : r + 1;
          const double lo = std::min(runs[into].lo, runs[r].lo), hi = std::max(runs[into].hi, runs[r].hi);
          if (hi - lo > cfg_.cluster.heading) continue;
          runs[into].lo = lo;
          runs[into].hi = hi;
          runs[into].visits.insert(runs[into].visits.end(), runs[r].visits.begin(), runs[r].visits.end());
          runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(r));
          merged = true;
        }
      }
      for (const Run& run : runs) {
        centres_.push_back(Centre{});
        centres_.back().kind = visits_[static_cast<size_t>(run.visits.front())].kind;
        centres_.back().place = place;
        std::vector<int> sorted = run.visits;
        std::sort(sorted.begin(), sorted.end());  // sums in visit order: reproducible means
        for (int i : sorted) {
          centres_.back().add(visits_[static_cast<size_t>(i)].pose);
          visits_[static_cast<size_t>(i)].node = static_cast<int>(centres_.size()) - 1;
        }
      }
    }
  }

  // Trials for every (node, decision) short of trials_per_decision; the number run.
  int force() {
    std::vector<std::array<int, 2>> have(centres_.size(), {0, 0});
    std::vector<std::vector<int>> members(centres_.size());
    for (size_t i = 0; i < visits_.size(); ++i) {
      const Visit& v = visits_[i];
      members[static_cast<size_t>(v.node)].push_back(static_cast<int>(i));
      have[static_cast<size_t>(v.node)][0] += v.trials_from[0];
      have[static_cast<size_t>(v.node)][1] += v.trials_from[1];
    }
    int run = 0;
    const size_t n_centres = centres_.size();  // nodes found by these trials wait for the next round
    for (size_t c = 0; c < n_centres; ++c) {
      if (members[c].empty()) continue;
      const int decisions = centres_[c].kind == NodeKind::Branch ? 2 : 1;
      for (int d = 0; d < decisions; ++d) {
        for (int k = have[c][static_cast<size_t>(d)]; k < cfg_.trials_per_decision; ++k) {
          // The member with the fewest trials of this decision (the earliest of those).
          int pick = members[c].front();
          for (int m : members[c])
            if (visits_[static_cast<size_t>(m)].trials_from[static_cast<size_t>(d)] <
                visits_[static_cast<size_t>(pick)].trials_from[static_cast<size_t>(d)])
              pick = m;
          trial(pick, d);
          ++run;
        }
      }
    }
    return run;
  }

  void trial(int from, int decision) {
    ++stats_.forced_trials;
    Visit& v = visits_[static_cast<size_t>(from)];
    Chain chain(world_, cfg_.chain, *v.before);
    if (v.kind == NodeKind::Branch) {
      const uint8_t x = static_cast<uint8_t>(decision);
      chain.state().detector.set_plan(std::span<const uint8_t>(&x, 1));
    }
    std::vector<Point> trail;
    const std::optional<ChainEvent> e0 = chain.run_to_event(cfg_.max_scans_per_event, false, &trail);
    const Pose saved = visits_[static_cast<size_t>(from)].pose;
    const NodeKind saved_kind = visits_[static_cast<size_t>(from)].kind;
    if (!e0 || std::hypot(e0->pose.x - saved.x, e0->pose.y - saved.y) > 1e-9 ||
        (e0->event.kind == branch_detector::EventKind::Terminal) != (saved_kind == NodeKind::Terminal))
      ++stats_.replay_mismatches;
    trail.clear();
    const double focus = chain.state().detector.focus_angle();  // where the forced decision sent it
    std::optional<ChainEvent> e1;
    if (e0) e1 = chain.run_to_event(cfg_.max_scans_per_event, true, &trail);
    stats_.scans += chain.scans();
    count_collisions(chain);
    if (!e1) {
      ++stats_.stuck_trials;
      add_trial(from, decision, -1, 0.0, std::move(trail), focus);
      return;
    }
    const int to = add_visit(*e1);
    add_trial(from, decision, to, e1->path - e0->path, std::move(trail), focus);
  }

  ProbeResult build(const std::string& name) {
    recluster();
    // Nodes in a reproducible order: branches first, then by position and heading.
    std::vector<int> order;
    for (size_t c = 0; c < centres_.size(); ++c)
      if (centres_[c].n > 0) order.push_back(static_cast<int>(c));
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Centre& p = centres_[static_cast<size_t>(a)];
      const Centre& q = centres_[static_cast<size_t>(b)];
      if (p.kind != q.kind) return p.kind < q.kind;
      if (p.y != q.y) return p.y < q.y;
      if (p.x != q.x) return p.x < q.x;
      return p.heading < q.heading;
    });
    std::vector<int> id_of(centres_.size(), -1);
    for (size_t i = 0; i < order.size(); ++i) id_of[static_cast<size_t>(order[i])] = static_cast<int>(i);

    ProbeResult r;
    Graph& g = r.graph;
    g.workspace = name;
    g.locate_config = cfg_.cluster;
    g.nodes.resize(order.size());
    r.node_states.reserve(order.size());
    std::vector<int> first_visit(order.size(), -1);
    for (size_t i = 0; i < visits_.size(); ++i) {
      const int id = id_of[static_cast<size_t>(visits_[i].node)];
      if (first_visit[static_cast<size_t>(id)] < 0) first_visit[static_cast<size_t>(id)] = static_cast<int>(i);
    }
    for (size_t i = 0; i < order.size(); ++i) {
      const Centre& c = centres_[static_cast<size_t>(order[i])];
      Node& n = g.nodes[i];
      n.id = static_cast<int>(i);
      n.kind = c.kind;
      n.x = c.x;
      n.y = c.y;
      n.heading = c.heading;
      n.visits = c.n;
      n.place = c.place;
      r.node_states.push_back(*visits_[static_cast<size_t>(first_visit[i])].before);
    }
    {
      std::map<int, int> place_id;  // in the order of the nodes
      for (Node& n : g.nodes) {
        const auto it = place_id.emplace(n.place, static_cast<int>(place_id.size())).first;
        n.place = it->second;
      }
    }
    for (const Visit& v : visits_) {
      Node& n = g.nodes[static_cast<size_t>(id_of[static_cast<size_t>(v.node)])];
      n.spread = std::max(n.spread, std::hypot(v.pose.x - n.x, v.pose.y - n.y));
      n.heading_spread = std::max(n.heading_spread, angle_diff(v.pose.yaw, n.heading));
    }

    // Edges: the majority next node of each (node, decision).
    struct Tally {
      int count = 0;
      double distance = 0.0;
      const Trial* example = nullptr;
    };
    std::map<std::pair<int, int>, std::map<int, Tally>> tallies;  // (node, decision) -> next node (-1 stuck)
    for (const Trial& t : trials_) {
      const int from = id_of[static_cast<size_t>(visits_[static_cast<size_t>(t.from)].node)];
      const int to = t.to < 0 ? -1 : id_of[static_cast<size_t>(visits_[static_cast<size_t>(t.to)].node)];
      Tally& tl = tallies[{from, t.decision}][to];
      ++tl.count;
      tl.distance += t.distance;
      if (!tl.example) tl.example = &t;
    }
    stats_.trials = 0;
    stats_.agreeing_trials = 0;
    stats_.place_agreeing_trials = 0;
    stats_.pairs = 0;
    double pair_sum = 0.0;
    for (const auto& [key, targets] : tallies) {
      int total = 0, best = -2, best_count = 0;
      for (const auto& [to, tl] : targets) {
        total += tl.count;
        if (tl.count > best_count) {
          best_count = tl.count;
          best = to;
        }
      }
      int same_place = 0;
      for (const auto& [to, tl] : targets)
        if (to == best || (to >= 0 && best >= 0 && g.nodes[static_cast<size_t>(to)].place == g.nodes[static_cast<size_t>(best)].place))
          same_place += tl.count;
      stats_.trials += total;
      stats_.agreeing_trials += best_count;
      stats_.place_agreeing_trials += same_place;
      ++stats_.pairs;
      pair_sum += static_cast<double>(best_count) / total;
      if (best_count < total) ++stats_.uncertain_pairs;
      if (best < 0) continue;  // mostly stuck: no edge
      const Tally& tl = targets.at(best);
      Edge e;
      e.from = key.first;
      e.decision = key.second;
      e.to = best;
      e.distance = tl.distance / tl.count;
      e.agreement = static_cast<double>(best_count) / total;
      e.trials = total;
      e.path = tl.example->trail;
      for (const auto& [to, t] : targets) e.outcomes.push_back({to, t.count});
      std::stable_sort(e.outcomes.begin(), e.outcomes.end(),
                       [](const Edge::Outcome& a, const Edge::Outcome& b) { return a.count > b.count; });
      g.edges.push_back(std::move(e));
    }
    g.index();
    stats_.mean_pair_agreement = stats_.pairs > 0 ? pair_sum / stats_.pairs : 1.0;

    stats_.complete = true;
    for (const Node& n : g.nodes) {
      if (!g.edge(n.id, 0)) stats_.complete = false;
      if (n.kind == NodeKind::Branch && !g.edge(n.id, 1)) stats_.complete = false;
      stats_.max_spread = std::max(stats_.max_spread, n.spread);
      stats_.max_heading_spread = std::max(stats_.max_heading_spread, n.heading_spread);
    }
    stats_.min_separation = std::numeric_limits<double>::infinity();
    stats_.min_heading_separation = std::numeric_limits<double>::infinity();
    for (const Node& a : g.nodes)
      for (const Node& b : g.nodes) {
        if (a.id >= b.id || a.kind != b.kind) continue;
        const double dh = angle_diff(a.heading, b.heading);
        if (a.place == b.place) stats_.min_heading_separation = std::min(stats_.min_heading_separation, dh);
        else if (dh <= cfg_.cluster.heading)
          stats_.min_separation = std::min(stats_.min_separation, std::hypot(a.x - b.x, a.y - b.y));
      }
    if (!std::isfinite(stats_.min_separation)) stats_.min_separation = 0.0;
    if (!std::isfinite(stats_.min_heading_separation)) stats_.min_heading_separation = 0.0;
    stats_.mislocated_visits = 0;
    r.events.reserve(visits_.size());
    for (const Visit& v : visits_) r.events.push_back({v.pose, v.kind, id_of[static_cast<size_t>(v.node)], -1, 0});
    for (const Trial& t : trials_)
      if (t.to >= 0) {
        r.events[static_cast<size_t>(t.to)].from_event = t.from;
        r.events[static_cast<size_t>(t.to)].decision = t.decision;
        r.events[static_cast<size_t>(t.to)].focus = t.focus;
      }
    for (const Visit& v : visits_) {
      const std::optional<int> at = g.locate(v.pose, v.kind);
      if (!at || *at != id_of[static_cast<size_t>(v.node)]) ++stats_.mislocated_visits;
    }
    return r;
  }

  const geometry::World& world_;
  ProbeConfig cfg_;
  const std::function<void(const std::string&)>& progress_;
  std::vector<Visit> visits_;
  std::vector<Trial> trials_;
  std::vector<Centre> centres_;
  ProbeStats stats_;
};

}  // namespace

ProbeResult probe(const geometry::World& world, const std::string& workspace_name,
                  const std::optional<geometry::Pose2>& workspace_start, const ProbeConfig& cfg,
                  const std::function<void(const std::string&)>& progress) {
  validate(cfg);
  Prober p(world, cfg, progress);
  return p.run(workspace_name, workspace_start);
}

std::vector<uint8_t> detector_plan(const Route& route, const branch_detector::DetectorConfig& cfg) {
  return cfg.plan_steps_terminals ? route.program : route.branch_plan;
}

std::vector<ChainEvent> execute(const geometry::World& world, const ChainConfig& cfg, const ChainState& state,
                                std::span<const uint8_t> plan, int events, int max_scans) {
  ChainConfig c = cfg;
  c.sim.range_finder.noise_sigma = 0.0;
  c.sim.range_finder.noise_proportional = 0.0;
  c.sim.range_finder.dropout_probability = 0.0;
  c.sim.slip_sigma = 0.0;
  Chain chain(world, c, state);
  chain.state().detector.set_plan(plan);
  std::vector<ChainEvent> out;
  for (int k = 0; k < events; ++k) {
    std::optional<ChainEvent> e = chain.run_to_event(max_scans);
    if (!e) break;
    out.push_back(std::move(*e));
  }
  return out;
}

RouteCheck check_routes(const geometry::World& world, const ProbeConfig& cfg, const ProbeResult& result, int tau_max,
                        int pairs, uint64_t seed) {
  const Graph& g = result.graph;
  std::vector<std::pair<int, int>> all;
  for (int a = 0; a < g.size(); ++a)
    for (int b = 0; b < g.size(); ++b)
      if (a != b) all.push_back({a, b});
  // A seeded sample without repetition (partial Fisher-Yates).
  Rng rng(seed);
  const size_t n = std::min(all.size(), static_cast<size_t>(std::max(0, pairs)));
  for (size_t i = 0; i < n; ++i) std::swap(all[i], all[i + rng.below(all.size() - i)]);
  RouteCheck rc;
  for (size_t i = 0; i < n; ++i) {
    const auto [a, b] = all[i];
    const std::optional<Route> r = shortest_route(g, a, b, RouteMetric::Distance, tau_max);
    if (!r) continue;
    ++rc.tried;
    const std::vector<ChainEvent> events = execute(world, cfg.chain, result.node_states[static_cast<size_t>(a)],
                                                   detector_plan(*r, cfg.chain.detector), r->steps() + 1,
                                                   cfg.max_scans_per_event);
    if (static_cast<int>(events.size()) != r->steps() + 1) continue;
    bool followed = true;
    for (size_t k = 0; k < events.size(); ++k) followed = followed && g.locate(events[k].pose) == r->nodes[k];
    const std::optional<int> last = g.locate(events.back().pose);
    rc.followed += followed ? 1 : 0;
    rc.arrived += last == b ? 1 : 0;
    rc.arrived_place += last && g.nodes[static_cast<size_t>(*last)].place == g.nodes[static_cast<size_t>(b)].place ? 1 : 0;
  }
  return rc;
}

nlohmann::json graph_file_json(const Graph& g, const std::string& workspace_path, const ProbeConfig& cfg) {
  nlohmann::json j = to_json(g);
  j["workspace_path"] = workspace_path;
  j["probe"] = to_json(cfg);
  return j;
}

nlohmann::json to_json(const ProbeConfig& c) {
  const auto& rf = c.chain.sim.range_finder;
  return {{"seed", c.seed},
          {"starts", c.starts},
          {"start_clearance_m", c.start_clearance},
          {"wander_events", c.wander_events},
          {"warmup_events", c.warmup_events},
          {"trials_per_decision", c.trials_per_decision},
          {"max_rounds", c.max_rounds},
          {"max_scans_per_event", c.max_scans_per_event},
          {"cluster_radius_m", c.cluster.radius},
          {"cluster_heading_rad", c.cluster.heading},
          {"heading_gap_rad", c.heading_gap},
          {"min_mode_events", c.min_mode_events},
          {"noise", "off (range noise, dropout and slip forced to 0)"},
          {"range_finder", {{"beams", rf.beams}, {"arc_rad", rf.arc}, {"period_s", rf.period}}},
          {"detector", {{"speed_mps", c.chain.detector.speed},
                        {"confirm_lag_s", c.chain.detector.confirm_lag},
                        {"refractory_distance_m", c.chain.detector.refractory_distance},
                        {"terminal_range_m", c.chain.detector.terminal_range},
                        {"prefer_rightmost", c.chain.detector.prefer_rightmost},
                        {"plan_steps_terminals", c.chain.detector.plan_steps_terminals}}},
          {"profile", {{"sigma_beams", c.chain.profile.sigma_beams}, {"min_prominence_m", c.chain.profile.min_prominence}, {"tie_margin_m", c.chain.profile.tie_margin}}}};
}

nlohmann::json to_json(const ProbeStats& s) {
  return {{"scans", s.scans},
          {"wander_events", s.wander_events},
          {"forced_trials", s.forced_trials},
          {"trials", s.trials},
          {"agreeing_trials", s.agreeing_trials},
          {"agreement", s.agreement()},
          {"place_agreeing_trials", s.place_agreeing_trials},
          {"place_agreement", s.place_agreement()},
          {"decision_pairs", s.pairs},
          {"uncertain_pairs", s.uncertain_pairs},
          {"mean_pair_agreement", s.mean_pair_agreement},
          {"stuck_trials", s.stuck_trials},
          {"replay_mismatches", s.replay_mismatches},
          {"mislocated_events", s.mislocated_visits},
          {"rounds", s.rounds},
          {"collisions", s.collisions},
          {"complete", s.complete},
          {"min_place_separation_m", s.min_separation},
          {"min_mode_separation_rad", s.min_heading_separation},
          {"max_event_spread_m", s.max_spread},
          {"max_heading_spread_rad", s.max_heading_spread},
          {"wall_seconds", s.wall_seconds}};
}

}  // namespace situated::graph
