#!/usr/bin/python3
"""Front-end tracks on the real DAVIS346 recording: statistics and one picture.

Reads the tracks.txt that `gpeio track` wrote from each container of the same recording (gpeio
tracks v1: t_ns feature_id u v), checks that they are the same tracks (same ids, pixels within
1e-3 px, stamps within 1 us: the bag stores seconds as float64), and prints, in Markdown: the
number of tracks and observations, each track's length in time and in observations
(min / median / max and a histogram), and the events that fell inside each track's patch
(PATCH x PATCH pixels centred on its last observed position) while it was tracked, from the
recording's events.txt (`gpeio convert`). Draws the tracks over the first APS frame (PNG).

  /usr/bin/python3 reports/report/real_davis346_tracks.py --tracks A/tracks.txt \\
      --same-as B/tracks.txt --events CONV/events.txt --frame CONV/images/frame_00000000.png \\
      --png reports/frontend/figures/real_davis346_tracks.png
"""
import argparse
import bisect
import collections
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from PIL import Image  # noqa: E402


def read_tracks(path):
    """{feature_id: [(t_ns, u, v), ...]} in file order (time order per feature)."""
    tracks = collections.OrderedDict()
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                continue
            p = line.split()
            if len(p) != 4:
                sys.exit(f"{path}:{n}: expected 't_ns feature_id u v', got {len(p)} columns")
            tracks.setdefault(int(p[1]), []).append((int(p[0]), float(p[2]), float(p[3])))
    return tracks


def same_tracks(a, b, name_a, name_b):
    """Largest stamp (ns) and pixel differences; exits naming the first difference when a and b
    are not the same tracks (stamps within 1 us, pixels within 1e-3 px)."""
    if list(a) != list(b):
        sys.exit(f"{name_a} and {name_b} have different feature ids")
    dt = dpx = 0
    for fid in a:
        if len(a[fid]) != len(b[fid]):
            sys.exit(f"feature {fid}: {len(a[fid])} observations in {name_a}, {len(b[fid])} in {name_b}")
        for (ta, ua, va), (tb, ub, vb) in zip(a[fid], b[fid]):
            dt, dpx = max(dt, abs(ta - tb)), max(dpx, abs(ua - ub), abs(va - vb))
            if abs(ta - tb) > 1000 or max(abs(ua - ub), abs(va - vb)) > 1e-3:
                sys.exit(f"feature {fid} at {ta} ns: ({ua}, {va}) in {name_a}, ({ub}, {vb}) at {tb} ns in {name_b}")
    return dt, dpx


def read_events(path):
    """(t_ns, x, y) of an ECD events.txt (t in seconds), in file (time) order."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            t, x, y, _ = line.split()
            s, _, frac = t.partition(".")
            out.append((int(s) * 10**9 + int((frac + "000000000")[:9]), int(x), int(y)))
    return out


def patch_events(track, events, times, half):
    """Events inside the patch around the track's latest observation, first to last observation."""
    n = 0
    k = 0
    lo = bisect.bisect_left(times, track[0][0])
    hi = bisect.bisect_right(times, track[-1][0])
    for t, x, y in events[lo:hi]:
        while k + 1 < len(track) and track[k + 1][0] <= t:
            k += 1
        if abs(x - track[k][1]) <= half and abs(y - track[k][2]) <= half:
            n += 1
    return n


def summary(name, values, unit, fmt):
    return (f"| {name} | {fmt % min(values)} | {fmt % statistics.median(values)} | "
            f"{fmt % max(values)} | {unit} |")


def histogram(values, edges, unit):
    rows = []
    for lo, hi in zip(edges, edges[1:] + [None]):
        n = sum(1 for v in values if v >= lo and (hi is None or v < hi))
        rows.append(f"| {lo}{'+' if hi is None else ' - ' + str(hi)} {unit} | {n} |")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tracks", required=True, help="tracks.txt from one container")
    ap.add_argument("--same-as", help="tracks.txt from the other container: must be the same tracks")
    ap.add_argument("--events", required=True, help="events.txt of the recording (gpeio convert)")
    ap.add_argument("--frame", required=True, help="first APS frame PNG (gpeio convert)")
    ap.add_argument("--png", required=True, help="picture to write")
    ap.add_argument("--imu", help="imu.txt of the recording (gpeio convert): prints its mean rotation rate")
    ap.add_argument("--focal", type=float, default=300.0, help="focal length of the camera model, px (300)")
    ap.add_argument("--patch", type=int, default=25, help="tracker patch size, px (25)")
    ap.add_argument("--min-obs", type=int, default=8, help="count the tracks with at least this many observations")
    ap.add_argument("--min-ms", type=float, default=50.0, help="... and spanning at least this many ms")
    a = ap.parse_args()
    tracks = read_tracks(a.tracks)
    if not tracks:
        sys.exit(f"{a.tracks}: no tracks")
    same = None
    if a.same_as:
        same = same_tracks(tracks, read_tracks(a.same_as), a.tracks, a.same_as)
    events = read_events(a.events)
    times = [e[0] for e in events]
    dur_ms = [(t[-1][0] - t[0][0]) * 1e-6 for t in tracks.values()]
    n_obs = [len(t) for t in tracks.values()]
    n_ev = [patch_events(t, events, times, a.patch // 2) for t in tracks.values()]
    moved = [((t[-1][1] - t[0][1]) ** 2 + (t[-1][2] - t[0][2]) ** 2) ** 0.5 for t in tracks.values()]
    long_ones = sum(1 for d, n in zip(dur_ms, n_obs) if d >= a.min_ms and n >= a.min_obs)
    print(f"{len(tracks)} tracks, {sum(n_obs)} observations")
    if same:
        print(f"the same tracks from {a.same_as}: largest differences {same[0]} ns, {same[1]:.1e} px")
    print(f"{long_ones} tracks with >= {a.min_obs} observations spanning >= {a.min_ms:g} ms\n")
    if a.imu:
        rates = []
        with open(a.imu) as f:
            for line in f:
                if not line.startswith("#"):
                    p = [float(v) for v in line.split()]
                    rates.append((p[4] ** 2 + p[5] ** 2 + p[6] ** 2) ** 0.5)
        span_s = (times[-1] - times[0]) * 1e-9
        mean = sum(rates) / len(rates)
        print(f"gyroscope: mean |omega| {mean:.3f} rad/s over {len(rates)} samples; over the {span_s:.3f} s "
              f"of events that turns the image by about {a.focal * mean * span_s:.1f} px at f = {a.focal:g} px\n")
    print("| per track | min | median | max | unit |\n|---|---|---|---|---|")
    print(summary("length in time", dur_ms, "ms", "%.1f"))
    print(summary("length in observations", n_obs, "observations", "%d"))
    print(summary(f"events in its {a.patch}x{a.patch} patch while tracked", n_ev, "events", "%d"))
    print(summary("displacement first -> last", moved, "px", "%.2f"))
    print("\n| length in time | tracks |\n|---|---|")
    print("\n".join(histogram(dur_ms, [0, 25, 50, 75], "ms")))
    print("\n| length in observations | tracks |\n|---|---|")
    print("\n".join(histogram(n_obs, [4, 8, 16, 32], "obs")))

    img = mpimg.imread(a.frame)
    h, w = img.shape[0], img.shape[1]
    fig = plt.figure(figsize=(w / 100.0 * 1.5, h / 100.0 * 1.5), dpi=100)  # 1.5x the sensor: < 100 kB
    ax = fig.add_axes([0, 0, 1, 1])
    ax.imshow(img, cmap="gray", vmin=0, vmax=1 if img.max() <= 1 else 255, interpolation="nearest")
    cmap = plt.get_cmap("viridis")
    for d, t in zip(dur_ms, tracks.values()):
        c = cmap(min(1.0, d / 100.0))
        ax.plot([o[1] for o in t], [o[2] for o in t], "-", color=c, linewidth=1.5)
        ax.plot(t[0][1], t[0][2], "o", color=c, markersize=3)
        half = a.patch / 2
        ax.add_patch(plt.Rectangle((t[-1][1] - half, t[-1][2] - half), a.patch, a.patch, fill=False,
                                   edgecolor=c, linewidth=0.5))
    ax.text(4, h - 6, f"{len(tracks)} tracks (colour: length 0-100 ms; box: {a.patch} px patch)",
            color="white", fontsize=7)
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)
    ax.axis("off")
    fig.savefig(a.png, dpi=100)
    # A 64-colour palette keeps the picture small (the repository's figures stay under 100 kB).
    Image.open(a.png).convert("RGB").quantize(colors=64).save(a.png, optimize=True)
    print(f"\nwrote {a.png}")


if __name__ == "__main__":
    main()
