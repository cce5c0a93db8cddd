#!/usr/bin/env python3
"""The door-aware filter's update time over MCL's, measured as a ratio per run.

On a shared host the speed of the machine drifts by tens of percent over
minutes, more than the differences worth measuring. Each run here is one
short process of build/bench/localization_benchmark that times both filters
in the same configuration, interleaved (two repetitions each); the ratio is
taken within the run, and the runs' median and quartiles are printed.

  bench/filter_ratio.py [--benchmark build/bench/localization_benchmark]
                        [--config 8Doors/10000/1] [--runs 10] [--json R]

--config picks the pair: 8Doors/10000/1 (the issue's configuration: 8 doors,
10k particles, one thread), or e.g. Update/10000/1 (the 10-door corridor),
Update/50000/2. Only the Python standard library is used.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def one_run(benchmark, config):
    out = subprocess.run(
        [benchmark, "--benchmark_filter=%s$" % config, "--benchmark_format=json",
         "--benchmark_enable_random_interleaving=true", "--benchmark_repetitions=2"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if out.returncode != 0:
        sys.exit("%s failed (%d): %s" % (benchmark, out.returncode, out.stderr))
    times = {"doors": [], "mcl": []}
    for b in json.loads(out.stdout)["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        times["doors" if b["run_name"].startswith("BM_DoorFilter") else "mcl"].append(b["real_time"])
    if not times["doors"] or not times["mcl"]:
        sys.exit("--config %s matched no MCL / door filter pair" % config)
    return statistics.median(times["doors"]), statistics.median(times["mcl"])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--benchmark", default=os.path.join(ROOT, "build", "bench", "localization_benchmark"))
    p.add_argument("--config", default="8Doors/10000/1")
    p.add_argument("--runs", type=int, default=10)
    p.add_argument("--json", help="write the runs and the summary here")
    args = p.parse_args()
    if args.runs < 1:
        sys.exit("--runs must be at least 1")
    runs = []
    for i in range(args.runs):
        doors, mcl = one_run(args.benchmark, args.config)
        runs.append({"doors_ms": doors, "mcl_ms": mcl, "ratio": doors / mcl})
        print("run %d/%d: doors %.3f ms, MCL %.3f ms, %.3fx" % (i + 1, args.runs, doors, mcl, doors / mcl),
              file=sys.stderr)
    ratios = [r["ratio"] for r in runs]
    q = statistics.quantiles(ratios, n=4) if len(ratios) > 1 else [ratios[0]] * 3
    summary = {"config": args.config, "runs": len(runs), "ratio_median": statistics.median(ratios),
               "ratio_q1": q[0], "ratio_q3": q[2],
               "doors_ms_median": statistics.median(r["doors_ms"] for r in runs),
               "mcl_ms_median": statistics.median(r["mcl_ms"] for r in runs)}
    print("%s: door filter / MCL %.3fx (quartiles %.3f-%.3f) over %d runs; medians %.3f ms against %.3f ms" % (
        args.config, summary["ratio_median"], q[0], q[2], len(runs), summary["doors_ms_median"],
        summary["mcl_ms_median"]))
    if args.json:
        with open(args.json + ".tmp", "w") as f:
            json.dump({"summary": summary, "runs": runs}, f, indent=1)
        os.replace(args.json + ".tmp", args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
