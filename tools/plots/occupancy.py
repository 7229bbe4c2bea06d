"""The occupancy grid of a workspace (`situated map show` JSON: width, height, resolution,
origin, data in ROS 0/100/-1 values) drawn on a matplotlib axis."""
import numpy as np


def draw_map(ax, m):
    """Draws map m on ax (free white, occupied black, unknown grey); returns its extent."""
    w, h, res = m["width"], m["height"], m["resolution"]
    ox, oy = m["origin"][0], m["origin"][1]
    grid = np.array(m["data"], dtype=float).reshape(h, w)
    # -1 unknown -> grey, 0 free -> white, 100 occupied -> black
    shade = np.where(grid < 0, 0.75, 1.0 - grid / 100.0)
    extent = [ox, ox + w * res, oy, oy + h * res]
    ax.imshow(shade, cmap="gray", vmin=0, vmax=1, origin="lower", extent=extent, interpolation="nearest")
    return extent
