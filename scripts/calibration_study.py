#!/usr/bin/env python3
"""The calibration study (issue 13, item 5): is a plan's predicted success what the missions measure?

For each map (paper_room, office, corridor) it draws --pairs start/goal pairs with a fixed seed among the ordered
pairs of roadmap states at least --min-hops hops apart (breadth-first over the roadmap's edges; the draw never looks
at an outcome), then for each noise level (none, default, high, very_high) runs one `evaluate --sweep`: the roadmap
is estimated once for that (map, noise) and every pair is planned and flown with A*, MDP-R1 and MDP-R2, --runs
ideal-observation missions per plan. The first pair of each map is flown again with the rendered camera and the
real detector (--camera-runs missions, --camera-noise levels; --no-camera skips it; the estimate comes from the
transition cache).

Output in --out-dir: calibration_study.json (every plan: map, noise, observations, pair, algorithm, path,
predicted, measured successes/runs, the Wilson 95 % interval, inside?, failures by phase; the summary), the
reliability diagram calibration_reliability.png and calibration_success_vs_noise.png; and docs/calibration.md
generated from the JSON (--docs, or --no-docs). --quick is the short test version (one map, 2 pairs, few runs).
--reuse regenerates the plots and the page from an existing JSON. Progress on stderr; bad input exits 2 naming the
flag.

    /usr/bin/python3 scripts/calibration_study.py            # the whole study (see docs/calibration.md)
    /usr/bin/python3 scripts/calibration_study.py --quick --out-dir /tmp/study --no-docs
"""
import argparse
import collections
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import time

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NOISE_LEVELS = ["none", "default", "high", "very_high"]
ALGORITHMS = ["astar", "mdp_r1", "mdp_r2"]
PHASES = ["turn", "hop", "final_align", "lost_localization", "timeout", "other"]
MAPS = ["paper_room", "office", "corridor"]


class StudyError(Exception):
    """Bad input: the message names the flag or file."""


def find_evaluate(explicit):
    if explicit:
        if not os.access(explicit, os.X_OK):
            raise StudyError("--evaluate: '%s' is not an executable" % explicit)
        return explicit
    candidates = [
        os.path.join(REPO, ".ws", "build", "uav_mdp_nav", "devel", "lib", "uav_mdp_nav", "evaluate"),
        os.path.join(REPO, ".ws", "install", "lib", "uav_mdp_nav", "evaluate"),
    ]
    for path in candidates:
        if os.access(path, os.X_OK):
            return path
    raise StudyError("--evaluate: no evaluate binary found (built under .ws?); give its path")


def roadmap_graph(path):
    """The roadmap's state ids and its adjacency (edges both ways, as the roadmap builder writes them)."""
    if not os.path.isfile(path):
        raise StudyError("roadmap file '%s' does not exist" % path)
    with open(path) as f:
        data = yaml.safe_load(f)
    nodes = sorted(int(n["id"]) for n in data.get("nodes", []))
    adjacent = {n: set() for n in nodes}
    for e in data.get("edges", []) or []:
        a, b = int(e["from"]), int(e["to"])
        adjacent[a].add(b)
        adjacent[b].add(a)
    return nodes, adjacent


def hop_distances(adjacent, source):
    distance = {source: 0}
    frontier = [source]
    while frontier:
        following = []
        for state in frontier:
            for other in sorted(adjacent[state]):
                if other not in distance:
                    distance[other] = distance[state] + 1
                    following.append(other)
        frontier = following
    return distance


def draw_pairs(map_name, roadmap_path, count, min_hops, seed):
    """count ordered (start, goal) pairs >= min_hops apart, drawn uniformly without replacement: the same seed and
    roadmap give the same pairs."""
    nodes, adjacent = roadmap_graph(roadmap_path)
    candidates = []
    for start in nodes:
        distance = hop_distances(adjacent, start)
        candidates += [(start, goal, distance[goal]) for goal in nodes if distance.get(goal, -1) >= min_hops]
    if len(candidates) < count:
        raise StudyError("%s: only %d pairs are >= %d hops apart, --pairs asks %d" %
                         (roadmap_path, len(candidates), min_hops, count))
    rng = random.Random("%d:%s" % (seed, map_name))
    return [{"start": s, "goal": g, "hops": h} for s, g, h in rng.sample(candidates, count)]


def wilson(successes, n, z=1.959963984540054):
    if n == 0:
        return [0.0, 1.0]
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return [max(0.0, centre - half), min(1.0, centre + half)]


def run_sweep(evaluate, map_name, noise, pairs, runs, args, camera, log):
    """One `evaluate --sweep` run: its report."""
    map_path = os.path.join(REPO, "maps", map_name + ".yaml")
    with tempfile.TemporaryDirectory(prefix="calibration_study_") as tmp:
        sweep = os.path.join(tmp, "pairs.json")
        out = os.path.join(tmp, "report.json")
        with open(sweep, "w") as f:
            json.dump([{"start": p["start"], "goal": p["goal"]} for p in pairs], f)
        command = [evaluate, "--map", map_path, "--sweep", sweep, "--runs", str(runs), "--noise", noise,
                   "--samples", str(args.samples), "--seed", str(args.seed), "--threads", str(args.threads),
                   "--json", out, "--quiet"] + args.belief_flags
        if not args.fixed_samples:
            command += ["--adaptive", "--ci-width", "0.05"]
        if camera:
            command.append("--camera")
        if args.cache_dir:
            command += ["--cache-dir", args.cache_dir]
        started = time.time()
        proc = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, universal_newlines=True)
        if proc.returncode != 0:
            raise StudyError("evaluate failed (%d) on %s noise %s: %s\n  %s" %
                             (proc.returncode, map_name, noise, proc.stderr.strip(), " ".join(command)))
        for line in proc.stderr.splitlines():
            log("    " + line)
        with open(out) as f:
            report = json.load(f)
        report["wall_time_s"] = time.time() - started
        return report


def plan_rows(report, map_name, noise, observations, pairs):
    rows = []
    for entry, pair in zip(report["pairs"], pairs):
        differ = {}
        for algorithm in ALGORITHMS:
            result = entry.get(algorithm)
            if result is None:
                continue
            row = {"map": map_name, "noise": noise, "observations": observations,
                   "pair": [entry["start"], entry["goal"]], "pair_hops": pair["hops"], "algorithm": algorithm,
                   "flown": result["runs"] > 0, "message": result["message"], "path": result["path"],
                   "predicted": result["predicted_success_probability"], "runs": result["runs"]}
            if row["flown"]:
                row.update({"successes": result["successes"], "measured": result["success_rate"],
                            "ci95": result["success_ci95"],
                            "inside": result["success_ci95"][0] <= row["predicted"] <= result["success_ci95"][1],
                            "abs_error": abs(row["predicted"] - result["success_rate"]),
                            "mean_time_s": result["mean_time_s"],
                            "failures_by_phase": {p: result["failures_by_phase"].get(p, 0) for p in PHASES}})
            rows.append(row)
            differ[algorithm] = result["path"]
        comparison = entry["comparisons"].get("mdp_r1_minus_astar")
        if comparison is not None:
            for row in rows[-len(differ):]:
                row["r1_minus_astar"] = {"paths_differ": not comparison["same_path"],
                                         "difference": comparison["success"]["difference"],
                                         "ci95": comparison["success"]["ci95"]}
    return rows


def summarize(plans):
    summary = {"calibration": [], "r1_vs_astar": [], "r2_between": [], "failures_by_phase": []}
    groups = collections.OrderedDict()
    for row in plans:
        if row["flown"]:
            groups.setdefault((row["observations"], row["noise"]), []).append(row)
    for (observations, noise), rows in groups.items():
        errors = [r["abs_error"] for r in rows]
        summary["calibration"].append({
            "observations": observations, "noise": noise, "plans": len(rows),
            "inside": sum(r["inside"] for r in rows), "share_inside": sum(r["inside"] for r in rows) / len(rows),
            "mean_abs_error": sum(errors) / len(errors), "max_abs_error": max(errors)})
        phases = {p: 0 for p in PHASES}
        for algorithm in ALGORITHMS:
            counts = {p: sum(r["failures_by_phase"][p] for r in rows if r["algorithm"] == algorithm) for p in PHASES}
            runs = sum(r["runs"] for r in rows if r["algorithm"] == algorithm)
            summary["failures_by_phase"].append({"observations": observations, "noise": noise,
                                                 "algorithm": algorithm, "runs": runs, "failures": counts})
            for p in PHASES:
                phases[p] += counts[p]
    by_pair = collections.OrderedDict()
    for row in plans:
        by_pair.setdefault((row["observations"], row["noise"], row["map"], tuple(row["pair"])), {})[row["algorithm"]] = row
    for (observations, noise, map_name, pair), rows in by_pair.items():
        a, r1, r2 = rows.get("astar"), rows.get("mdp_r1"), rows.get("mdp_r2")
        if a and r1 and a["flown"] and r1["flown"] and r1.get("r1_minus_astar", {}).get("paths_differ"):
            summary["r1_vs_astar"].append({
                "observations": observations, "noise": noise, "map": map_name, "pair": list(pair),
                "astar": a["measured"], "mdp_r1": r1["measured"],
                "difference": r1["r1_minus_astar"]["difference"], "ci95": r1["r1_minus_astar"]["ci95"]})
        if a and r1 and r2 and a["flown"] and r1["flown"]:
            entry = {"observations": observations, "noise": noise, "map": map_name, "pair": list(pair),
                     "r2_flown": r2["flown"]}
            if r2["flown"]:
                low, high = sorted([a["measured"], r1["measured"]])
                entry["success_between"] = low - 1e-9 <= r2["measured"] <= high + 1e-9
                times = [a["mean_time_s"], r1["mean_time_s"], r2["mean_time_s"]]
                entry["time_between"] = (None if None in times else
                                         min(times[0], times[1]) - 1e-9 <= times[2] <= max(times[0], times[1]) + 1e-9)
            summary["r2_between"].append(entry)
    return summary


def plot(study, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colours = {"astar": "tab:blue", "mdp_r1": "tab:green", "mdp_r2": "tab:orange"}
    levels = [n for n in NOISE_LEVELS if n in study["meta"]["noise_levels"]]
    fig, axes = plt.subplots(1, len(levels), figsize=(3.6 * len(levels), 3.8), squeeze=False)
    for ax, noise in zip(axes[0], levels):
        for row in study["plans"]:
            if row["noise"] != noise or not row["flown"]:
                continue
            low, high = row["ci95"]
            marker = "s" if row["observations"] == "camera_detector" else "o"
            ax.errorbar(row["predicted"], row["measured"], yerr=[[row["measured"] - low], [high - row["measured"]]],
                        fmt=marker, ms=3.5, color=colours[row["algorithm"]], alpha=0.7, elinewidth=0.8)
        ax.plot([0, 1], [0, 1], "k--", lw=0.8)
        ax.set_xlim(-0.02, 1.02)
        ax.set_ylim(-0.02, 1.02)
        ax.set_title("noise %s" % noise)
        ax.set_xlabel("predicted success")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("measured success (Wilson 95 %)")
    handles = [plt.Line2D([], [], color=c, marker="o", ls="", label=a) for a, c in colours.items()]
    handles.append(plt.Line2D([], [], color="k", marker="s", ls="", label="camera"))
    axes[0][-1].legend(handles=handles, loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "calibration_reliability.png"), dpi=110)
    plt.close(fig)

    maps = study["meta"]["maps"]
    fig, axes = plt.subplots(1, len(maps), figsize=(3.8 * len(maps), 3.4), squeeze=False)
    for ax, map_name in zip(axes[0], maps):
        for algorithm, colour in colours.items():
            xs, ys = [], []
            for i, noise in enumerate(levels):
                rows = [r for r in study["plans"] if r["map"] == map_name and r["noise"] == noise and
                        r["algorithm"] == algorithm and r["flown"] and r["observations"] == "ideal_eq5_eq6"]
                if rows:
                    xs.append(i)
                    ys.append(sum(r["measured"] for r in rows) / len(rows))
            ax.plot(xs, ys, "o-", color=colour, label=algorithm)
        ax.set_xticks(range(len(levels)))
        ax.set_xticklabels(levels)
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(map_name)
        ax.set_xlabel("noise")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("mean measured success over the pairs")
    axes[0][-1].legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "calibration_success_vs_noise.png"), dpi=110)
    plt.close(fig)


def interval_text(ci):
    return "[%.3f, %.3f]" % (ci[0], ci[1])


def write_docs(study, path, image_dir):
    meta, summary = study["meta"], study["summary"]
    rel = os.path.relpath(image_dir, os.path.dirname(os.path.abspath(path)))
    lines = [
        "# Calibration study",
        "",
        "Generated by `scripts/calibration_study.py` from `%s/calibration_study.json`; do not edit by hand."
        % rel,
        "Is a plan's predicted success (`predicted_success_probability`, what the plan sells) what the missions",
        "measure? %d start/goal pairs per map, drawn with seed %d among the roadmap states at least %d hops apart"
        % (meta["pairs_per_map"], meta["seed"], meta["min_hops"]),
        "(never chosen for an outcome), on %s; noise %s; %s; %d ideal-observation missions per plan (eq. 5–6),"
        % (", ".join(meta["maps"]), ", ".join(meta["noise_levels"]), ", ".join(ALGORITHMS), meta["runs"]),
        "and the first pair of each map with the rendered camera and the detector at %s missions (noise %s)."
        % (meta["camera_runs"] if meta["camera"] else "no", ", ".join(meta["camera_noise"]) if meta["camera"] else "-"),
        "Estimator: `%s`, %s %d rollouts per hop; one estimate per (map, noise) (`evaluate --sweep`)."
        % (" ".join(meta["belief_flags"]) or "evaluate's default",
           "adaptive (95 % interval 0.05 wide), at most" if meta.get("adaptive") else "", meta["samples"]),
        "A plan is *inside* when its prediction lies in the Wilson 95 % interval of its measured success.",
        "Rerun: `/usr/bin/python3 scripts/calibration_study.py` (`--quick`: the test's short version; `--reuse`: the",
        "plots and this page again from the JSON).",
        "Run time: %.0f s on %s threads (commit %s)%s." % (
            meta["run_time_s"], meta["threads"] or "all", meta["commit"],
            "" if meta.get("complete", True) else "; **incomplete**: the run was stopped, the missing jobs are absent"),
        "",
    ]
    if study.get("note"):
        lines += [study["note"], ""]
    lines += [
        "![reliability diagram](%s/calibration_reliability.png)" % rel,
        "![measured success against noise](%s/calibration_success_vs_noise.png)" % rel,
        "",
        "## Calibration per noise level",
        "",
        "| observations | noise | plans | inside the 95 % interval | mean \\|pred − meas\\| | max \\|pred − meas\\| |",
        "|---|---|---|---|---|---|",
    ]
    for c in summary["calibration"]:
        lines.append("| %s | %s | %d | %d (%.0f %%) | %.3f | %.3f |" % (
            c["observations"], c["noise"], c["plans"], c["inside"], 100 * c["share_inside"], c["mean_abs_error"],
            c["max_abs_error"]))
    lines += ["", "## R1 against A* where their paths differ", "",
              "| noise | map | pair | A* measured | R1 measured | R1 − A* [95 %] |", "|---|---|---|---|---|---|"]
    for d in summary["r1_vs_astar"]:
        if d["observations"] != "ideal_eq5_eq6":
            continue
        lines.append("| %s | %s | %d → %d | %.3f | %.3f | %+.3f %s |" % (
            d["noise"], d["map"], d["pair"][0], d["pair"][1], d["astar"], d["mdp_r1"], d["difference"],
            interval_text(d["ci95"])))
    if not summary["r1_vs_astar"]:
        lines.append("| – | – | no pair where the paths differ | | | |")
    lines += ["", "## R2 between A* and R1", "",
              "Per noise level: pairs where R2 was flown, where its measured success and its mean time lie between",
              "A*'s and R1's.", "", "| observations | noise | pairs | R2 flown | success between | time between |",
              "|---|---|---|---|---|---|"]
    grouped = collections.OrderedDict()
    for e in summary["r2_between"]:
        grouped.setdefault((e["observations"], e["noise"]), []).append(e)
    for (observations, noise), entries in grouped.items():
        flown = [e for e in entries if e["r2_flown"]]
        lines.append("| %s | %s | %d | %d | %d | %d |" % (
            observations, noise, len(entries), len(flown), sum(bool(e.get("success_between")) for e in flown),
            sum(bool(e.get("time_between")) for e in flown)))
    lines += ["", "## Failures by phase", "",
              "Failed missions by the phase they ended in (a collision or an abort by the follower's last flight",
              "phase; lost localization and timeouts by the outcome).", "",
              "| observations | noise | algorithm | runs | " + " | ".join(PHASES) + " |",
              "|---|---|---|---|" + "---|" * len(PHASES)]
    for f in summary["failures_by_phase"]:
        lines.append("| %s | %s | %s | %d | " % (f["observations"], f["noise"], f["algorithm"], f["runs"]) +
                     " | ".join(str(f["failures"][p]) for p in PHASES) + " |")
    lines += ["", "## Every plan", "",
              "| obs | noise | map | pair | algorithm | path | predicted | measured [95 %] | inside |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in study["plans"]:
        obs = "camera" if r["observations"] == "camera_detector" else "ideal"
        if not r["flown"]:
            lines.append("| %s | %s | %s | %d → %d | %s | – | – | not flown: %s | |" % (
                obs, r["noise"], r["map"], r["pair"][0], r["pair"][1], r["algorithm"], r["message"]))
            continue
        lines.append("| %s | %s | %s | %d → %d | %s | %s | %.3f | %d/%d %s | %s |" % (
            obs, r["noise"], r["map"], r["pair"][0], r["pair"][1], r["algorithm"], "-".join(map(str, r["path"])),
            r["predicted"], r["successes"], r["runs"], interval_text(r["ci95"]), "yes" if r["inside"] else "**no**"))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--evaluate", help="the evaluate binary (default: the one built under .ws)")
    parser.add_argument("--maps", default=",".join(MAPS), help="comma-separated maps under maps/")
    parser.add_argument("--noise", default=",".join(NOISE_LEVELS), help="comma-separated noise levels")
    parser.add_argument("--pairs", type=int, default=10, help="start/goal pairs per map")
    parser.add_argument("--min-hops", type=int, default=3, help="pairs at least this many roadmap hops apart")
    parser.add_argument("--runs", type=int, default=300, help="ideal-observation missions per plan")
    parser.add_argument("--samples", type=int, default=400, help="Algorithm 1's rollouts per hop (the maximum)")
    parser.add_argument("--fixed-samples", action="store_true",
                        help="every hop gets --samples rollouts (default: adaptive, batches until the hop's 95 %% "
                             "interval is narrower than 0.05)")
    parser.add_argument("--seed", type=int, default=13, help="seed of the pair draw and of the missions")
    parser.add_argument("--threads", type=int, default=0, help="evaluate's threads (0: every core)")
    parser.add_argument("--camera-runs", type=int, default=100, help="camera missions per plan (first pair per map)")
    parser.add_argument("--camera-noise", default="high", help="comma-separated noise levels of the camera subset")
    parser.add_argument("--camera-maps", help="comma-separated maps of the camera subset (default: --maps)")
    parser.add_argument("--no-camera", action="store_true", help="skip the camera subset")
    parser.add_argument("--belief-flags", default="--belief-model ekf --ekf-hop-start measured",
                        help="the estimator's belief-model flags passed to evaluate (the calibrated default)")
    parser.add_argument("--cache-dir", help="transition cache directory (default: evaluate's)")
    parser.add_argument("--note", default="", help="a sentence for the page (e.g. which code the run measured)")
    parser.add_argument("--out-dir", default=os.path.join(REPO, "docs", "calibration"),
                        help="where the JSON and the PNGs go")
    parser.add_argument("--docs", default=os.path.join(REPO, "docs", "calibration.md"), help="the generated page")
    parser.add_argument("--no-docs", action="store_true", help="do not write the page")
    parser.add_argument("--no-plots", action="store_true", help="do not draw the PNGs")
    parser.add_argument("--reuse", action="store_true", help="plots and page from the JSON in --out-dir, no runs")
    parser.add_argument("--quick", action="store_true",
                        help="the short test version: paper_room, 2 pairs, 20 runs, noise default and high, "
                             "100 samples, no camera")
    args = parser.parse_args(argv)

    def log(text):
        print(text, file=sys.stderr, flush=True)

    try:
        if args.quick:
            args.maps, args.pairs, args.runs, args.samples, args.no_camera = "paper_room", 2, 20, 100, True
            if args.noise == ",".join(NOISE_LEVELS):
                args.noise = "default,high"
        maps = [m for m in args.maps.split(",") if m]
        levels = [n for n in args.noise.split(",") if n]
        camera_levels = [n for n in args.camera_noise.split(",") if n]
        for flag, chosen in (("--noise", levels), ("--camera-noise", camera_levels)):
            for level in chosen:
                if level not in NOISE_LEVELS:
                    raise StudyError("%s: unknown noise level '%s' (%s)" % (flag, level, ", ".join(NOISE_LEVELS)))
        if not levels:
            raise StudyError("--noise: no noise level given")
        for flag, value in (("--pairs", args.pairs), ("--runs", args.runs), ("--camera-runs", args.camera_runs),
                            ("--samples", args.samples), ("--min-hops", args.min_hops)):
            if value < 1:
                raise StudyError("%s must be at least 1, got %d" % (flag, value))
        os.makedirs(args.out_dir, exist_ok=True)
        json_path = os.path.join(args.out_dir, "calibration_study.json")
        if args.reuse:
            if not os.path.isfile(json_path):
                raise StudyError("--reuse: '%s' does not exist" % json_path)
            with open(json_path) as f:
                study = json.load(f)
        else:
            args.belief_flags = args.belief_flags.split()
            evaluate = find_evaluate(args.evaluate)
            for map_name in maps:
                if not os.path.isfile(os.path.join(REPO, "maps", map_name + ".yaml")):
                    raise StudyError("--maps: 'maps/%s.yaml' does not exist" % map_name)
            started = time.time()
            pairs = {m: draw_pairs(m, os.path.join(REPO, "maps", m + "_roadmap.yaml"), args.pairs, args.min_hops,
                                   args.seed) for m in maps}
            jobs = [(m, n, False) for m in maps for n in levels]
            if not args.no_camera:
                camera_maps = [m for m in (args.camera_maps or ",".join(maps)).split(",") if m]
                for m in camera_maps:
                    if m not in maps:
                        raise StudyError("--camera-maps: '%s' is not one of --maps" % m)
                jobs += [(m, n, True) for m in camera_maps for n in camera_levels]
            plans, runs_meta = [], []
            commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                                    universal_newlines=True).stdout.strip()

            def study_of(pairs, plans, runs_meta, camera_levels, started, complete):
                return {"meta": {"maps": maps, "noise_levels": levels, "algorithms": ALGORITHMS,
                                 "pairs_per_map": args.pairs, "min_hops": args.min_hops, "runs": args.runs,
                                 "samples": args.samples, "adaptive": not args.fixed_samples, "seed": args.seed,
                                 "threads": args.threads, "camera": not args.no_camera,
                                 "camera_runs": args.camera_runs, "camera_noise": camera_levels,
                                 "belief_flags": args.belief_flags, "quick": args.quick, "complete": complete,
                                 "run_time_s": time.time() - started, "commit": commit,
                                 "evaluate_runs": runs_meta},
                        "pairs": pairs, "plans": plans, "summary": summarize(plans)}

            def write_study(study):
                with open(json_path + ".tmp", "w") as f:
                    json.dump(study, f, indent=1)
                os.replace(json_path + ".tmp", json_path)
                return study

            for k, (map_name, noise, camera) in enumerate(jobs):
                chosen = pairs[map_name][:1] if camera else pairs[map_name]
                runs = args.camera_runs if camera else args.runs
                log("calibration_study: [%d/%d] %s noise %s, %d pair%s x %d algorithms x %d %s missions (%.0f s so "
                    "far)" % (k + 1, len(jobs), map_name, noise, len(chosen), "" if len(chosen) == 1 else "s",
                              len(ALGORITHMS), runs, "camera" if camera else "ideal", time.time() - started))
                report = run_sweep(evaluate, map_name, noise, chosen, runs, args, camera, log)
                plans += plan_rows(report, map_name, noise, report["observations"], chosen)
                runs_meta.append({"map": map_name, "noise": noise, "camera": camera,
                                  "estimation_time_s": report["estimation"]["estimation_time_s"],
                                  "from_cache": report["estimation"]["from_cache"],
                                  "flying_time_s": report["flying_time_s"], "wall_time_s": report["wall_time_s"]})
                write_study(study_of(pairs, plans, runs_meta, camera_levels, started, False))  # so far
            study = write_study(study_of(pairs, plans, runs_meta, camera_levels, started, True))
            log("calibration_study: done in %.0f s: %s" % (study["meta"]["run_time_s"], json_path))
        if args.note:
            study["note"] = args.note
            write_json = json_path
            with open(write_json, "w") as f:
                json.dump(study, f, indent=1)
        for c in study["summary"]["calibration"]:
            log("  %-15s %-9s %3d plans, inside %3.0f %%, mean |pred - meas| %.3f, max %.3f" % (
                c["observations"], c["noise"], c["plans"], 100 * c["share_inside"], c["mean_abs_error"],
                c["max_abs_error"]))
        if not args.no_plots:
            plot(study, args.out_dir)
        if not args.no_docs:
            write_docs(study, args.docs, args.out_dir)
        return 0
    except StudyError as e:
        print("calibration_study: error: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
