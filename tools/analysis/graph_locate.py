"""Each event of a wander run at its node of a `situated map graph` graph.json (shared by the analysis scripts)."""
import math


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
