#!/usr/bin/env python3
"""Heights above the source DEM along every path of a `geo` front, read
independently of nmopso: rasterio reads the DEM, pyproj converts the
front's frame (its `frame_definition`) to longitude / latitude, the
bilinear interpolation is written here.

Usage: geo_source.py FRONT DEM STEP
Prints one line: `<samples> <lowest agl> <highest agl>` over every
solution's segments sampled STEP metres apart (frame metres, both ends of
each segment included), then one line per solution, `<i> <lo> <hi>`.
"""
import json
import math
import sys

import numpy as np
import pyproj
import rasterio


def main():
    front_path, dem_path, step = sys.argv[1], sys.argv[2], float(sys.argv[3])
    with open(front_path) as f:
        front = json.load(f)
    frame = front["problem"]["frame_definition"]
    to_lonlat = pyproj.Transformer.from_crs(
        pyproj.CRS.from_proj4(frame), "EPSG:4326", always_xy=True
    )
    with rasterio.open(dem_path) as dem:
        heights = dem.read(1).astype(np.float64)
        inverse = ~dem.transform
        nodata = dem.nodata
        # PixelIsArea: pixel (col, row) covers [col, col + 1) x [row, row + 1)
        # of the transform; its height is at its centre (col + 0.5, row + 0.5).
        assert dem.tags().get("AREA_OR_POINT", "Area") == "Area", dem.tags()
    if nodata is not None:
        heights[heights == nodata] = 0.0
    heights[~np.isfinite(heights)] = 0.0
    heights = np.maximum(heights, 0.0)  # the planner reads sea below 0 as 0
    rows, cols = heights.shape

    def ground(lon, lat):
        c, r = inverse * (lon, lat)
        u = np.clip(np.asarray(c) - 0.5, 0.0, cols - 1)
        v = np.clip(np.asarray(r) - 0.5, 0.0, rows - 1)
        i = np.minimum(np.floor(u).astype(int), cols - 2)
        j = np.minimum(np.floor(v).astype(int), rows - 2)
        a, b = u - i, v - j
        h = heights
        north = h[j, i] + a * (h[j, i + 1] - h[j, i])
        south = h[j + 1, i] + a * (h[j + 1, i + 1] - h[j + 1, i])
        return north + b * (south - north)

    total, lo, hi, lines = 0, math.inf, -math.inf, []
    for k, s in enumerate(front["solutions"]):
        w = np.array(s["waypoints"], dtype=np.float64)
        slo, shi = math.inf, -math.inf
        for p, q in zip(w[:-1], w[1:]):
            n = max(1, math.ceil(math.hypot(q[0] - p[0], q[1] - p[1]) / step))
            t = np.arange(n + 1) / n
            pts = p[None, :] + t[:, None] * (q - p)[None, :]
            lon, lat = to_lonlat.transform(pts[:, 0], pts[:, 1])
            agl = pts[:, 2] - ground(np.asarray(lon), np.asarray(lat))
            total += len(agl)
            slo, shi = min(slo, agl.min()), max(shi, agl.max())
        lines.append(f"{k} {slo:.6f} {shi:.6f}")
        lo, hi = min(lo, slo), max(hi, shi)
    print(f"{total} {lo:.6f} {hi:.6f}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
