#!/usr/bin/python3
"""Diagnosis: a track file with its errors replaced, to tell which part of a from-events error
comes from the tracker's error process and which from the track set itself (which points are
tracked, when, for how long). Reads a track file (gpeio tracks v1) and its eval-tracks
--details errors (track_errors.csv) and writes a track file with the same features at the same
times whose pixels are:
  exact  the truth (the projection of the surface point each track follows);
  iid    the truth plus independent N(0, sigma^2) noise per axis;
  bias   the truth plus one N(0, sigma^2) offset per track and axis;
  process  the truth plus, per axis, a per-track process of variance sigma^2 (--process B,C,T):
           a constant offset per track (share B), an exponentially correlated part (share C,
           time T: C exp(-dt / T) between two observations of one track) and white noise (the
           rest), independent across tracks: the back-end's error model with a track offset
           (obs_offset_share B, obs_corr_share C, obs_corr_time_s T) made true;
or the tracked pixels with only some of them replaced by the truth:
  exact-gross      the observations whose error is above --threshold px;
  exact-young      the observations of a track younger than --age s;
  exact-unchecked  the observations before the track's first frame check (the first frame of
                   --frames, a dataset's images.txt, after its first observation);
  exact-doomed     every observation of a track (segment) that the front-end later dropped:
                   its --lifecycle row (gpeio track --lifecycle) ends frame_mismatch,
                   smoothness or epipolar;
  debias           each track's mean error subtracted (its zero-mean part kept);
  exact-along      the along-motion component of each observation's error set to 0 (the
                   cross-motion one kept); the motion is the truth's central difference over
                   the observations two before and two after (fewer at a track's ends), as in
                   track_trail.py; an observation whose truth does not move is kept;
  debias-along     each track's mean along-motion error removed along each observation's own
                   motion direction (the along-motion scatter and all of the cross kept);
  detrend-along    each track's straight line in time through its along-motion errors (least
                   squares: its mean and its drift) removed along each observation's own motion
                   direction (the along-motion scatter about the line and all of the cross kept);
  lead-along       each observation moved forward along its true motion by --shift px (a lead of
                   one size that points exactly along the motion);
or the tracked pixels perturbed by something neutral (seeded; no --errors needed):
  jitter           plus independent N(0, sigma^2) noise per axis and observation;
  offset           plus one constant per track of length --shift px in a random direction;
or, keeping the tracked pixels, without some observations:
  drop-obs     the observations whose error is above --threshold px;
  drop-tracks  every track with an observation whose error is above --threshold px;
or, keeping every pixel (no --errors needed), with the track set reshaped:
  reshape      each track cut into pieces under new ids, a piece's life drawn from the track
               lives of --life-like (an event track file) or fixed (--life s); a gap above
               --max-gap s (1.5) also ends a piece (event tracks never return under their id); with
               --max-concurrent N (or the median concurrency of --cap-like, in 0.1 s bins) a
               piece starting while N are alive is dropped.
exact and the exact-* modes (exact-along: the observations whose along-motion error is set to 0)
take --select, conditions that every replaced observation must meet (the others are kept as
tracked), e.g. --select "life>=0.5,t<2.75": KEY<VALUE or KEY>=VALUE, comma-separated, KEY one of
t (s), age (s since the track's first observation), life (s, the track's last observation's
age), radius (px from --principal-point CX CY), depth (m), step (the observation's
patch_depth_step, gpeio eval-tracks --details --patch-depths H: the largest relative depth step
in the patch about its true pixel, above about 0.1 an occlusion edge), stepmax (the track's
largest step over its observations). exact also
takes --time-shift S: each replaced pixel is the truth at t + S instead of t (the truth's velocity
as in exact-along times S; a deliberate time offset of the observation).
A track's first observation has no truth in track_errors.csv (it defines the point) and is kept
as tracked. Seeded (--seed), so the same inputs give the same file.

  /usr/bin/python3 reports/report/track_oracle.py --tracks T/tracks.txt --errors T/track_errors.csv \\
      --mode exact --out exact.txt
  gpeio run --dataset D --tracks exact.txt --out R
  /usr/bin/python3 reports/report/track_oracle.py --tracks D/tracks_ideal.txt --mode reshape \\
      --life-like T/tracks.txt --cap-like T/tracks.txt --out chopped_capped.txt
"""
import argparse
import bisect
import collections
import csv
import math
import os
import random
import re
import sys


# The modes that move each observation along its true motion (along_corrections).
ALONG_MODES = ("exact-along", "debias-along", "detrend-along", "lead-along")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tracks", required=True, help="track file (gpeio tracks v1)")
    ap.add_argument("--errors", help="its track_errors.csv (gpeio eval-tracks --details); not for reshape")
    ap.add_argument("--mode", choices=["exact", "iid", "bias", "process", "exact-gross", "exact-young", "exact-unchecked",
                                       "exact-doomed", "debias", "exact-along", "debias-along", "detrend-along", "lead-along", "jitter",
                                       "offset", "drop-obs", "drop-tracks", "reshape"], required=True)
    ap.add_argument("--age", type=float, help="s, exact-young: replace the observations younger than this")
    ap.add_argument("--frames", help="exact-unchecked: the dataset's images.txt (frame times in s)")
    ap.add_argument("--lifecycle", help="exact-doomed: track_lifecycle.csv of the same gpeio track run")
    ap.add_argument("--drop-selected", action="store_true",
                    help="exact-gross/-young/-unchecked/-doomed: drop the selected observations instead")
    ap.add_argument("--life", type=float, help="s, reshape: every piece's life")
    ap.add_argument("--life-like", help="reshape: draw each piece's life from this track file's track lives")
    ap.add_argument("--max-gap", type=float, default=1.5, help="s, reshape: a longer gap ends a piece (1.5)")
    ap.add_argument("--max-concurrent", type=int, default=0, help="reshape: at most N pieces alive (0: no cap)")
    ap.add_argument("--cap-like", help="reshape: cap at the median concurrency (0.1 s bins) of this track file")
    ap.add_argument("--threshold", type=float, default=3.0, help="px, for the drop modes and exact-gross (3)")
    ap.add_argument("--sigma", type=float, default=0.26, help="px per axis for iid, bias, process and jitter (0.26)")
    ap.add_argument("--process", help="B,C,T for --mode process: offset share, correlated share, its time in s")
    ap.add_argument("--shift", type=float, default=0.05,
                    help="px, offset: each track's constant shift; lead-along: the forward shift (0.05)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--select", help="exact, exact-*: replace only observations meeting these conditions, "
                    "e.g. 'life>=0.5,radius<100' (keys t, age, life, radius, depth; < or >=)")
    ap.add_argument("--principal-point", type=float, nargs=2, metavar=("CX", "CY"),
                    help="px, for --select radius")
    ap.add_argument("--time-shift", type=float, default=0.0,
                    help="s, exact: each replaced pixel is the truth at t + this (0)")
    ap.add_argument("--image-size", type=int, nargs=2, metavar=("W", "H"),
                    help="drop replaced pixels outside this image (gpeio run refuses them); default: keep all")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if not a.sigma >= 0:
        sys.exit(f"--sigma {a.sigma}: must be >= 0")
    if not a.shift >= 0:
        sys.exit(f"--shift {a.shift}: must be >= 0")
    if os.path.exists(a.out):
        sys.exit(f"{a.out} exists")
    process = parse_process(a)
    if a.mode == "reshape":
        return reshape(a)
    if not a.errors and a.mode not in ("jitter", "offset"):
        sys.exit(f"--mode {a.mode} needs --errors")
    if a.drop_selected and (not a.mode.startswith("exact-") or a.mode == "exact-along"):
        sys.exit(f"--drop-selected: only for exact-gross, exact-young, exact-unchecked, exact-doomed (got {a.mode})")
    conditions = parse_select(a)
    if a.time_shift and a.mode != "exact":
        sys.exit(f"--time-shift: only for --mode exact (got {a.mode})")
    if not math.isfinite(a.time_shift):
        sys.exit(f"--time-shift {a.time_shift}: must be finite")
    if a.mode == "exact-young" and not (a.age is not None and a.age > 0):
        sys.exit(f"--mode exact-young needs --age S > 0 (got {a.age})")
    if a.mode == "exact-unchecked" and not a.frames:
        sys.exit("--mode exact-unchecked needs --frames IMAGES_TXT")
    if a.mode == "exact-doomed" and not a.lifecycle:
        sys.exit("--mode exact-doomed needs --lifecycle TRACK_LIFECYCLE_CSV")
    truth, bad_obs, bad_tracks, ages, depths, steps = {}, set(), set(), {}, {}, {}
    err_sum = collections.defaultdict(lambda: [0.0, 0.0, 0])  # per track: sum of e_u, e_v, count
    with open(a.errors or os.devnull) as f:
        for n, r in enumerate(csv.DictReader(f), 2):
            try:
                key = (int(r["feature_id"]), int(r["t_ns"]))
                truth[key] = (float(r["u_gt"]), float(r["v_gt"]))
                eu, ev = float(r["u"]) - truth[key][0], float(r["v"]) - truth[key][1]
                ages[key] = float(r["age_s"])
                depths[key] = float(r["depth_m"])
                if "patch_depth_step" in r:
                    steps[key] = float(r["patch_depth_step"])
            except (KeyError, ValueError):
                sys.exit(f"{a.errors}:{n}: bad row")
            if not (math.isfinite(eu) and math.isfinite(ev)):
                sys.exit(f"{a.errors}:{n}: non-finite error ({eu}, {ev})")
            acc = err_sum[key[0]]
            acc[0] += eu
            acc[1] += ev
            acc[2] += 1
            if math.hypot(eu, ev) > a.threshold:
                bad_obs.add(key)
                bad_tracks.add(key[0])
    replace = select_replaced(a, truth, ages, bad_obs)
    if conditions:
        if any(k in ("step", "stepmax") for k, _op, _v in conditions) and len(steps) != len(truth):
            sys.exit(f"--select step/stepmax: {a.errors} has no patch_depth_step column "
                     "(gpeio eval-tracks --details --patch-depths H)")
        keep = selected(conditions, truth, ages, depths, a.principal_point, steps)
        replace = keep if replace is None else replace & keep
    if a.time_shift:
        truth = shifted_truth(truth, a.time_shift)
    along = (along_corrections(a.mode, truth, a.errors, a.shift)
             if a.mode in ALONG_MODES else {})
    if conditions and a.mode == "exact-along":
        along = {k: d for k, d in along.items() if k in keep}
    rng = random.Random(a.seed)
    offsets = collections.defaultdict(lambda: (rng.gauss(0, a.sigma), rng.gauss(0, a.sigma)))
    shifts = {}
    replaced = kept = outside = 0
    tmp = a.out + ".partial"
    with open(a.tracks) as fin, open(tmp, "w") as fout:
        for n, line in enumerate(fin, 1):
            if line.startswith("#") or not line.strip():
                fout.write(line)
                continue
            p = line.split()
            try:
                t, fid = int(p[0]), int(p[1])
            except (IndexError, ValueError):
                sys.exit(f"{a.tracks}:{n}: bad row")
            if a.mode.startswith("drop"):
                if (fid, t) in bad_obs if a.mode == "drop-obs" else fid in bad_tracks:
                    replaced += 1
                else:
                    fout.write(line)
                    kept += 1
                continue
            if a.mode in ALONG_MODES + ("jitter", "offset"):
                if a.mode == "jitter":
                    d = (rng.gauss(0, a.sigma), rng.gauss(0, a.sigma))
                elif a.mode == "offset":
                    d = shifts.setdefault(fid, random_shift(rng, a.shift))
                elif (fid, t) in along:
                    d = along[(fid, t)]
                else:  # no truth or no motion: kept as tracked
                    fout.write(line)
                    kept += 1
                    continue
                u, v = float(p[2]) + d[0], float(p[3]) + d[1]
                if a.image_size and not (-0.5 <= u < a.image_size[0] - 0.5 and -0.5 <= v < a.image_size[1] - 0.5):
                    outside += 1
                    continue
                fout.write(f"{t} {fid} {u:.6f} {v:.6f}\n")
                replaced += 1
                continue
            g = truth.get((fid, t))
            if g is None or (replace is not None and (fid, t) not in replace):
                fout.write(line)
                kept += 1
                continue
            if a.drop_selected:
                replaced += 1
                continue
            if a.mode == "debias":
                acc = err_sum[fid]
                fout.write(f"{t} {fid} {float(p[2]) - acc[0] / acc[2]:.6f} {float(p[3]) - acc[1] / acc[2]:.6f}\n")
                replaced += 1
                continue
            if a.mode == "exact" or a.mode.startswith("exact-"):
                d = (0.0, 0.0)
            elif a.mode == "iid":
                d = (rng.gauss(0, a.sigma), rng.gauss(0, a.sigma))
            elif a.mode == "process":
                d = process.sample(fid, t, rng, offsets)
            else:
                d = offsets[fid]
            u, v = g[0] + d[0], g[1] + d[1]
            if a.image_size and not (-0.5 <= u < a.image_size[0] - 0.5 and -0.5 <= v < a.image_size[1] - 0.5):
                outside += 1  # the truth of a track at the image edge
                continue
            fout.write(f"{t} {fid} {u:.6f} {v:.6f}\n")
            replaced += 1
    os.replace(tmp, a.out)
    dropped = a.mode.startswith("drop") or a.drop_selected
    print(f"{a.out}: {replaced} observations {'dropped' if dropped else 'replaced'} ({a.mode}), {kept} kept as tracked, {outside} outside the image dropped")


class TrackProcess:
    """Per track and axis: offset (share b) + exponentially correlated (share c, time T) + white."""

    def __init__(self, sigma, b, c, T):
        self.sd_offset, self.sd_corr = sigma * math.sqrt(b), sigma * math.sqrt(c)
        self.sd_white, self.T = sigma * math.sqrt(1 - b - c), T
        self.corr = {}  # feature id -> (t_ns, (x_u, x_v)) of its latest observation

    def sample(self, fid, t, rng, offsets):
        o = offsets[fid]  # N(0, sigma^2) per axis, scaled to the offset's share
        last = self.corr.get(fid)
        if last is None:
            x = (rng.gauss(0, self.sd_corr), rng.gauss(0, self.sd_corr))
        else:
            phi = math.exp(-(t - last[0]) * 1e-9 / self.T)
            q = self.sd_corr * math.sqrt(max(0.0, 1 - phi * phi))
            x = (phi * last[1][0] + rng.gauss(0, q), phi * last[1][1] + rng.gauss(0, q))
        self.corr[fid] = (t, x)
        scale = self.sd_offset / self.sigma if self.sigma > 0 else 0.0
        return tuple(scale * o[k] + x[k] + rng.gauss(0, self.sd_white) for k in range(2))

    @property
    def sigma(self):
        return math.sqrt(self.sd_offset ** 2 + self.sd_corr ** 2 + self.sd_white ** 2)


def parse_process(a):
    """--process B,C,T as a TrackProcess (mode process only); exits naming a bad value."""
    if (a.mode == "process") != (a.process is not None):
        sys.exit("--process B,C,T goes with --mode process (and only with it)")
    if a.process is None:
        return None
    try:
        b, c, T = (float(x) for x in a.process.split(","))
    except ValueError:
        sys.exit(f"--process {a.process}: expected three numbers B,C,T")
    if not (b >= 0 and c >= 0 and b + c <= 1 and T > 0):
        sys.exit(f"--process {a.process}: B and C must be non-negative with B + C at most 1, T positive")
    return TrackProcess(a.sigma, b, c, T)


def select_replaced(a, truth, ages, bad_obs):
    """The (feature_id, t_ns) keys the partial modes replace by the truth; None: all of them."""
    if a.mode == "exact-gross":
        return bad_obs
    if a.mode == "exact-young":
        return {k for k, age in ages.items() if age < a.age}
    if a.mode == "exact-unchecked":
        frames = read_frame_times(a.frames)
        first = {fid: s0 for fid, (s0, _s1) in spans(read_tracks(a.tracks)[1]).items()}
        out = set()
        for fid, t in truth:
            i = bisect.bisect_right(frames, first[fid])
            if i == len(frames) or t < frames[i]:
                out.add((fid, t))
        return out
    if a.mode == "exact-doomed":
        doomed = collections.defaultdict(list)  # id -> [(first, last)] of the dropped segments
        with open(a.lifecycle) as f:
            for n, r in enumerate(csv.DictReader(f), 2):
                try:
                    if r["end"] in ("frame_mismatch", "smoothness", "epipolar"):
                        doomed[int(r["feature_id"])].append((int(r["first_t_ns"]), int(r["last_t_ns"])))
                except (KeyError, ValueError):
                    sys.exit(f"{a.lifecycle}:{n}: bad row (feature_id, first_t_ns, last_t_ns, end)")
        return {(fid, t) for fid, t in truth if any(s0 <= t <= s1 for s0, s1 in doomed.get(fid, ()))}
    return None


SELECT_KEYS = ("t", "age", "life", "radius", "depth", "step", "stepmax")


def parse_select(a):
    """--select 'KEY<VALUE,KEY>=VALUE' as [(key, op, value)]; exits naming a bad condition."""
    if not a.select:
        return []
    if a.mode != "exact" and not a.mode.startswith("exact-"):
        sys.exit(f"--select: only for exact, exact-along and the exact-* replacing modes (got {a.mode})")
    out = []
    for c in a.select.split(","):
        m = re.fullmatch(r"\s*([a-z]+)\s*(<|>=)\s*([-+0-9.eE]+)\s*", c)
        if not m or m.group(1) not in SELECT_KEYS:
            sys.exit(f"--select: bad condition '{c}' (KEY<VALUE or KEY>=VALUE, KEY one of {', '.join(SELECT_KEYS)})")
        try:
            v = float(m.group(3))
        except ValueError:
            sys.exit(f"--select: bad value in '{c}'")
        if not math.isfinite(v):
            sys.exit(f"--select: non-finite value in '{c}'")
        if m.group(1) == "radius" and not a.principal_point:
            sys.exit("--select radius needs --principal-point CX CY")
        out.append((m.group(1), m.group(2), v))
    return out


def selected(conditions, truth, ages, depths, pp, steps):
    """The (feature_id, t_ns) keys whose observation meets every condition."""
    life, stepmax = collections.defaultdict(float), collections.defaultdict(float)
    for (fid, _t), age in ages.items():
        life[fid] = max(life[fid], age)
    for (fid, _t), st in steps.items():
        stepmax[fid] = max(stepmax[fid], st)
    out = set()
    for key, g in truth.items():
        vals = {"t": key[1] * 1e-9, "age": ages[key], "life": life[key[0]], "depth": depths[key],
                "step": steps.get(key, math.nan), "stepmax": stepmax[key[0]]}
        if pp:
            vals["radius"] = math.hypot(g[0] - pp[0], g[1] - pp[1])
        if all(vals[k] < v if op == "<" else vals[k] >= v for k, op, v in conditions):
            out.add(key)
    return out


def central_differences(truth):
    """{feature_id: [(t_ns, truth pixel, span ns, du, dv)]} in time order: the truth's change
    over the observations two before and two after each one (fewer at a track's ends; span 0
    for a lone observation)."""
    by_track = collections.defaultdict(list)
    for (fid, t), g in truth.items():
        by_track[fid].append((t, g))
    out = {}
    for fid, obs in by_track.items():
        obs.sort()
        rows = []
        for i, (t, g) in enumerate(obs):
            ta, ga = obs[max(0, i - 2)]
            tb, gb = obs[min(len(obs) - 1, i + 2)]
            rows.append((t, g, tb - ta, gb[0] - ga[0], gb[1] - ga[1]))
        out[fid] = rows
    return out


def shifted_truth(truth, dt):
    """Each truth pixel moved to t + dt along the truth's velocity (central_differences; a lone
    observation stays)."""
    out = {}
    for fid, rows in central_differences(truth).items():
        for t, g, span, du, dv in rows:
            if span <= 0:
                out[(fid, t)] = g
                continue
            k = dt / (span * 1e-9)
            out[(fid, t)] = (g[0] + k * du, g[1] + k * dv)
    return out


def random_shift(rng, length):
    """A vector of the given length in a uniformly random direction."""
    ang = rng.uniform(0, 2 * math.pi)
    return (length * math.cos(ang), length * math.sin(ang))


def along_corrections(mode, truth, errors_path, lead):
    """{(feature_id, t_ns): (du, dv)} added to the tracked pixel: minus the along-motion error
    (exact-along), minus the track's mean along-motion error (debias-along) or its least-squares
    line in time (detrend-along), or plus lead px
    (lead-along), each along the observation's unit motion direction (the truth's central difference, two observations either
    side, fewer at the ends: central_differences)."""
    errs = {}
    with open(errors_path) as f:
        for r in csv.DictReader(f):
            errs[(int(r["feature_id"]), int(r["t_ns"]))] = (float(r["u"]) - float(r["u_gt"]),
                                                             float(r["v"]) - float(r["v_gt"]))
    out = {}
    for fid, rows in central_differences(truth).items():
        dirs = []
        for t, _g, span, du, dv in rows:
            n = math.hypot(du, dv)
            if span <= 0 or n <= 0:
                continue
            e = errs[(fid, t)]
            dirs.append((t, du / n, dv / n, e[0] * du / n + e[1] * dv / n))
        if not dirs:
            continue
        mean = sum(x[3] for x in dirs) / len(dirs)
        tm = sum(x[0] for x in dirs) / len(dirs)
        stt = sum((x[0] - tm) ** 2 for x in dirs)
        slope = sum((x[0] - tm) * (x[3] - mean) for x in dirs) / stt if stt > 0 else 0.0
        for t, ux, uy, al in dirs:
            k = {"exact-along": al, "debias-along": mean,
                 "detrend-along": mean + slope * (t - tm)}.get(mode, -lead)
            out[(fid, t)] = (-k * ux, -k * uy)
    return out


def read_frame_times(path):
    """Sorted frame times in ns of an images.txt (t in s, image path)."""
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                continue
            try:
                t = float(line.split()[0])
            except (IndexError, ValueError):
                sys.exit(f"{path}:{n}: bad row (t_s image_path)")
            if not math.isfinite(t):
                sys.exit(f"{path}:{n}: non-finite frame time {t}")
            out.append(int(round(t * 1e9)))
    if out != sorted(out):
        sys.exit(f"{path}: frame times not sorted")
    return out


def read_tracks(path):
    """(header lines, rows (t_ns, feature_id, line) in file order)."""
    header, rows = [], []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                header.append(line)
                continue
            p = line.split()
            try:
                rows.append((int(p[0]), int(p[1]), p[2], p[3]))
            except (IndexError, ValueError):
                sys.exit(f"{path}:{n}: bad row (t_ns feature_id u v)")
    return header, rows


def spans(rows):
    """Each feature's (first, last) observation time in ns."""
    s = {}
    for t, fid, _u, _v in rows:
        a, b = s.get(fid, (t, t))
        s[fid] = (min(a, t), max(b, t))
    return s


def median_concurrency(rows):
    """Median over 0.1 s bins of the tracks alive (first <= bin centre <= last)."""
    s = list(spans(rows).values())
    if not s:
        return 0
    t0, t1 = min(a for a, _ in s), max(b for _, b in s)
    counts = []
    c = t0 + 50_000_000
    while c < t1:
        counts.append(sum(1 for a, b in s if a <= c <= b))
        c += 100_000_000
    counts.sort()
    return counts[len(counts) // 2] if counts else 0


def reshape(a):
    if (a.life is None) == (a.life_like is None):
        sys.exit("--mode reshape needs exactly one of --life S and --life-like FILE")
    if a.life is not None and not a.life > 0:
        sys.exit(f"--life {a.life}: must be > 0 s")
    if not a.max_gap > 0:
        sys.exit(f"--max-gap {a.max_gap}: must be > 0 s")
    if a.max_concurrent < 0:
        sys.exit(f"--max-concurrent {a.max_concurrent}: must be >= 0")
    header, rows = read_tracks(a.tracks)
    lives = None
    if a.life_like:
        lives = sorted((b - t) / 1e9 for t, b in spans(read_tracks(a.life_like)[1]).values())
        lives = [x for x in lives if x > 0]
        if not lives:
            sys.exit(f"{a.life_like}: no track with two observations to draw a life from")
    cap = a.max_concurrent
    if a.cap_like:
        cap = median_concurrency(read_tracks(a.cap_like)[1])
    rng = random.Random(a.seed)
    by_track = collections.defaultdict(list)
    for r in rows:
        by_track[r[1]].append(r)
    pieces = []  # (first t, last t, rows)
    for fid in sorted(by_track):
        obs = sorted(by_track[fid])
        cur, end = [], 0
        for r in obs:
            if cur and (r[0] > end or r[0] - cur[-1][0] > a.max_gap * 1e9):
                pieces.append(cur)
                cur = []
            if not cur:
                end = r[0] + int(1e9 * (a.life if lives is None else rng.choice(lives)))
            cur.append(r)
        if cur:
            pieces.append(cur)
    pieces.sort(key=lambda p: (p[0][0], p[0][1]))
    alive, kept, dropped, out = [], 0, 0, []
    for p in pieces:
        alive = [e for e in alive if e >= p[0][0]]
        if cap > 0 and len(alive) >= cap:
            dropped += 1
            continue
        alive.append(p[-1][0])
        kept += 1
        out.extend((t, kept, u, v) for t, _fid, u, v in p)
    out.sort(key=lambda r: (r[0], r[1]))
    tmp = a.out + ".partial"
    with open(tmp, "w") as f:
        f.writelines(header)
        f.writelines(f"{t} {fid} {u} {v}\n" for t, fid, u, v in out)
    os.replace(tmp, a.out)
    print(f"{a.out}: {len(pieces)} pieces of {len(by_track)} tracks, {kept} kept, {dropped} dropped by the cap "
          f"of {cap or 'none'}, {len(out)} observations")


if __name__ == "__main__":
    main()
