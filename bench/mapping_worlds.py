#!/usr/bin/env python3
"""Door detection on random mapping worlds the mapper was not tuned on.

For each seed: `maps/make_worlds.py --random SEED` draws a world (corridor,
rooms, 4-6 doors hinged either way and swinging into the room or the
corridor, a person walking the corridor and one crossing it), `doornav
simulate` drives it there and back, `doornav map --truth` maps it. Prints one
row per world and per setting, and the worst door errors; then, per setting,
the occupied cells over all maps and how many of them the true maps hold
occupied too (the reports' occupied_cells and true_occupied_cells).

  bench/mapping_worlds.py --doornav build/app/doornav --seeds 1-20 [--noise]
                          [--noise-seed N] [--grid-offset M] [--rotate DEG] [--check]
                          [--json R] [--work DIR]

--noise-seed picks the pose noise's draws (doornav map --noise-seed; default 1).
--grid-offset shifts the mapping grid off the truth's cells (doornav map
--grid-offset; the spurious fraction is then not meaningful: cells straddle
the truth's).
--rotate turns every world's building that far about the origin
(make_worlds.py --rotate: walls off the grid's axes).
--check exits 1 unless, in every world, every detectable door is matched, no
door is false, every hinge and length error is <= 0.05 m, and (without pose
noise) the spurious occupied fraction is <= --max-spurious (default 0.01).
Only the Python standard library is used.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
NOISE = ["--pose-noise", "0.02", "--pose-noise-theta", "0.0087"]  # 2 cm, 0.5 deg


def seeds(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def run(cmd, ok=lambda r: r.returncode == 0):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if not ok(r):
        sys.exit("failed (%d): %s\n%s%s" % (r.returncode, " ".join(cmd), r.stdout, r.stderr))
    return r.stdout


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--doornav", default=os.path.join(ROOT, "build", "app", "doornav"))
    p.add_argument("--seeds", type=seeds, default=seeds("1-10"), help="e.g. 1-20 or 3,7,9")
    p.add_argument("--noise", action="store_true", help="also map with 2 cm / 0.5 deg pose noise")
    p.add_argument("--noise-seed", type=int, default=1, help="seed of the pose noise (doornav map --noise-seed)")
    p.add_argument("--grid-offset", type=float, default=0.0, help="doornav map --grid-offset (m)")
    p.add_argument("--rotate", type=float, default=0.0, help="turn each building this far (deg; make_worlds.py --rotate)")
    p.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    p.add_argument("--max-spurious", type=float, default=0.01)
    p.add_argument("--json", help="write every row here")
    p.add_argument("--work", help="keep worlds, logs and maps here (default: a temporary directory)")
    args = p.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="doornav-worlds-")
    os.makedirs(work, exist_ok=True)
    rows, failures = [], []
    noise = NOISE + ["--noise-seed", str(args.noise_seed)]
    settings = [("none", [])] + ([("2 cm, 0.5 deg", noise)] if args.noise else [])
    print("| world | pose noise | detectable | matched | false | worst hinge | worst length | closed heading > 0.1 rad | spurious | detached |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for seed in args.seeds:
        scenario = run([sys.executable, os.path.join(ROOT, "maps", "make_worlds.py"),
                        "--random", str(seed), "--rotate", str(args.rotate), "--out", work]).strip()
        world = os.path.basename(scenario)[:-len(".scenario.json")]
        log = os.path.join(work, world + ".jsonl")
        # simulate exits 1 when the robot touched someone (the person crossing
        # the corridor walks into it; the robot stops and waits): fine here.
        run([args.doornav, "simulate", scenario, "--out", log],
            ok=lambda r: r.returncode == 0 or (r.returncode == 1 and "route finished" in r.stdout))
        for label, extra in settings:
            out = os.path.join(work, "map-%s-%s" % (world, "noisy" if extra else "clean"))
            run([args.doornav, "map", log, "--out", out, "--truth", scenario, "--json", out + ".json",
                 "--grid-offset", str(args.grid_offset)] + extra)
            with open(out + ".json") as f:
                r = json.load(f)
            found = [d for d in r["per_door"] if "found" in d]
            hinge = max([d["hinge_error_m"] for d in found], default=0.0)
            length = max([d["length_error_m"] for d in found], default=0.0)
            closed_off = sum(1 for d in found if d["closed_heading_error_rad"] > 0.1)
            row = {"seed": seed, "world": world, "pose_noise": label, "detectable": r["detectable_doors"],
                   "matched_detectable": sum(1 for d in r["per_door"] if d["detectable"] and "found" in d),
                   "false_doors": r["false_doors"], "worst_hinge_error_m": hinge,
                   "worst_length_error_m": length, "closed_heading_off": closed_off, "found": len(found),
                   "spurious_occupied_fraction": r["spurious_occupied_fraction"],
                   "spurious_detached_fraction": r["spurious_detached_fraction"],
                   "occupied_cells": r["occupied_cells"], "true_occupied_cells": r["true_occupied_cells"]}
            rows.append(row)
            print("| %s | %s | %d | %d | %d | %.3f m | %.3f m | %d of %d | %.2f %% | %.2f %% |" % (
                world, label, row["detectable"], row["matched_detectable"], row["false_doors"], hinge, length,
                closed_off, len(found), 100 * row["spurious_occupied_fraction"],
                100 * row["spurious_detached_fraction"]))
            why = []
            if row["matched_detectable"] < row["detectable"]:
                why.append("missed %d" % (row["detectable"] - row["matched_detectable"]))
            if row["false_doors"]:
                why.append("%d false" % row["false_doors"])
            if hinge > 0.05 or length > 0.05:
                why.append("hinge %.3f / length %.3f m" % (hinge, length))
            if not extra and row["spurious_occupied_fraction"] > args.max_spurious:
                why.append("spurious %.2f %%" % (100 * row["spurious_occupied_fraction"]))
            if why:
                failures.append("%s (%s): %s" % (world, label, ", ".join(why)))
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            json.dump({"worlds": rows, "failures": failures}, f, indent=1)
        os.replace(args.json + ".tmp", args.json)
    for label, _ in settings:
        mine = [r for r in rows if r["pose_noise"] == label]
        print("pose noise %s: %d occupied cells over the %d maps, %d of them occupied in the true maps" % (
            label, sum(r["occupied_cells"] for r in mine), len(mine), sum(r["true_occupied_cells"] for r in mine)))
    for f in failures:
        print("target missed: " + f)
    if not args.work:
        subprocess.run(["rm", "-rf", work])
    return 1 if (args.check and failures) else 0


if __name__ == "__main__":
    sys.exit(main())
