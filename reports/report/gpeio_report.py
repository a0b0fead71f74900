#!/usr/bin/python3
"""Draws the plots and writes report.md for `gpeio report` (run it with /usr/bin/python3).

Usage: gpeio_report.py MANIFEST.json
The manifest (written by tools/cmd_report.cpp, "gpeio report manifest v1") lists per-run error
CSVs (aligned estimate vs ground truth, errors in the ground-truth world frame, 1-sigma from the
covariance, NEES), the runs' timing.csv files and, for a study, the results.jsonl rows and the
Monte-Carlo NEES CSVs. Every path in the manifest is relative to the manifest's folder (the
report folder); everything is written there.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CHI2_NOTE = "95% chi-square band"
OUT = "."  # the report folder, which the manifest's paths are relative to (set by main)
COLORS = {"gt": "#222222", "est": "#1f77b4", "ct-imu": "#d62728", "gp-imu": "#1f77b4"}


def read_csv(path):
    """Columns of a CSV as float arrays (empty cells -> nan)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    head, body = rows[0], rows[1:]
    cols = {h: [] for h in head}
    for r in body:
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v) if v != "" else math.nan)
            except ValueError:
                cols[h].append(math.nan)
    return {h: np.asarray(v, dtype=float) for h, v in cols.items()}


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)
    return name


ALIGN_NAMES = {"se3": "SE(3)", "posyaw": "yaw + position", "sim3": "Sim(3)", "none": "no alignment",
               "se3-first": "SE(3) of the first pose", "posyaw-first": "yaw + position of the first pose"}


def align_label(sec):
    name = ALIGN_NAMES.get(sec.get("align", "se3"), sec.get("align", "se3"))
    if sec.get("align", "se3").endswith("first") or sec.get("align") == "none":
        return name
    return f"{name} on first {sec.get('align_window_s', 5):g} s"


def plot_run(sec, out):
    """Trajectory, error, NEES and timing plots of one run. Returns [(title, png)]."""
    tag = sec["tag"]
    d = read_csv(os.path.join(out, sec["errors_csv"]))
    method = sec.get("run", {}).get("method", "estimate")
    label = f"{method} (aligned, {align_label(sec)})"
    t = d["t_s"]
    pngs = []

    fig, ax = plt.subplots(figsize=(6, 5.5))
    ax.plot(d["gt_x"], d["gt_y"], color=COLORS["gt"], lw=1.5, label="ground truth")
    ax.plot(d["est_x"], d["est_y"], color=COLORS["est"], lw=1.0, ls="--", label=label)
    ax.plot(d["gt_x"][:1], d["gt_y"][:1], "go", label="start")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Trajectory vs ground truth, top view (x-y)")
    pngs.append(("Trajectory vs ground truth (top view)", save(fig, out, f"{tag}_traj_top.png")))

    fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for a, c in zip(axs, "xyz"):
        a.plot(t, d[f"gt_{c}"], color=COLORS["gt"], lw=1.5, label="ground truth")
        a.plot(t, d[f"est_{c}"], color=COLORS["est"], lw=1.0, ls="--", label=label)
        a.set_ylabel(f"{c} [m]")
        a.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[0].set_title("Position per axis: estimate vs ground truth")
    axs[-1].set_xlabel("time since first pose [s]")
    pngs.append(("Position per axis vs ground truth", save(fig, out, f"{tag}_traj_axes.png")))

    fig, axs = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for a, c in zip(axs[:3], "xyz"):
        e, s = d[f"err_{c}"], d[f"sig_{c}"]
        a.plot(t, e, color=COLORS["est"], lw=1.0, label=f"error {c} (gt - est)")
        if np.isfinite(s).any():
            a.fill_between(t, -3 * s, 3 * s, color="orange", alpha=0.3, label="$\\pm 3\\sigma$ (covariance)")
        a.axhline(0, color="k", lw=0.5)
        a.set_ylabel(f"e_{c} [m]")
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper left")
    e, s = d["err_yaw_deg"], d["sig_yaw_deg"]
    axs[3].plot(t, e, color="purple", lw=1.0, label="yaw error")
    if np.isfinite(s).any():
        axs[3].fill_between(t, -3 * s, 3 * s, color="orange", alpha=0.3, label="$\\pm 3\\sigma$ (covariance)")
    axs[3].axhline(0, color="k", lw=0.5)
    axs[3].set_ylabel("yaw err [deg]")
    axs[3].set_xlabel("time since first pose [s]")
    axs[3].grid(alpha=0.3)
    axs[3].legend(fontsize=7, loc="upper left")
    axs[0].set_title("Position (world axes) and yaw error with 3-sigma bounds")
    pngs.append(("Position and yaw error with 3-sigma bounds", save(fig, out, f"{tag}_errors.png")))

    if np.isfinite(d["nees_pos"]).any():
        lo, hi = sec["band3_1run"]
        fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for a, key, name in ((axs[0], "nees_pos", "position"), (axs[1], "nees_ori", "orientation")):
            a.semilogy(t, np.maximum(d[key], 1e-6), lw=0.9, label=f"NEES {name} (3 dof)")
            a.axhspan(lo, hi, color="green", alpha=0.2, label=f"{CHI2_NOTE} [{lo:.2f}, {hi:.2f}]")
            a.axhline(3, color="green", lw=1, ls="--", label="expected 3")
            a.set_ylabel("NEES")
            a.grid(alpha=0.3, which="both")
            a.legend(fontsize=7, loc="upper left")
        axs[0].set_title("NEES over time (one run) with the chi-square band")
        axs[1].set_xlabel("time since first pose [s]")
        pngs.append(("NEES over time", save(fig, out, f"{tag}_nees.png")))

    timing = os.path.join(out, sec["timing_csv"]) if sec.get("timing_csv") else None
    if timing and os.path.exists(timing):
        tm = read_csv(timing)
        if "t_s" in tm and len(tm["t_s"]):
            tt = tm["t_s"] - tm["t_s"][0]
            fig, axs = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
            for k in ("preint_s", "solve_s", "marg_s", "cov_s", "total_s"):
                if k in tm:
                    axs[0].plot(tt, tm[k] * 1e3, lw=0.9, label=k[:-2])
            axs[0].set_ylabel("time per step [ms]")
            axs[0].set_title("Per-step timing by module and factor counts over time")
            axs[0].grid(alpha=0.3)
            axs[0].legend(fontsize=7, ncol=5)
            for k in ("knots", "landmarks", "projection_factors", "motion_factors", "outliers"):
                if k in tm:
                    axs[1].plot(tt, tm[k], lw=0.9, label=k)
            axs[1].set_yscale("symlog", linthresh=10)
            axs[1].set_ylabel("count in window (symlog)")
            axs[1].set_xlabel("time since first step [s]")
            axs[1].grid(alpha=0.3)
            axs[1].legend(fontsize=7, ncol=3)
            pngs.append(("Per-step timing and factor counts", save(fig, out, f"{tag}_timing.png")))
    return pngs


def rel(path, base):
    """A manifest path (relative to the report folder) relative to base, the study (or run)
    folder (also relative to the report folder): committed reports must not name the machine."""
    if not isinstance(path, str) or base is None or path == "?":
        return path
    return os.path.relpath(os.path.join(OUT, path), os.path.join(OUT, base))


def run_summary(sec, base=None):
    e = sec["eval"]
    w = e["windowed"]
    lines = [
        "| metric | value |",
        "|---|---|",
        f"| method | {sec.get('run', {}).get('method', '?')} |",
        f"| dataset | `{rel(sec.get('run', {}).get('dataset', '?'), base)}` |",
        f"| matched poses | {e['association']['n_matched']} over {e['association']['duration_s']:.2f} s |",
        f"| path length | {e['path_length_m']:.3f} m |",
        f"| position RMSE ({align_label(sec)}) | {w['trans_m']['rmse']:.4f} m "
        f"({w['trans_rmse_pct_of_length']:.2f} % of path) |",
        f"| mean position error | {w['trans_m']['mean']:.4f} m ({w['trans_mean_pct_of_length']:.2f} %) |",
        f"| rotation RMSE | {w['rot_deg']['rmse']:.3f} deg |",
        f"| ATE (SE(3) on all poses) | {e['ate_all_se3']['trans_m']['rmse']:.4f} m |",
    ]
    if "nees" in e:
        n = e["nees"]
        lines.append(f"| ANEES position / orientation / pose ({align_label(sec)}) | "
                     f"{n['mean_pos']:.2f} / {n['mean_ori']:.2f} / "
                     f"{n['mean_pose']:.2f} (expected 3 / 3 / 6) |")
    r = sec.get("run", {})
    if "realtime_factor" in r:
        lines.append(f"| real-time factor | {r['realtime_factor']:.2f} |")
    if "failures" in r:
        lines.append(f"| detected failures | {r['failures']} |")
    return "\n".join(lines)


def num(v):
    try:
        x = float(v)
        return x if math.isfinite(x) else math.nan
    except (TypeError, ValueError):
        return math.nan


def study_plots(man, out):
    rows = [json.loads(l) for l in open(os.path.join(out, man["results_jsonl"])) if l.strip()]
    st = man["study"]
    md = []
    status = {}
    for r in rows:
        status[r["status"]] = status.get(r["status"], 0) + 1
    md.append(f"{len(rows)} of {st.get('n_runs_total', '?')} runs have results: " +
              ", ".join(f"{v} {k}" for k, v in sorted(status.items())) + ".\n")
    sweeps = st.get("sweeps", {})
    first = {k: v[0] for k, v in sweeps.items()}

    def baseline(r):
        p = r.get("params", {})
        if st.get("sweep_mode") == "one_at_a_time":
            k0 = next(iter(sweeps), None)
            return k0 is None or p.get(k0) == first[k0]
        return all(p.get(k) == v for k, v in first.items())

    scenes = st.get("scenes", sorted({r["scene"] for r in rows}))
    methods = st.get("methods", sorted({r["method"] for r in rows}))
    desc = ", ".join(f"{k} = {v}" for k, v in first.items()) if first else "all runs"
    md.append(f"### Accuracy table (Table-I style; {desc}; mean +- std over seeds of ok runs)\n")
    md.append("| scene | " + " | ".join(f"{m}: pos RMS [m] | {m}: % of path | {m}: ok/runs" for m in methods) + " |")
    md.append("|---|" + "---|---|---|" * len(methods))
    for s in scenes:
        cells = []
        for m in methods:
            sel = [r for r in rows if r["scene"] == s and r["method"] == m and baseline(r)]
            ok = [r for r in sel if r["status"] == "ok"]
            e = np.array([num(r["metrics"].get("trans_rmse_m")) for r in ok])
            p = np.array([num(r["metrics"].get("trans_rmse_pct")) for r in ok])
            if len(ok):
                cells += [f"{np.nanmean(e):.4f} +- {np.nanstd(e):.4f}", f"{np.nanmean(p):.2f}", f"{len(ok)}/{len(sel)}"]
            else:
                cells += ["-", "-", f"0/{len(sel)}"]
        md.append(f"| {s} | " + " | ".join(cells) + " |")
    md.append("")
    pngs = []
    for k, vals in sweeps.items():
        xs = [num(v) for v in vals]
        numeric = all(math.isfinite(x) for x in xs)
        fig, axs = plt.subplots(1, len(scenes), figsize=(5 * len(scenes), 4.2), squeeze=False)
        for a, s in zip(axs[0], scenes):
            for j, m in enumerate(methods):
                xpos, med, lo, hi = [], [], [], []
                for i, v in enumerate(vals):
                    sel = [r for r in rows if r["scene"] == s and r["method"] == m and
                           r.get("params", {}).get(k) == v and r["status"] == "ok"]
                    e = np.array([num(r["metrics"].get("trans_rmse_m")) for r in sel])
                    e = e[np.isfinite(e)]
                    x = xs[i] if numeric else i
                    if len(e):
                        a.scatter(np.full(len(e), x) * (1 + 0.02 * (j - 0.5) if numeric else 1) + (0 if numeric else 0.08 * (j - 0.5)),
                                  e, s=10, alpha=0.5, color=COLORS.get(m))
                        xpos.append(x)
                        med.append(np.median(e))
                        lo.append(e.min())
                        hi.append(e.max())
                if xpos:
                    med, lo, hi = np.array(med), np.array(lo), np.array(hi)
                    a.errorbar(xpos, med, yerr=[med - lo, hi - med], color=COLORS.get(m), capsize=3,
                               marker="o", label=f"{m}: median, min-max over seeds")
            a.set_title(f"{s}: position RMSE vs {k}")
            a.set_xlabel(k)
            if numeric and min(xs) > 0 and max(xs) / min(xs) > 20:
                a.set_xscale("log")
            if not numeric:
                a.set_xticks(range(len(vals)))
                a.set_xticklabels(vals)
            a.set_ylabel("position RMSE [m]")
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        name = "sweep_" + "".join(c if c.isalnum() else "_" for c in k) + ".png"
        pngs.append((f"Position error vs {k} (spread over seeds)", save(fig, out, name)))
    for i, mc in enumerate(man.get("mc_nees", [])):
        d = read_csv(os.path.join(out, mc["csv"]))
        scene, method, params = mc["group"].split("|", 2)
        lo, hi = mc["band3"]
        fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for a, key, name in ((axs[0], "pos", "position"), (axs[1], "ori", "orientation")):
            a.semilogy(d["t_s"], np.maximum(d[key], 1e-6), lw=0.9, label=f"mean NEES {name} over {mc['runs']} runs")
            a.axhspan(lo, hi, color="green", alpha=0.2, label=f"{CHI2_NOTE} [{lo:.2f}, {hi:.2f}]")
            a.axhline(3, color="green", ls="--", lw=1, label="expected 3")
            a.set_ylabel("NEES")
            a.grid(alpha=0.3, which="both")
            a.legend(fontsize=7, loc="upper left")
        al = ALIGN_NAMES.get(man.get("align", "se3"), man.get("align", "se3"))
        axs[0].set_title(f"Monte-Carlo NEES over time: {scene}, {method} ({al} alignment)")
        axs[1].set_xlabel("time since first pose [s]")
        pngs.append((f"Monte-Carlo NEES over time ({scene}, {method}, {mc['runs']} runs)",
                     save(fig, out, f"mcnees_{i}.png")))
    bad = [r for r in rows if r["status"] != "ok"]
    if bad:
        md.append("### Runs that did not finish ok\n")
        md.append("| id | status | step | reason |")
        md.append("|---|---|---|---|")
        for r in bad[:50]:
            md.append(f"| {r['id']} | {r['status']} | {r.get('failed_step', '')} | {r.get('reason', '').replace('|', '/')} |")
        md.append("")
    return md, pngs


def main():
    mpath = sys.argv[1]
    man = json.load(open(mpath))
    out = os.path.dirname(os.path.abspath(mpath))
    global OUT
    OUT = out
    base = man.get("source")  # the study or run folder: the report names paths relative to it
    md = []
    if man["mode"] == "study":
        st = man["study"]
        md.append(f"# Study report: {st.get('name')}\n")
        if st.get("description"):
            md.append(st["description"] + "\n")
        md.append(f"Source: a study folder, the base of the paths below (study hash {st.get('study_hash')}, shard {st.get('shard')}). "
                  f"Scenes {', '.join(st.get('scenes', []))}; methods {', '.join(st.get('methods', []))}; "
                  f"seeds {st.get('seeds')}; sweeps {json.dumps(st.get('sweeps', {}))} ({st.get('sweep_mode')}).\n")
        smd, pngs = study_plots(man, out)
        md += smd
        for title, png in pngs:
            md.append(f"### {title}\n\n![{title}]({png})\n")
    else:
        md.append("# Run report\n")
        md.append("Source: a run folder, the base of the paths below.\n")
    for sec in man.get("examples", []):
        md.append(f"## Run {sec['tag']}\n")
        md.append(f"Run folder `{rel(sec['run_dir'], base)}`.\n")
        md.append(run_summary(sec, base) + "\n")
        for title, png in plot_run(sec, out):
            md.append(f"### {title}\n\n![{title}]({png})\n")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
