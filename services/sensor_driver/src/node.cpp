#include "situated/sensor_driver/node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <mutex>

#include "situated/msgs/borrow.hpp"
#include "situated/msgs/topics.hpp"
#include "situated/msgs/types.hpp"
#include "situated/service/subscription.hpp"

namespace situated::sensor_driver {

using namespace std::chrono_literals;

NodeConfig default_node_config() { return NodeConfig{}; }

void declare(service::Params& p, NodeConfig& c) {
  p.add("profile.beams", &c.profile.beams, "N, beams of the range profile (paper: 24)");
  p.add("profile.arc", &c.profile.arc, "rad, frontal arc of the profile (paper: 160 deg)");
  p.add("profile.range_min", &c.profile.range_min, "m, readings are clamped up to this (paper: 0.2)");
  p.add("profile.range_max", &c.profile.range_max, "m, readings are clamped down to this (paper: 5.0)");
  p.add("profile.sigma_beams", &c.profile.sigma_beams, "beams, std. dev. of the Gaussian filter across beams");
  p.add("profile.min_prominence", &c.profile.min_prominence, "m, least prominence of a local maximum");
  p.add("profile.edge_beams", &c.profile.edge_beams,
        "beams: a peak this close to an end of the arc, with no higher peak toward it, is judged by its other side alone (0: off)");
  p.add("profile.tie_margin", &c.profile.tie_margin,
        "m, peaks within this of each other's height are a tie won by the preferred side (0: plain prominence)");
  p.add("profile.tie_prefers_right", &c.profile.tie_prefers_right, "ties go to the right-hand peak (false: left-hand)");
  p.add("profile.sector_mean", &c.profile.sector_mean,
        "the profile (not the ranges) takes the mean of the scan's readings in a beam's sector (false: the nearest; beyond the paper)");
}

namespace {
// A scan we can use, or the reason we drop it.
const char* check_scan(const msgs::LaserScan& s) {
  if (s.ranges._length == 0) return "ranges is empty";
  if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_increment) || s.angle_increment == 0.0f)
    return "angle_min/angle_increment not finite or increment zero";
  if (!std::isfinite(s.range_min) || !std::isfinite(s.range_max)) return "range_min/range_max not finite";
  return nullptr;
}
}  // namespace

int run(service::Context& ctx, const NodeConfig& cfg) {
  validate(cfg.profile);
  dds::Writer<msgs::RangeProfile> out(ctx.participant, ctx.topic(msgs::topics::kRangeProfile),
                                      msgs::topics::qos(msgs::topics::kRangeProfile, ctx.lockstep));
  // In lock-step mode nothing may be lost: subscribe to scans only once our output is heard.
  if (ctx.lockstep) {
    ctx.waiting(fmt::format("lock-step: waiting for a reader of {}", out.topic_name()));
    while (!ctx.shutdown.requested() && !out.wait_for_matched(1, 200ms)) {}
  }
  std::mutex mu;  // the callback may run on more than one delivery thread
  uint64_t published = 0;
  service::Subscription<msgs::LaserScan> in(ctx, msgs::topics::kScan, "a scan", mu, [&](const msgs::LaserScan& scan) {
    if (const char* why = check_scan(scan)) throw service::Dropped(why);
    ScanView view;
    view.angle_min = scan.angle_min;
    view.angle_increment = scan.angle_increment;
    view.range_min = scan.range_min;
    view.range_max = scan.range_max;
    view.ranges = msgs::as_span(scan.ranges);
    Profile p = make_profile(view, cfg.profile);

    msgs::RangeProfile m{};
    m.header = scan.header;  // same stamp and frame as the scan
    m.angle_min = static_cast<float>(p.angle_min);
    m.angle_increment = static_cast<float>(p.angle_increment);
    m.range_min = static_cast<float>(cfg.profile.range_min);
    m.range_max = static_cast<float>(cfg.profile.range_max);
    msgs::borrow(m.ranges, p.ranges);
    msgs::borrow(m.profile, p.profile);
    msgs::borrow(m.maxima, p.maxima);
    out.write(m);
    ++published;
  });
  // Scans are handled in Cyclone's delivery thread as they arrive: no thread hand-off per hop.
  in.start();
  ctx.ready(fmt::format("{} -> {}", in.topic_name(), out.topic_name()));
  ctx.wait_for_shutdown();
  std::lock_guard<std::mutex> lock(mu);
  ctx.log->info("published {} profiles, dropped {} scans", published, in.dropped());
  return 0;
}

}  // namespace situated::sensor_driver
