"""Each event of a wander run at its node of a `situated map graph` graph.json (shared by the analysis scripts)."""
import math


def sequence_events(seq):
    """The events of a learning.json's `sequence` as locate() takes them (true pose and decision),
    or None when an event records no pose (a learning run written before events carried poses, or a pose null)."""
    if not all(s.get("pose") for s in seq):
        return None
    return [{"x": s["pose"]["x"], "y": s["pose"]["y"], "yaw": s["pose"]["yaw"], "decision": s["x"]} for s in seq]


def locate(events, graph):
    """The id of the nearest node within the graph's own gates (radius, heading) for each event, or None."""
    nodes = [(n["id"], n["x"], n["y"], n["heading"]) for n in graph["nodes"]]
    radius, heading = graph["locate"]["radius_m"], graph["locate"]["heading_rad"]
    out = []
    for e in events:
        best = None
        for i, x, y, h in nodes:
            d = math.hypot(e["x"] - x, e["y"] - y)
            dh = abs((e["yaw"] - h + math.pi) % (2 * math.pi) - math.pi)
            if d < radius and dh < heading and (best is None or d < best[1]):
                best = (i, d)
        out.append(best[0] if best else None)
    return out
