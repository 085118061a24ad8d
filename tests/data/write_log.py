"""Write a flight log for tests/review.rs: a MAVLink telemetry log (.tlog)
with pymavlink, or a PX4 ULog (.ulg) written here from the ULog file format
specification (docs.px4.io, "ULog File Format").

usage: python3 write_log.py SPEC.json OUT.tlog|OUT.ulg

SPEC (JSON): {
  "points": [[lat, lon, alt_amsl], ...],  the planned path (a front's geo points)
  "east_m": 5.0, "up_m": 0.0,   offset of the flown track from the plan
  "rate_hz": 5.0, "speed_m_s": 8.0,
  "positions": true,            false: heartbeats only
  "corrupt_every": 0,           >0: flip a latitude bit of every Nth position frame
  "intruder": false             true: a second vehicle (system 2) 30 km away
}

The flown track walks the planned polyline at speed_m_s, one fix every
1/rate_hz s, offset east_m east and up_m up. Odd fixes go out as MAVLink v1
frames, even ones as v2 (pymavlink trims a v2 payload's trailing zeros, and
vx .. hdg are 0 here, so those frames are short). Two fixes at latitude and
longitude 0 (no GPS yet) come first. Each packet is preceded by its 8-byte
big-endian microsecond stamp, as QGroundControl writes a tlog.

A .ulg holds the same fixes (the two at 0, 0 included) as the topic
vehicle_global_position (timestamp in us since boot, lat / lon as double
degrees, alt as float m above sea level); corrupt_every and intruder do not
apply to it.

Prints JSON: the fixes kept, their duration, and each kept fix's
cross-track (its horizontal distance from the polyline) worked out here in a
local frame of the ellipsoid's radii of curvature at the first point.
"""

import json
import math
import struct
import sys


A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)


def radii(lat):
    s = math.sin(math.radians(lat))
    w = math.sqrt(1 - E2 * s * s)
    return A * (1 - E2) / w**3, A / w  # meridian, prime vertical


BOOT0_MS = 250_000
STAMP0_US = 1_766_000_000_000_000


def track(spec):
    """The fixes: (k, t_ms, lat_e7, lon_e7, alt_mm, cross_track_m or None)."""
    pts = spec["points"]
    lat0, lon0 = pts[0][0], pts[0][1]
    m, n = radii(lat0)
    ky, kx = math.radians(1) * m, math.radians(1) * n * math.cos(math.radians(lat0))
    local = [((p[1] - lon0) * kx, (p[0] - lat0) * ky, p[2]) for p in pts]
    lengths = [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(local, local[1:])]
    rate, speed = spec["rate_hz"], spec["speed_m_s"]
    count = int(sum(lengths) / speed * rate) + 1

    def at(d):
        for a, b, l in zip(local, local[1:], lengths):
            if d <= l:
                u = 0.0 if l == 0 else d / l
                return [a[i] + u * (b[i] - a[i]) for i in range(3)]
            d -= l
        return list(local[-1])

    def cross(x, y):
        best = float("inf")
        for a, b in zip(local, local[1:]):
            dx, dy = b[0] - a[0], b[1] - a[1]
            l2 = dx * dx + dy * dy
            u = 0.0 if l2 == 0 else max(0.0, min(1.0, ((x - a[0]) * dx + (y - a[1]) * dy) / l2))
            best = min(best, math.hypot(a[0] + u * dx - x, a[1] + u * dy - y))
        return best

    fixes = []
    for k in range(-2, count):
        t_ms = BOOT0_MS + round(k * 1000 / rate)
        if k < 0:
            fixes.append((k, t_ms, 0, 0, 0, None))
            continue
        x, y, z = at(k * speed / rate)
        x += spec["east_m"]
        z += spec.get("up_m", 0.0)
        lat = round((lat0 + y / ky) * 1e7)
        lon = round((lon0 + x / kx) * 1e7)
        fixes.append((k, t_ms, lat, lon, round(z * 1000), cross(x, y)))
    return fixes


def write_tlog(spec, fixes, path):
    """The fixes as GLOBAL_POSITION_INT; returns the indices of those corrupted."""
    from pymavlink.dialects.v20 import common as mavlink2

    out = open(path, "wb")
    mav = mavlink2.MAVLink(None, srcSystem=1, srcComponent=1)
    other = mavlink2.MAVLink(None, srcSystem=2, srcComponent=1)

    def write(stamp_us, msg, link=mav, v1=False, flip=None):
        buf = bytearray(msg.pack(link, force_mavlink1=v1))
        if flip is not None:
            buf[flip] ^= 0x40
        out.write(struct.pack(">Q", stamp_us) + bytes(buf))

    corrupted = set()
    every = spec.get("corrupt_every", 0)
    for k, t_ms, lat, lon, alt, _ in fixes:
        stamp = STAMP0_US + t_ms * 1000
        if k % 5 == 0:
            write(stamp - 100, mav.heartbeat_encode(2, 3, 0, 0, 4))
        if not spec.get("positions", True):
            continue
        msg = mav.global_position_int_encode(t_ms, lat, lon, alt, 60000, 0, 0, 0, 0)
        v1 = k % 2 == 1
        flip = None
        if k >= 0 and every and k % every == 3:
            # Latitude's third byte: 0.42 degrees off if it were believed.
            flip = (6 if v1 else 10) + 6
            corrupted.add(k)
        write(stamp, msg, v1=v1, flip=flip)
        if spec.get("intruder") and k >= 0 and k % 7 == 0:
            far = other.global_position_int_encode(t_ms, lat + 2_700_000, lon, 1000, 0, 0, 0, 0, 0)
            write(stamp + 5, far, link=other)
    out.close()
    return corrupted


def ulog_message(kind, body):
    return struct.pack("<HB", len(body), ord(kind)) + body


def write_ulog(fixes, path):
    fmt = b"vehicle_global_position:uint64_t timestamp;double lat;double lon;float alt;"
    out = open(path, "wb")
    out.write(b"ULog" + bytes([0x01, 0x12, 0x35]) + bytes([1]) + struct.pack("<Q", 0))
    out.write(ulog_message("B", bytes(16) + struct.pack("<3Q", 0, 0, 0)))
    out.write(ulog_message("F", fmt))
    out.write(ulog_message("A", struct.pack("<BH", 0, 0) + b"vehicle_global_position"))
    for _, t_ms, lat, lon, alt, _ in fixes:
        data = struct.pack("<HQddf", 0, t_ms * 1000, lat / 1e7, lon / 1e7, alt / 1000)
        out.write(ulog_message("D", data))
    out.close()


def main():
    spec = json.load(open(sys.argv[1]))
    fixes = track(spec)
    if sys.argv[2].endswith(".ulg"):
        write_ulog(fixes, sys.argv[2])
        corrupted = set()
    else:
        corrupted = write_tlog(spec, fixes, sys.argv[2])
    kept = [f for f in fixes if f[5] is not None and f[0] not in corrupted]
    if not spec.get("positions", True):
        kept = []
    json.dump(
        {
            "samples": len(kept),
            "duration_s": (kept[-1][1] - kept[0][1]) / 1000 if kept else 0,
            "cross_track_m": [f[5] for f in kept],
            "corrupted": len(corrupted),
        },
        sys.stdout,
    )


main()
