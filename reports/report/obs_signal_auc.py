#!/usr/bin/python3
"""How well the tracker's per-update diagnostics tell the observations that carry boxes'
over-confidence from the others (reports/frontend/track_set.md, section 17).

For each pair of folders DIAG:ERR (DIAG/obs_diag.csv from `gpeio track --obs-diagnostics`, ERR/
track_errors.csv from `gpeio eval-tracks --details --patch-depths 12` on the same tracks.txt),
the rows are joined on (feature_id, t_ns) and two labels are set per observation:
  edge   its track straddles an occlusion edge: the track's largest patch_depth_step over its
         observations (stepmax) >= --step (0.3);
  own step  its own patch_depth_step >= --step (the patch straddles an edge now);
  drift  |along-motion error| > --along px (1): the error projected on the truth's unit motion
         direction (its central difference over the observations two before and two after,
         fewer at a track's ends; as track_oracle.py's along_corrections).
Each signal's AUC is the probability that a positive's value exceeds a negative's (ties 1/2);
the table prints max(AUC, 1 - AUC) with the direction that separates ('+': larger on the
positives, '-': smaller). Signals: the obs_diag.csv columns (the angles and the flow angle's
change as absolute values) and causal track aggregates, each over the track's updates so far
among the written observations (mean_ / max_ / min_: running mean / maximum / minimum). Rows are pooled
over the pairs given (one scene's seeds). --old S also prints the AUCs among observations at
least S old only (a signal that only finds young observations loses there). The last row
combines every signal: a logistic regression fitted on all datasets but one, scored (AUC, not
folded) on that one, averaged over the held-out datasets. A second table scores the tracks, one
sample each (the track aggregates at its last written observation, and n, its number of
observations), for the edge label: whether a weight decided with hindsight, per track, could
find them.

  /usr/bin/python3 reports/report/obs_signal_auc.py [--step 0.3] [--along 1] [--old 0.05] \\
      DIAG1:ERR1 [DIAG2:ERR2 ...]
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

ABS = ("flow_angle_change", "theta")
SKIP = ("t_ns", "feature_id", "flow_angle")
# Causal track aggregates: (name, column, kind).
AGGREGATES = (("mean_step_px", "step_px", "mean"), ("mean_abs_flow_angle_change", "flow_angle_change", "mean"),
              ("max_check_quadrant_shift", "check_quadrant_shift", "max"),
              ("max_check_deformation", "check_deformation", "max"),
              ("mean_evaluations", "evaluations", "mean"), ("mean_batch_events", "batch_events", "mean"),
              ("min_quality", "quality", "min"), ("max_abs_theta", "theta", "max"))


def fail(msg):
    sys.exit(f"obs_signal_auc.py: {msg}")


def read_csv(path, need):
    if not os.path.isfile(path):
        fail(f"{path}: missing")
    with open(path) as f:
        r = csv.DictReader(f)
        miss = [c for c in need if c not in (r.fieldnames or [])]
        if miss:
            fail(f"{path}: no column {', '.join(miss)}")
        rows = list(r)
    if not rows:
        fail(f"{path}: no rows")
    return rows


def auc(x, y):
    """P(x of a positive > x of a negative), ties 1/2 (Mann-Whitney U / (n1 n0)); NaN if a class
    is empty."""
    x = np.asarray(x, float)
    y = np.asarray(y, bool)
    n1, n0 = int(y.sum()), int((~y).sum())
    if n1 == 0 or n0 == 0:
        return float("nan")
    _, inv, counts = np.unique(x, return_inverse=True, return_counts=True)
    ranks = (np.cumsum(counts) - (counts - 1) / 2)[inv]  # average rank of each run of ties
    return (ranks[y].sum() - n1 * (n1 + 1) / 2) / (n1 * n0)


def load_pair(diag_dir, err_dir, step, along_px):
    """(signals {name: array}, edge labels, drift labels, ages) of one dataset."""
    diag = read_csv(os.path.join(diag_dir, "obs_diag.csv"), ("t_ns", "feature_id", "quality", "age_s"))
    errs = read_csv(os.path.join(err_dir, "track_errors.csv"),
                    ("feature_id", "t_ns", "u", "v", "u_gt", "v_gt", "patch_depth_step"))
    err = {}
    by_track = {}
    for r in errs:
        k = (int(r["feature_id"]), int(r["t_ns"]))
        err[k] = r
        by_track.setdefault(k[0], []).append(k[1])
    stepmax = {fid: max(float(err[(fid, t)]["patch_depth_step"]) for t in ts) for fid, ts in by_track.items()}
    along = {}
    for fid, ts in by_track.items():
        ts.sort()
        for i, t in enumerate(ts):
            a, b = err[(fid, ts[max(0, i - 2)])], err[(fid, ts[min(len(ts) - 1, i + 2)])]
            du, dv = float(b["u_gt"]) - float(a["u_gt"]), float(b["v_gt"]) - float(a["v_gt"])
            n = math.hypot(du, dv)
            if n <= 0:
                continue
            r = err[(fid, t)]
            eu, ev = float(r["u"]) - float(r["u_gt"]), float(r["v"]) - float(r["v_gt"])
            along[(fid, t)] = (eu * du + ev * dv) / n
    cols = [c for c in diag[0].keys() if c not in SKIP]
    sig = {c: [] for c in cols}
    sig.update({a[0]: [] for a in AGGREGATES})
    edge, edge_obs, drift, age = [], [], [], []
    run = {}
    for r in diag:  # file order: per feature increasing time
        k = (int(r["feature_id"]), int(r["t_ns"]))
        vals = {c: abs(float(r[c])) if c in ABS else float(r[c]) for c in cols}
        st = run.setdefault(k[0], {"n": 0, **{a[0]: 0.0 for a in AGGREGATES}})
        st["n"] += 1
        st["track_mean_quality"] = vals["track_mean_quality"]
        for name, col, kind in AGGREGATES:
            v = vals[col]
            if kind == "mean":
                st[name] += (v - st[name]) / st["n"]
            else:
                st[name] = v if st["n"] == 1 else (max if kind == "max" else min)(st[name], v)
        if k not in along:
            continue
        for c in cols:
            sig[c].append(vals[c])
        for a in AGGREGATES:
            sig[a[0]].append(st[a[0]])
        edge.append(stepmax[k[0]] >= step)
        edge_obs.append(float(err[k]["patch_depth_step"]) >= step)
        drift.append(abs(along[k]) > along_px)
        age.append(vals["age_s"])
    # One sample per track with truth: its aggregates at its last written observation.
    names = ("n", "track_mean_quality") + tuple(x[0] for x in AGGREGATES)
    tracks = {n: [run[f][n] for f in run if f in stepmax] for n in names}
    track_edge = [stepmax[f] >= step for f in run if f in stepmax]
    return sig, edge, edge_obs, drift, age, (tracks, track_edge)


def logistic_fit(X, y, iters=25, ridge=1e-3):
    """Weights w (last: the intercept) of a ridge-regularised logistic regression, Newton steps."""
    X1 = np.hstack([X, np.ones((len(X), 1))])
    w = np.zeros(X1.shape[1])
    for _ in range(iters):
        p = 1 / (1 + np.exp(-np.clip(X1 @ w, -30, 30)))
        g = X1.T @ (p - y) + ridge * len(X) * w
        H = (X1 * (p * (1 - p))[:, None]).T @ X1 + ridge * len(X) * np.eye(len(w))
        w -= np.linalg.solve(H, g)
    return w


def held_out_auc(groups, label):
    """Mean over the datasets of the AUC on it of a logistic regression on every signal
    (standardised on the others) fitted to the other datasets' rows: how well the signals
    together separate, without fitting the dataset they are scored on."""
    out = []
    for i in range(len(groups)):
        train = [g for j, g in enumerate(groups) if j != i]
        Xt = np.vstack([g[0] for g in train])
        yt = np.concatenate([g[label] for g in train]).astype(float)
        if yt.min() == yt.max() or groups[i][label].min() == groups[i][label].max():
            continue
        mu, sd = Xt.mean(0), Xt.std(0)
        sd[sd == 0] = 1
        w = logistic_fit((Xt - mu) / sd, yt)
        z = ((groups[i][0] - mu) / sd) @ w[:-1]
        out.append(auc(z, groups[i][label]))
    return float(np.mean(out)) if out else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pairs", nargs="+", help="DIAG:ERR folder pairs")
    ap.add_argument("--step", type=float, default=0.3)
    ap.add_argument("--along", type=float, default=1.0)
    ap.add_argument("--old", type=float, default=0.05)
    a = ap.parse_args()
    sig, edge, edge_obs, drift, age = {}, [], [], [], []
    groups = []  # per dataset: (signal matrix, edge, own step, drift)
    track_sig, track_edge = {}, []
    for p in a.pairs:
        if ":" not in p:
            fail(f"{p}: expected DIAG:ERR")
        d, e = p.split(":", 1)
        s, ed, eo, dr, ag, (tr, te) = load_pair(d, e, a.step, a.along)
        for k, v in tr.items():
            track_sig.setdefault(k, []).extend(v)
        track_edge += te
        for k, v in s.items():
            sig.setdefault(k, []).extend(v)
        groups.append((np.array(list(s.values())).T, np.array(ed), np.array(eo), np.array(dr)))
        edge += ed
        edge_obs += eo
        drift += dr
        age += ag
    edge, edge_obs, drift, old = np.array(edge), np.array(edge_obs), np.array(drift), np.array(age) >= a.old
    print(f"rows {len(edge)}; edge (stepmax >= {a.step}) {edge.mean():.3f}; drift (|along| > {a.along} px) "
          f"{drift.mean():.3f} ({int(drift.sum())} rows); own step >= {a.step} {edge_obs.mean():.3f}; "
          f"old (age >= {a.old} s) {old.mean():.3f}")
    print("| signal | edge | own step | drift | edge, old | drift, old |")
    print("|---|---:|---:|---:|---:|---:|")

    def cell(x, y):
        v = auc(x, y)
        if math.isnan(v):
            return "-"
        return f"{max(v, 1 - v):.3f} {'+' if v >= 0.5 else '-'}"
    for k, v in sig.items():
        x = np.array(v)
        print(f"| {k} | {cell(x, edge)} | {cell(x, edge_obs)} | {cell(x, drift)} | {cell(x[old], edge[old])} | {cell(x[old], drift[old])} |")
    if len(groups) > 1:
        c = [held_out_auc(groups, k) for k in (1, 2, 3)]
        print(f"| all signals, logistic regression fitted on the other datasets | {c[0]:.3f} | {c[1]:.3f} | {c[2]:.3f} | | |")
    te = np.array(track_edge)
    print(f"\ntracks {len(te)}; edge {te.mean():.3f}; one sample per track, its aggregates at its last observation "
          "(n: its written observations)")
    print("| track signal | edge |")
    print("|---|---:|")
    for k, v in track_sig.items():
        print(f"| {k} | {cell(np.array(v), te)} |")


if __name__ == "__main__":
    main()
