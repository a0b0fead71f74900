#!/usr/bin/python3
"""Monte-Carlo consistency table of a study: for every (scene, method), the NEES of position
and orientation averaged over the study's seeds at each output step (gpeio eval with all runs'
estimates and covariances), its 95 % chi-square band for that many runs, the time average, and
the fraction of steps inside the band. The alignment (of the NEES and of the accuracy
columns alike) is yaw + position fitted on the first 5 s by default (an SE(3) fit would move
its own roll/pitch error into the orientation NEES); --align posyaw-first aligns the first
pose's yaw and position only, the estimator's own gauge, which its covariance is relative to
(a fit adds an error of its own that no covariance holds). The ground truth is the dataset's
groundtruth_full.txt where it exists (its velocities make `gpeio eval` interpolate by cubic
Hermite), else groundtruth.txt; --assoc linear reproduces the tables made before 2026-12-22,
which interpolated linearly / by SLERP.

  /usr/bin/python3 reports/report/mc_consistency.py --study DIR --gpeio build/tools/gpeio \\
      --out reports/results/consistency25/consistency.md

Only runs with status "ok" enter. All seeds of a scene share one ground-truth trajectory (the
seed drives the noise, not the motion); the script checks that and refuses otherwise. A study
with sweeps gets one row per (scene, method, swept values). --accuracy adds each group's mean
over its runs of the position error (mean, % of the path) and the rotation RMS (deg), with the
same alignment.
"""
import argparse
import collections
import filecmp
import json
import os
import subprocess
import sys
import tempfile


def study_label(study):
    """The study's file (relative to the repository when inside it) and hash, not the machine's
    folder, so a committed table names what anyone can rerun."""
    try:
        with open(os.path.join(study, "study.json")) as f:
            sj = json.load(f)
    except (OSError, json.JSONDecodeError):
        return f"folder `{os.path.basename(os.path.normpath(study))}`"
    sf = sj.get("study_file", "")
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    if os.path.isabs(sf):
        sf = os.path.relpath(sf, repo) if sf.startswith(repo + os.sep) else os.path.basename(sf)
    return f"`{sf}` (study hash {sj.get('study_hash')})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--study", required=True, help="gpeio montecarlo output folder")
    ap.add_argument("--gpeio", required=True, help="gpeio executable")
    ap.add_argument("--align", default="posyaw",
                    help="gpeio eval --align of both the NEES and the accuracy (default posyaw, "
                         "fitted on the first 5 s; posyaw-first: the first pose, the estimator's "
                         "gauge, the alignment its covariance is relative to)")
    ap.add_argument("--assoc", default="interp", choices=["interp", "linear", "nearest"],
                    help="gpeio eval --assoc (default interp: Hermite with groundtruth_full.txt)")
    ap.add_argument("--out", required=True, help="markdown file to write")
    ap.add_argument("--force", action="store_true", help="replace an existing --out")
    ap.add_argument("--accuracy", action="store_true",
                    help="add the runs' mean position error (%% of path) and rotation RMS")
    ap.add_argument("--seeds", metavar="FIRST-LAST",
                    help="only the runs whose seed lies in [FIRST, LAST], e.g. 1-8 (default: all)")
    a = ap.parse_args()
    seed_range = None
    if a.seeds:
        try:
            lo, hi = (int(x) for x in a.seeds.split("-"))
        except ValueError:
            sys.exit(f"--seeds {a.seeds!r}: expected FIRST-LAST, e.g. 1-8")
        if lo > hi:
            sys.exit(f"--seeds {a.seeds!r}: FIRST is above LAST")
        seed_range = (lo, hi)
    if os.path.exists(a.out) and not a.force:
        sys.exit(f"{a.out} exists (use --force to replace it)")
    rows_path = os.path.join(a.study, "results.jsonl")
    if not os.path.isfile(rows_path):
        sys.exit(f"{rows_path}: not found (is {a.study} a gpeio montecarlo folder?)")
    groups = collections.OrderedDict()
    skipped = collections.Counter()
    with open(rows_path) as f:
        for n, line in enumerate(f, 1):
            try:
                r = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"{rows_path}:{n}: not JSON ({e})")
            if seed_range and not seed_range[0] <= int(r["seed"]) <= seed_range[1]:
                continue
            params = r.get("params") or {}
            label = r["method"] + "".join(f" {k}={v}" for k, v in sorted(params.items()))
            key = (r["scene"], label)
            if r.get("status") != "ok":
                skipped[key] += 1
                continue
            groups.setdefault(key, []).append(r)

    out = ["| scene | method | runs | band (95 %) | ANEES position | steps in band | "
           "ANEES orientation | steps in band |" +
           (" mean position error | rotation RMS |" if a.accuracy else ""),
           "|---|---|---|---|---|---|---|---|" + ("---|---|" if a.accuracy else "")]
    summary = []
    with tempfile.TemporaryDirectory() as tmp:
        for (scene, method), runs in groups.items():
            runs.sort(key=lambda r: r["seed"])
            gts, poses, ests, covs = [], [], [], []
            for r in runs:
                d = os.path.join(a.study, r["run_dir"])
                full = os.path.join(d, "dataset", "groundtruth_full.txt")
                poses.append(os.path.join(d, "dataset", "groundtruth.txt"))
                # groundtruth_full.txt also holds the seed's own bias walk, so the check that
                # the seeds share one motion compares groundtruth.txt.
                gts.append(full if os.path.isfile(full) else poses[-1])
                ests.append(os.path.join(d, "run", "trajectory.txt"))
                covs.append(os.path.join(d, "run", "covariance.txt"))
            for g in poses[1:]:
                if not filecmp.cmp(poses[0], g, shallow=False):
                    sys.exit(f"{g}: differs from {poses[0]}: the seeds of {scene} do not share one "
                             "trajectory, a per-step Monte-Carlo NEES is undefined")
            js = os.path.join(tmp, f"{scene}_{method}.json")
            cmd = [a.gpeio, "eval", "--gt", gts[0], "--align", a.align, "--nees-align", "same",
                   "--assoc", a.assoc, "--no-relative", "--json", js]
            for e, c in zip(ests, covs):
                cmd += ["--est", e, "--cov", c]
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"gpeio eval failed for {scene}/{method}: {p.stderr.strip()}")
            with open(js) as f:
                m = json.load(f)["mc_nees"]
            acc = {}
            if a.accuracy:
                pct, rot = [], []
                for i, (e, c) in enumerate(zip(ests, covs)):
                    ji = os.path.join(tmp, f"{scene}_{method}_{i}.json")
                    p = subprocess.run([a.gpeio, "eval", "--gt", gts[i], "--align", a.align,
                                        "--assoc", a.assoc, "--no-relative", "--json", ji,
                                        "--est", e],
                                       capture_output=True, text=True)
                    if p.returncode != 0:
                        sys.exit(f"gpeio eval failed for {e}: {p.stderr.strip()}")
                    with open(ji) as f:
                        w = json.load(f)["windowed"]
                    pct.append(w["trans_mean_pct_of_length"])
                    rot.append(w["rot_deg"]["rmse"])
                acc = {"mean_trans_mean_pct": sum(pct) / len(pct),
                       "mean_rot_rmse_deg": sum(rot) / len(rot)}
            lo, hi = m["band3"]
            out.append(f"| {scene} | {method} | {m['runs']} | [{lo:.2f}, {hi:.2f}] | "
                       f"{m['mean_pos']:.2f} | {100 * m['frac_pos_in_band']:.0f} % | "
                       f"{m['mean_ori']:.2f} | {100 * m['frac_ori_in_band']:.0f} % |" +
                       (f" {acc['mean_trans_mean_pct']:.3f} % | {acc['mean_rot_rmse_deg']:.2f} deg |"
                        if acc else ""))
            summary.append({"scene": scene, "method": method, **m, **acc,
                            "not_ok_runs": skipped[(scene, method)]})
    text = ["# Monte-Carlo consistency", "",
            f"Study {study_label(a.study)}" + (f" (seeds {a.seeds})" if a.seeds else "") +
            f"; `gpeio eval --align {a.align} --assoc {a.assoc}` "
            f"({'the first pose' if a.align.endswith('-first') else 'first 5 s'}; "
            f"ground truth {os.path.basename(gts[0]) if groups else '-'}) over every seed's "
            "estimate and covariance; NEES averaged over the runs at each output step, then over "
            "time (ANEES). Expected value 3 for both (3 dof). A value above the band means the "
            "estimator is overconfident by that ratio.", ""] + out
    if any(skipped.values()):
        text += ["", "Runs left out (status not ok): " +
                 ", ".join(f"{s}/{m}: {k}" for (s, m), k in skipped.items() if k)]
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        f.write("\n".join(text) + "\n")
    with open(os.path.splitext(a.out)[0] + ".json", "w") as f:
        json.dump(summary, f, indent=1)
    print("\n".join(text))


if __name__ == "__main__":
    main()
