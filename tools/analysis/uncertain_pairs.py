#!/usr/bin/env python3
"""Where the robot stood when a (node, decision) led to one next node or to another.

    /usr/bin/python3 tools/analysis/uncertain_pairs.py EVENTS.json [--json OUT] [--min-share S]

EVENTS.json: `situated map graph --events-out EVENTS.json` (every probed event with its pose,
node, and the event and decision that led to it). For each (node, decision) with more than one
next node, the events at the node are split by where their trial went. Each outcome is given its
count and the spread of those departures: the mean place along the node's mean heading (along,
m), across it (across, m), the mean heading (deg) and the focus the decision left (deg, robot
frame: where the robot then steered). The largest gap between two outcomes' means says what the
outcome depends on. Typical findings: a branch that fires at two places along the travel (along
differs), two lines through a corridor (across), two arrival headings, or one pose whose decision
sent the robot two ways (focus differs: which maximum x took depended on the detector's state).
Outcomes with a share below --min-share are left out of the gaps.
"""
import argparse
import json
import math
import sys


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def mean_heading(yaws):
    return math.atan2(sum(math.sin(y) for y in yaws), sum(math.cos(y) for y in yaws))


def pairs_of(events):
    """(node, decision) -> {next node: [departures]}: the origin event and the focus its decision left."""
    out = {}
    for e in events:
        k = e.get("from_event", -1)
        if k is None or k < 0:
            continue
        if k >= len(events):
            raise ValueError("event links to event %d, beyond the %d recorded" % (k, len(events)))
        origin = dict(events[k], focus=e.get("focus", 0.0))
        out.setdefault((origin["node"], e["decision"]), {}).setdefault(e["node"], []).append(origin)
    return out


def describe(node_events, outcomes):
    """Per outcome: count and the mean departure in the node's frame; the largest gaps."""
    heading = mean_heading([e["yaw"] for e in node_events])
    cx = sum(e["x"] for e in node_events) / len(node_events)
    cy = sum(e["y"] for e in node_events) / len(node_events)
    c, s = math.cos(heading), math.sin(heading)
    rows = []
    for to, deps in sorted(outcomes.items(), key=lambda kv: -len(kv[1])):
        along = [(d["x"] - cx) * c + (d["y"] - cy) * s for d in deps]
        across = [-(d["x"] - cx) * s + (d["y"] - cy) * c for d in deps]
        rows.append({"to": to, "count": len(deps),
                     "along_m": sum(along) / len(along), "along_range_m": [min(along), max(along)],
                     "across_m": sum(across) / len(across), "across_range_m": [min(across), max(across)],
                     "heading_deg": math.degrees(wrap(mean_heading([d["yaw"] for d in deps]) - heading)),
                     "focus_deg": math.degrees(mean_heading([d["focus"] for d in deps])),
                     "focus_range_deg": [math.degrees(min(d["focus"] for d in deps)),
                                         math.degrees(max(d["focus"] for d in deps))]})
    return heading, rows


def gaps(rows):
    if len(rows) < 2:
        return {"along_m": 0.0, "across_m": 0.0, "heading_deg": 0.0, "focus_deg": 0.0}
    return {k: max(r[k] for r in rows) - min(r[k] for r in rows)
            for k in ("along_m", "across_m", "heading_deg", "focus_deg")}


def analyse(events, min_share=0.05):
    by_node = {}
    for e in events:
        by_node.setdefault(e["node"], []).append(e)
    found = []
    for (node, decision), outcomes in sorted(pairs_of(events).items()):
        if len(outcomes) < 2:
            continue
        total = sum(len(v) for v in outcomes.values())
        heading, rows = describe(by_node[node], outcomes)
        shown = [r for r in rows if r["count"] >= min_share * total]
        found.append({"node": node, "decision": decision, "trials": total, "heading_deg": math.degrees(heading),
                      "agreement": rows[0]["count"] / total, "outcomes": rows, "gaps": gaps(shown)})
    return found


def print_report(found, out):
    if not found:
        print("no (node, decision) with more than one next node", file=out)
        return
    for f in sorted(found, key=lambda f: f["agreement"]):
        g = f["gaps"]
        print("node %d, x = %d: %d trials, agreement %.3f; outcome gaps: along %.2f m, across %.2f m, heading %.0f deg, "
              "focus %.0f deg" % (f["node"], f["decision"], f["trials"], f["agreement"], g["along_m"], g["across_m"],
                                  g["heading_deg"], g["focus_deg"]), file=out)
        for r in f["outcomes"]:
            print("  -> %3d  %4d  along %+.2f [%+.2f, %+.2f] m, across %+.2f [%+.2f, %+.2f] m, heading %+.0f deg, "
                  "focus %+.0f [%+.0f, %+.0f] deg"
                  % (r["to"], r["count"], r["along_m"], *r["along_range_m"], r["across_m"], *r["across_range_m"],
                     r["heading_deg"], r["focus_deg"], *r["focus_range_deg"]), file=out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("events", help="EVENTS.json of situated map graph --events-out")
    ap.add_argument("--json", help="also write the analysis here")
    ap.add_argument("--min-share", type=float, default=0.05,
                    help="outcomes below this share of a pair's trials are left out of its gaps")
    a = ap.parse_args()
    try:
        events = json.load(open(a.events))
        if not isinstance(events, list):
            raise ValueError("not a list of events")
        found = analyse(events, a.min_share)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print("uncertain_pairs: %s: %s" % (a.events, e), file=sys.stderr)
        return 1
    print_report(found, sys.stdout)
    if a.json:
        json.dump({"events": a.events, "uncertain_pairs": found}, open(a.json, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
