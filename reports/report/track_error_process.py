#!/usr/bin/python3
"""The event tracker's error process against the simulator's truth, per scene: what the
back-end's observation model has to describe.

Input: for each scene a simulated dataset DIR (gpeio simulate, for images.txt and the camera)
and the per-observation errors of its tracks, EVAL/track_errors.csv (gpeio eval-tracks
--details: feature_id, t_ns, age_s, u, v, u_gt, v_gt; the truth is the projection of the
surface point the track follows). The error of an observation is e = (u, v) - (u_gt, v_gt).

Measured, per scene:
- bias: the mean of e (per axis), and the share of the error variance that is a per-track
  constant (the variance of the tracks' mean errors over the total variance);
- the autocorrelation of e within a track against the time lag: for each observation the
  observation of the same track nearest to t + lag (within 20 % of the lag), pooled over both
  axes, rho(lag) = sum(e_i . e_j) / sqrt(sum |e_i|^2 sum |e_j|^2), the mean error of each track
  NOT removed (a per-track bias shows as correlation at every lag);
- the drift over a track's life (RMS error against age) and the error against the time since
  the last frame (the frame verification corrects a track's position at every frame);
- outliers (|e| above --outlier-px): their fraction and where they are (within --border-px of
  the image border; on tracks whose error stays above the threshold for their last quarter,
  i.e. slid tracks; or isolated);
- the time lag of the observations: the least-squares lag in e = -lag v, v the true image
  velocity (a track stamped later than the events that placed it), overall and per bin of the
  true image speed with the mean error along the flow (which tells a late stamp from a
  position bias along the flow);
- the rate of observations per track per second the tracker emits, the rate the back-end keeps
  (its sub-sampling: at most max_obs_per_interval per track and knot interval, at least
  knot_dt / max_obs_per_interval apart; defaults 3 and 50 ms), and how many of those are
  independent: n_eff = n / (1 + 2 sum_k rho(k dt)) for observations dt apart.
- the fit of the back-end's model rho(dt) = c exp(-dt / T) to the autocorrelation over 5 ms -
  0.5 s (least squares over the measured lags, c in [0, 1], T in [5 ms, 5 s]);
- the frame checks' share: over the observations the back-end keeps, the correlation of two
  observations of one track in the same frame interval (between two frame times) against
  two in adjacent intervals, each also at one lag band (10-35 ms) so that the lag does not
  explain the difference; and over consecutive tracker observations, the RMS change of the
  error per axis across a frame time against within an interval;
- the error common to the tracks seen at one time: per 10 ms bin (one observation per track,
  at least 8 tracks) the mean error over the tracks (a shift) and the mean of its component
  away from the principal point (an expansion, which a depth error would look like), as RMS
  px and as the ratio of the mean's square to the variance it would have with independent
  tracks (1: independent; the back-end treats tracks as independent).
Not measured here: the correlation against the number of events between observations (the
track file does not carry event counts).

  /usr/bin/python3 reports/report/track_error_process.py --scene shapes S/sim_shapes S/trk_shapes \\
      --scene poster ... --out reports/frontend/track_error_process.md [--plots DIR] [--force]

The report records the commit of the repository the script runs from and every setting.
"""
import argparse
import bisect
import collections
import csv
import math
import os
import subprocess
import sys

LAGS_S = [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
AGE_BINS_S = [0.0, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 1e9]
SINCE_FRAME_BINS_S = [0.0, 0.005, 0.01, 0.02, 0.03, 0.04, 0.05, 1e9]
SPEED_BINS_PX_S = [0.0, 50.0, 100.0, 200.0, 400.0, 1e9]


def git_describe():
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], cwd=here,
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def read_camera(dataset):
    """(width, height, cx, cy): the `resolution: [w, h]` and `intrinsics: [fu, fv, cu, cv]` of
    the dataset's camera.yaml (Kalibr)."""
    path = os.path.join(dataset, "camera.yaml")
    found = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            key, _, val = line.partition(":")
            key = key.strip()
            if key in ("resolution", "intrinsics") and key not in found:
                try:
                    found[key] = [float(x) for x in val.strip().strip("[]").split(",")]
                except ValueError:
                    sys.exit(f"{path}:{n}: bad {key} '{val.strip()}'")
    if len(found.get("resolution", [])) != 2 or len(found.get("intrinsics", [])) != 4:
        sys.exit(f"{path}: resolution [w, h] and intrinsics [fu, fv, cu, cv] expected")
    w, h = (int(x) for x in found["resolution"])
    return w, h, found["intrinsics"][2], found["intrinsics"][3]


def read_frame_times(dataset):
    path = os.path.join(dataset, "images.txt")
    out = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if not line.strip() or line.startswith("#"):
                continue
            try:
                out.append(round(float(line.split()[0]) * 1e9))
            except ValueError:
                sys.exit(f"{path}:{n}: bad timestamp")
    return sorted(out)


def read_errors(path):
    tracks = collections.defaultdict(list)  # id -> [(t_ns, age_s, u, v, eu, ev)]
    with open(path) as f:
        r = csv.DictReader(f)
        need = {"feature_id", "t_ns", "age_s", "u", "v", "u_gt", "v_gt"}
        if not need <= set(r.fieldnames or []):
            sys.exit(f"{path}: columns {sorted(need)} expected, found {r.fieldnames}")
        for n, row in enumerate(r, 2):
            try:
                u, v = float(row["u"]), float(row["v"])
                e = (u - float(row["u_gt"]), v - float(row["v_gt"]))
                tracks[int(row["feature_id"])].append(
                    (int(row["t_ns"]), float(row["age_s"]), u, v, e[0], e[1]))
            except ValueError:
                sys.exit(f"{path}:{n}: bad row")
    for obs in tracks.values():
        obs.sort()
    return tracks


def backend_kept(obs, knot_dt_ns, per_interval):
    """The observations the back-end keeps (estimator_window.cpp's sub-sampling)."""
    min_gap = knot_dt_ns // per_interval
    kept, last_iv, in_iv, last_t = [], None, 0, None
    for o in obs:
        iv = o[0] // knot_dt_ns
        if iv != last_iv:
            last_iv, in_iv = iv, 0
        if in_iv >= per_interval or (in_iv > 0 and o[0] - last_t < min_gap):
            continue
        kept.append(o)
        in_iv += 1
        last_t = o[0]
    return kept


def autocorr(tracks, lag_s, outlier_px):
    """rho(lag) pooled over tracks and axes; outliers (either end) left out."""
    lag = lag_s * 1e9
    tol = 0.2 * lag
    sxy = sxx = syy = 0.0
    pairs = 0
    for obs in tracks.values():
        ts = [o[0] for o in obs]
        for i, o in enumerate(obs):
            if math.hypot(o[4], o[5]) > outlier_px:
                continue
            target = o[0] + lag
            k = bisect.bisect_left(ts, target)
            best = None
            for j in (k - 1, k):
                if i < j < len(obs) and abs(ts[j] - target) <= tol:
                    if best is None or abs(ts[j] - target) < abs(ts[best] - target):
                        best = j
            if best is None:
                continue
            q = obs[best]
            if math.hypot(q[4], q[5]) > outlier_px:
                continue
            sxy += o[4] * q[4] + o[5] * q[5]
            sxx += o[4] ** 2 + o[5] ** 2
            syy += q[4] ** 2 + q[5] ** 2
            pairs += 1
    return (sxy / math.sqrt(sxx * syy) if pairs and sxx > 0 and syy > 0 else float("nan")), pairs


def interp_rho(curve, lag_s):
    """rho at lag_s from the measured (lag, rho) points, linear in log-lag, 0 beyond the last."""
    pts = [(l, r) for l, r in curve if not math.isnan(r)]
    if not pts or lag_s >= pts[-1][0]:
        return 0.0 if pts and lag_s > pts[-1][0] else (pts[-1][1] if pts else 0.0)
    if lag_s <= pts[0][0]:
        return pts[0][1]
    for (l0, r0), (l1, r1) in zip(pts, pts[1:]):
        if l0 <= lag_s <= l1:
            a = (math.log(lag_s) - math.log(l0)) / (math.log(l1) - math.log(l0))
            return r0 + a * (r1 - r0)
    return 0.0


def fit_exp(curve, lo_s=0.005, hi_s=0.5):
    """(c, T, rms residual): least squares of c exp(-lag / T) over the measured lags in [lo, hi]."""
    pts = [(l, r) for l, r in curve if lo_s <= l <= hi_s and not math.isnan(r)]
    if not pts:
        return float("nan"), float("nan"), float("nan")
    best = None
    for i in range(200):
        T = 0.005 * 1000 ** (i / 199)  # 5 ms - 5 s, log-spaced
        g = [math.exp(-l / T) for l, _ in pts]
        c = min(1.0, max(0.0, sum(gi * r for gi, (_, r) in zip(g, pts)) / sum(gi * gi for gi in g)))
        res = sum((r - c * gi) ** 2 for gi, (_, r) in zip(g, pts))
        if best is None or res < best[2]:
            best = (c, T, res)
    return best[0], best[1], math.sqrt(best[2] / len(pts))


def pooled_rho(pairs):
    """Pooled over both axes, the mean NOT removed (as autocorr): (rho, pairs, mean lag s)."""
    sxy = sum(p[0][0] * p[1][0] + p[0][1] * p[1][1] for p in pairs)
    sxx = sum(p[0][0] ** 2 + p[0][1] ** 2 for p in pairs)
    syy = sum(p[1][0] ** 2 + p[1][1] ** 2 for p in pairs)
    lag = sum(p[2] for p in pairs) / len(pairs) if pairs else float("nan")
    rho = sxy / math.sqrt(sxx * syy) if pairs and sxx > 0 and syy > 0 else float("nan")
    return rho, len(pairs), lag


def frame_checks(tracks, frames, a):
    """Correlation of kept observations in the same / adjacent frame interval, overall and at
    a 10-35 ms lag, and the RMS error change per axis of consecutive observations across a
    frame time / within an interval, with their mean time apart."""
    knot_ns, lo_ns, hi_ns = round(a.knot_dt * 1e9), 10_000_000, 35_000_000
    same, adj, same_band, adj_band = [], [], [], []
    steps = {True: [0.0, 0, 0.0], False: [0.0, 0, 0.0]}  # across: [sum de^2, n, sum dt]
    interval = lambda t: bisect.bisect_right(frames, t) - 1
    inlier = lambda o: math.hypot(o[4], o[5]) <= a.outlier_px
    for obs in tracks.values():
        obs = [o for o in obs if inlier(o)]
        for p, q in zip(obs, obs[1:]):
            acc = steps[interval(p[0]) != interval(q[0])]
            acc[0] += (q[4] - p[4]) ** 2 + (q[5] - p[5]) ** 2
            acc[1] += 2
            acc[2] += (q[0] - p[0]) * 1e-9
        kept = [(interval(o[0]), o) for o in backend_kept(obs, knot_ns, a.per_interval)]
        for i, (ki, p) in enumerate(kept):
            for kj, q in kept[i + 1:]:
                if kj > ki + 1:
                    break
                pair = ((p[4], p[5]), (q[4], q[5]), (q[0] - p[0]) * 1e-9)
                (same if kj == ki else adj).append(pair)
                if lo_ns <= q[0] - p[0] <= hi_ns:
                    (same_band if kj == ki else adj_band).append(pair)
    step = {k: (math.sqrt(v[0] / v[1]) if v[1] else float("nan"), v[2] / max(1, v[1] // 2))
            for k, v in steps.items()}
    return dict(same=pooled_rho(same), adj=pooled_rho(adj), same_band=pooled_rho(same_band),
                adj_band=pooled_rho(adj_band), step_across=step[True], step_within=step[False])


def common_error(tracks, centre, a, bin_ns=10_000_000, min_tracks=8):
    """The error shared by the tracks seen at one time (see the module doc): (shift RMS px per
    axis, shift ratio, expansion RMS px, expansion ratio, bins, mean tracks per bin)."""
    bins = collections.defaultdict(dict)
    for tid, obs in tracks.items():
        for o in obs:
            if math.hypot(o[4], o[5]) <= a.outlier_px:
                bins[o[0] // bin_ns].setdefault(tid, o)
    sh2 = shr = ex2 = exr = 0.0
    nb = nt = 0
    for d in bins.values():
        n = len(d)
        if n < min_tracks:
            continue
        mu = (sum(o[4] for o in d.values()) / n, sum(o[5] for o in d.values()) / n)
        var = sum((o[4] - mu[0]) ** 2 + (o[5] - mu[1]) ** 2 for o in d.values()) / (2 * (n - 1))
        rad = []
        for o in d.values():
            r = math.hypot(o[2] - centre[0], o[3] - centre[1])
            if r > 20:  # the direction away from the centre is undefined near it
                rad.append((o[4] * (o[2] - centre[0]) + o[5] * (o[3] - centre[1])) / r)
        if len(rad) < 2 or var <= 0:
            continue
        mr = sum(rad) / len(rad)
        varr = sum((x - mr) ** 2 for x in rad) / (len(rad) - 1)
        sh2 += (mu[0] ** 2 + mu[1] ** 2) / 2
        shr += (mu[0] ** 2 + mu[1] ** 2) / 2 / (var / n)
        ex2 += mr * mr
        exr += mr * mr / (varr / len(rad)) if varr > 0 else 0.0
        nb += 1
        nt += n
    if nb == 0:
        return (float("nan"),) * 4 + (0, float("nan"))
    return math.sqrt(sh2 / nb), shr / nb, math.sqrt(ex2 / nb), exr / nb, nb, nt / nb


def binned_rms(values, bins):
    """values: [(x, err_norm)] -> [(lo, hi, n, rms)]."""
    out = []
    for lo, hi in zip(bins, bins[1:]):
        sel = [e for x, e in values if lo <= x < hi]
        out.append((lo, hi, len(sel), math.sqrt(sum(e * e for e in sel) / len(sel)) if sel else float("nan")))
    return out


def analyse(name, dataset, evaldir, a):
    w, h, cx, cy = read_camera(dataset)
    frames = read_frame_times(dataset)
    tracks = read_errors(os.path.join(evaldir, "track_errors.csv"))
    all_obs = [o for obs in tracks.values() for o in obs]
    n = len(all_obs)
    if n == 0:
        sys.exit(f"{evaldir}/track_errors.csv: no observations")
    inl = [o for o in all_obs if math.hypot(o[4], o[5]) <= a.outlier_px]
    mu = (sum(o[4] for o in inl) / len(inl), sum(o[5] for o in inl) / len(inl))
    var_tot = sum((o[4] - mu[0]) ** 2 + (o[5] - mu[1]) ** 2 for o in inl) / len(inl)
    # Per-track bias: variance of the tracks' mean errors (weighted by observations).
    num = 0.0
    for obs in tracks.values():
        sel = [o for o in obs if math.hypot(o[4], o[5]) <= a.outlier_px]
        if len(sel) < 2:
            continue
        m = (sum(o[4] for o in sel) / len(sel), sum(o[5] for o in sel) / len(sel))
        num += len(sel) * ((m[0] - mu[0]) ** 2 + (m[1] - mu[1]) ** 2)
    track_bias_share = num / len(inl) / var_tot if var_tot > 0 else float("nan")
    curve = []
    for lag in LAGS_S:
        rho, pairs = autocorr(tracks, lag, a.outlier_px)
        curve.append((lag, rho, pairs))
    rho_curve = [(l, r) for l, r, _ in curve]
    fit = fit_exp(rho_curve)
    checks = frame_checks(tracks, frames, a)
    common = common_error(tracks, (cx, cy), a)
    # Rates: per track, observations per second of its life (tracks living >= 0.1 s).
    rates, kept_rates, neff_rates = [], [], []
    kept_total = 0
    dt_kept = a.knot_dt / a.per_interval
    rho_k = [interp_rho(rho_curve, k * dt_kept) for k in range(0, 4000)]
    n_kept_all = n_eff_all = 0.0
    for obs in tracks.values():
        life = (obs[-1][0] - obs[0][0]) * 1e-9
        kept = backend_kept(obs, round(a.knot_dt * 1e9), a.per_interval)
        kept_total += len(kept)
        # Variance of the mean of m observations dt apart with correlation rho(k dt):
        # sigma^2 / m (1 + 2 sum_k (1 - k/m) rho_k), i.e. m / that factor independent ones.
        m = len(kept)
        if m == 0:
            continue
        factor = 1 + 2 * sum((1 - k / m) * rho_k[k] for k in range(1, min(m, len(rho_k))))
        n_eff = m / max(factor, 1.0)
        n_kept_all += m
        n_eff_all += n_eff
        if life >= 0.1:
            rates.append(len(obs) / life)
            kept_rates.append(m / life)
            neff_rates.append(n_eff / life)
    inflation = n_kept_all / n_eff_all if n_eff_all > 0 else float("nan")
    med = lambda v: sorted(v)[len(v) // 2] if v else float("nan")
    # Drift with age; error against the time since the last frame.
    age_vals = [(o[1], math.hypot(o[4], o[5])) for o in inl]
    since = []
    for o in inl:
        k = bisect.bisect_right(frames, o[0]) - 1
        if k >= 0:
            since.append(((o[0] - frames[k]) * 1e-9, math.hypot(o[4], o[5])))
    # Time lag: e = -lag * (true image velocity), least squares over inliers (the velocity from
    # the truth two observations either side, 2-50 ms apart).
    sev = svv = 0.0
    # Per true image speed bin: the same fit, and the mean error along the flow (-e . v/|v|,
    # positive = behind): a time lag gives a constant lag and an along-flow error growing with
    # speed; a position bias along the flow gives the reverse, a lag falling as 1/speed.
    speed_acc = [[0.0, 0.0, 0.0, 0] for _ in SPEED_BINS_PX_S[:-1]]
    for obs in tracks.values():
        for i in range(2, len(obs) - 2):
            dt = (obs[i + 2][0] - obs[i - 2][0]) * 1e-9
            if not (0.002 < dt <= 0.05) or math.hypot(obs[i][4], obs[i][5]) > a.outlier_px:
                continue
            gt = lambda o: (o[2] - o[4], o[3] - o[5])
            g0, g1 = gt(obs[i - 2]), gt(obs[i + 2])
            vu, vv = (g1[0] - g0[0]) / dt, (g1[1] - g0[1]) / dt
            sev += obs[i][4] * vu + obs[i][5] * vv
            svv += vu * vu + vv * vv
            speed = math.hypot(vu, vv)
            k = bisect.bisect_right(SPEED_BINS_PX_S, speed) - 1
            if speed > 0 and 0 <= k < len(speed_acc):
                ev = obs[i][4] * vu + obs[i][5] * vv
                acc = speed_acc[k]
                acc[0] += ev
                acc[1] += vu * vu + vv * vv
                acc[2] += -ev / speed
                acc[3] += 1
    lag_ms = -sev / svv * 1e3 if svv > 0 else float("nan")
    lag_by_speed = [(-c[0] / c[1] * 1e3 if c[1] > 0 else float("nan"),
                     c[2] / c[3] if c[3] else float("nan"), c[3]) for c in speed_acc]
    # Outliers and where they are.
    out_obs = [(tid, o) for tid, obs in tracks.items() for o in obs if math.hypot(o[4], o[5]) > a.outlier_px]
    slid_tracks = set()
    for tid, obs in tracks.items():
        tail = obs[len(obs) * 3 // 4:]
        if len(tail) >= 4 and all(math.hypot(o[4], o[5]) > a.outlier_px for o in tail):
            slid_tracks.add(tid)
    near_border = lambda o: min(o[2], o[3], w - 1 - o[2], h - 1 - o[3]) < a.border_px
    n_border = sum(1 for _, o in out_obs if near_border(o))
    n_slid = sum(1 for tid, o in out_obs if tid in slid_tracks and not near_border(o))
    n_iso = len(out_obs) - n_border - n_slid
    return dict(name=name, tracks=len(tracks), obs=n, kept=kept_total, mu=mu,
                sigma_axis=math.sqrt(var_tot / 2), track_bias_share=track_bias_share,
                curve=curve, rate_med=med(rates), kept_rate_med=med(kept_rates),
                neff_rate_med=med(neff_rates), inflation=inflation,
                age=binned_rms(age_vals, AGE_BINS_S), since=binned_rms(since, SINCE_FRAME_BINS_S),
                out_frac=len(out_obs) / n, out_border=n_border, out_slid=n_slid, out_iso=n_iso,
                out_n=len(out_obs), slid_tracks=len(slid_tracks), size=(w, h), lag_ms=lag_ms,
                lag_by_speed=lag_by_speed, fit=fit, checks=checks, common=common,
                frame_dt=(frames[-1] - frames[0]) * 1e-9 / max(1, len(frames) - 1))


def fmt(x, d=2):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{d}f}"


def plots(results, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(outdir, exist_ok=True)
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.4))
    for r in results:
        ax[0].semilogx([c[0] for c in r["curve"]], [c[1] for c in r["curve"]], "o-", label=r["name"])
        xs = [0.5 * (lo + min(hi, 6.0)) for lo, hi, _, _ in r["age"]]
        ax[1].semilogx([max(x, 0.05) for x in xs], [b[3] for b in r["age"]], "o-", label=r["name"])
    ax[0].set_xlabel("lag [s]")
    ax[0].set_ylabel("autocorrelation of the error")
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].legend(fontsize=8)
    ax[1].set_xlabel("track age [s]")
    ax[1].set_ylabel("RMS error [px]")
    fig.tight_layout()
    path = os.path.join(outdir, "track_error_process.png")
    fig.savefig(path, dpi=80)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", nargs=3, action="append", metavar=("NAME", "DATASET", "EVAL"),
                    required=True, help="scene name, simulated dataset, eval-tracks --details output")
    ap.add_argument("--outlier-px", type=float, default=3.0, help="outlier threshold, px (3)")
    ap.add_argument("--border-px", type=float, default=10.0, help="'near the border', px (10)")
    ap.add_argument("--knot-dt", type=float, default=0.05, help="back-end knot interval, s (0.05)")
    ap.add_argument("--per-interval", type=int, default=3, help="back-end max_obs_per_interval (3)")
    ap.add_argument("--out", required=True, help="report (markdown)")
    ap.add_argument("--plots", help="folder for the headline figure (optional)")
    ap.add_argument("--command", default="", help="the commands that made the inputs, for the report")
    ap.add_argument("--force", action="store_true", help="replace an existing report")
    a = ap.parse_args()
    if os.path.exists(a.out) and not a.force:
        sys.exit(f"{a.out} exists (--force replaces it)")
    results = [analyse(name, ds, ev, a) for name, ds, ev in a.scene]
    L = []
    L.append("# The event tracker's error process, per scene\n")
    L.append(f"Made by `reports/report/track_error_process.py` at commit `{git_describe()}`; settings: "
             f"outlier threshold {a.outlier_px} px, border {a.border_px} px, back-end sub-sampling "
             f"{a.per_interval} per {a.knot_dt} s interval.\n")
    if a.command:
        L.append("Inputs made by:\n\n```\n" + a.command.strip() + "\n```\n")
    L.append("## Summary\n")
    L.append("| scene | tracks | obs | mean e (u, v) px | sigma per axis px | per-track bias share | time lag ms | outliers | tracker obs/track/s | kept by the back-end /track/s | independent /track/s |")
    L.append("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    for r in results:
        L.append(f"| {r['name']} | {r['tracks']} | {r['obs']} | {fmt(r['mu'][0], 3)}, {fmt(r['mu'][1], 3)} | "
                 f"{fmt(r['sigma_axis'], 3)} | {fmt(r['track_bias_share'])} | {fmt(r['lag_ms'])} | {100 * r['out_frac']:.2f} % | "
                 f"{fmt(r['rate_med'], 0)} | {fmt(r['kept_rate_med'], 1)} | {fmt(r['neff_rate_med'], 1)} |")
    L.append("\nThe time lag is the least-squares fit of e = -lag v over the inliers, v the true image velocity: "
             "a positive lag means a track reports where its point was that long before its time stamp.\n")
    L.append("Rates are medians over tracks that live at least 0.1 s. 'Independent' is the kept rate "
             "divided, per track, by 1 + 2 sum_k (1 - k/m) rho(k dt) for its m kept observations dt apart "
             "(the variance of a mean of correlated observations); the last column of the autocorrelation "
             "table is kept / independent over all tracks.\n")
    L.append("## Autocorrelation of the error within a track\n")
    L.append("| scene | " + " | ".join(f"{l * 1e3:g} ms" for l in LAGS_S) + " | kept / independent |")
    L.append("|---|" + "---:|" * (len(LAGS_S) + 1))
    for r in results:
        L.append(f"| {r['name']} | " + " | ".join(fmt(c[1]) for c in r["curve"]) + f" | {fmt(r['inflation'], 1)} |")
    L.append("\nPairs per lag: " + "; ".join(r["name"] + " " + ", ".join(str(c[2]) for c in r["curve"]) for r in results) + ".\n")
    L.append("\n## The back-end's model fitted: c exp(-dt / T)\n")
    L.append("Least squares over the lags 5 ms - 0.5 s of the table above.\n")
    L.append("| scene | sigma per axis px | c | T s | rms misfit |")
    L.append("|---|---:|---:|---:|---:|")
    for r in results:
        c, T, res = r["fit"]
        L.append(f"| {r['name']} | {fmt(r['sigma_axis'], 3)} | {fmt(c)} | {fmt(T, 3)} | {fmt(res, 3)} |")
    if len(results) > 1:
        # One model for every scene: the scenes' RMS sigma and the fit to their mean curve.
        mean_curve = [(lag, sum(r["curve"][k][1] for r in results) / len(results))
                      for k, lag in enumerate(LAGS_S)]
        c, T, res = fit_exp(mean_curve)
        sig = math.sqrt(sum(r["sigma_axis"] ** 2 for r in results) / len(results))
        L.append(f"| every scene (RMS sigma; fit to the mean curve) | {fmt(sig, 3)} | {fmt(c)} | {fmt(T, 3)} | {fmt(res, 3)} |")
    L.append("\n## Frame checks: same against adjacent frame interval\n")
    L.append("Over the observations the back-end keeps: the correlation of two observations of one "
             "track in the same frame interval and in adjacent ones (pairs, mean lag), all lags and "
             "at 10-35 ms only. Over consecutive tracker observations: the RMS change of the error "
             "per axis when a frame time lies between them and when none does (mean time apart).\n")
    L.append("| scene | same interval | adjacent | same, 10-35 ms | adjacent, 10-35 ms | step across a frame px | step within px |")
    L.append("|---|---:|---:|---:|---:|---:|---:|")
    for r in results:
        ch = r["checks"]
        cell = lambda x: f"{fmt(x[0])} ({x[1]}, {x[2] * 1e3:.0f} ms)" if x[1] else "-"
        stp = lambda x: f"{fmt(x[0], 3)} ({x[1] * 1e3:.1f} ms)"
        L.append(f"| {r['name']} | {cell(ch['same'])} | {cell(ch['adj'])} | {cell(ch['same_band'])} | "
                 f"{cell(ch['adj_band'])} | {stp(ch['step_across'])} | {stp(ch['step_within'])} |")
    L.append("\n## The error common to the tracks seen at one time\n")
    L.append("Per 10 ms bin (one observation per track, at least 8 tracks): the mean error over the "
             "tracks (shift, RMS per axis) and the mean of its component away from the principal "
             "point (expansion), each with the ratio of its square to the variance of a mean of "
             "independent tracks (1: independent).\n")
    L.append("| scene | bins | tracks per bin | shift px | shift ratio | expansion px | expansion ratio |")
    L.append("|---|---:|---:|---:|---:|---:|---:|")
    for r in results:
        sh, shr, ex, exr, nb, nt = r["common"]
        L.append(f"| {r['name']} | {nb} | {fmt(nt, 1)} | {fmt(sh, 3)} | {fmt(shr, 1)} | {fmt(ex, 3)} | {fmt(exr, 1)} |")
    L.append("\n## Drift: RMS error against track age\n")
    L.append("| scene | " + " | ".join(f"{lo:g}-{hi:g} s" if hi < 1e8 else f">{lo:g} s" for lo, hi in zip(AGE_BINS_S, AGE_BINS_S[1:])) + " |")
    L.append("|---|" + "---:|" * (len(AGE_BINS_S) - 1))
    for r in results:
        L.append(f"| {r['name']} | " + " | ".join(f"{fmt(b[3])} ({b[2]})" for b in r["age"]) + " |")
    L.append("\n## RMS error against the time since the last frame\n")
    L.append("| scene | frame spacing | " + " | ".join(f"{lo * 1e3:g}-{hi * 1e3:g} ms" if hi < 1e8 else f">{lo * 1e3:g} ms" for lo, hi in zip(SINCE_FRAME_BINS_S, SINCE_FRAME_BINS_S[1:])) + " |")
    L.append("|---|---:|" + "---:|" * (len(SINCE_FRAME_BINS_S) - 1))
    for r in results:
        L.append(f"| {r['name']} | {r['frame_dt'] * 1e3:.0f} ms | " + " | ".join(f"{fmt(b[3])}" for b in r["since"]) + " |")
    L.append("\n## Time lag against the true image speed\n")
    L.append("Per speed bin: the fitted lag in ms / the mean error along the flow in px (positive: "
             "behind the truth) / observations. A late time stamp gives the same lag in every bin; "
             "a position bias along the flow gives the same along-flow error and a lag falling as "
             "1/speed.\n")
    L.append("| scene | " + " | ".join(f"{lo:g}-{hi:g} px/s" if hi < 1e8 else f">{lo:g} px/s" for lo, hi in zip(SPEED_BINS_PX_S, SPEED_BINS_PX_S[1:])) + " |")
    L.append("|---|" + "---:|" * (len(SPEED_BINS_PX_S) - 1))
    for r in results:
        L.append(f"| {r['name']} | " + " | ".join(f"{fmt(b[0])} / {fmt(b[1], 3)} / {b[2]}" for b in r["lag_by_speed"]) + " |")
    L.append("\n## Outliers (|e| above the threshold) and where they are\n")
    L.append("| scene | outlier obs | near the border | on slid tracks (tracks) | isolated |")
    L.append("|---|---:|---:|---:|---:|")
    for r in results:
        L.append(f"| {r['name']} | {r['out_n']} ({100 * r['out_frac']:.2f} %) | {r['out_border']} | "
                 f"{r['out_slid']} ({r['slid_tracks']}) | {r['out_iso']} |")
    if a.plots:
        p = plots(results, a.plots)
        L.append(f"\n![autocorrelation and drift]({os.path.relpath(p, os.path.dirname(os.path.abspath(a.out)))})\n")
    tmp = a.out + ".partial"
    with open(tmp, "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(tmp, a.out)
    print("\n".join(L))


if __name__ == "__main__":
    main()
