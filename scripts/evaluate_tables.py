#!/usr/bin/env python3
"""Closed-loop evaluation tables (issue 7): runs the `evaluate` tool for paper_room's three Table I experiments and
for one start/goal pair on each other shipped map, keeps every JSON report in docs/evaluation/, and regenerates the
section of docs/evaluation.md between <!-- evaluate:begin --> and <!-- evaluate:end --> (settings, results,
differences, calibration; the hand-written text around it stays) and the plot docs/evaluation_success_vs_time.png
(success rate with its 95% interval against mean mission time).

Usage: /usr/bin/python3 scripts/evaluate_tables.py [--evaluate PATH] [--runs N] [--threads N] [--reuse] [--only NAME]
  --reuse     regenerate the tables and the plot from the JSON reports already in docs/evaluation/ (no runs)
  --only      run only the experiments whose name contains this (the others are reused)
  --keep      reuse the experiments whose name contains this (e.g. "camera": the slow ones)
The evaluate binary defaults to the workspace's devel space ($UAV_MDP_NAV_WS or .ws). Runs under `nice`.
The exit status is 1 when a claim of issue 7 fails significantly (R1's success below A*'s where their paths
differ, or R2's mean time above R1's, with the difference's 95% interval excluding the claim).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
OUT_DIR = os.path.join(REPO, "docs", "evaluation")
ALGORITHMS = [("astar", "A*"), ("mdp_r1", "MDP-R1"), ("mdp_r2", "MDP-R2")]

# Table I's belief-error model (pessimistic on purpose, docs/planning_notes.md), passed to every run: evaluate's
# default is the declaration's 0.05 m / 0.02 rad / 1 s (docs/parameters.md).
TABLE1_BELIEF_ERROR = ["--belief-position-std", "0.08", "--belief-heading-std", "0.02", "--belief-correlation-time", "3"]
# name, map, start, goal, runs (None: --runs), extra flags. paper_room at Table I's settings (5000 rollouts, the
# evaluate default, and TABLE1_BELIEF_ERROR). The larger maps are estimated with fewer rollouts (1000; the
# warehouse adaptively, at most 1000) to keep the estimate to minutes on 2 cores, and allowed longer missions.
EXPERIMENTS = [
    ("paper_room 8 → 19", "paper_room", 8, 19, None, []),
    ("paper_room 8 → 24", "paper_room", 8, 24, None, []),
    ("paper_room 10 → 14", "paper_room", 10, 14, None, []),
    ("office 276 → 377", "office", 276, 377, 200, ["--samples", "1000", "--max-mission-time", "900"]),
    ("corridor 189 → 192", "corridor", 189, 192, 200, ["--samples", "1000", "--max-mission-time", "900"]),
    ("warehouse 1580 → 1135", "warehouse", 1580, 1135, 100,
     ["--samples", "1000", "--adaptive", "--max-mission-time", "900"]),
]
# Table I's experiments again, planned on the belief-aware estimate (the EKF inside Algorithm 1's rollouts): with
# its default start (the truth at s, belief error 0.02 m / 0.015 rad), and "measured": the hop start measured by the
# estimator itself (--ekf-hop-start measured: a pilot pass of rollouts measures, per state, the true offset from it
# and the belief error after the hops into it and the turn in place there, iterated to a fixed point; each hop
# starts from its state's values, the heading aimed by the belief as the turn leaves it). The
# values used are in each report's estimation.ekf_rollout; the missions' own are the "hop_start" fields.
MEASURED_START = ["--ekf-hop-start", "measured"]
BELIEF_AWARE_EXPERIMENTS = [
    ("paper_room %d → %d, belief-aware" % (s, g), "paper_room", s, g, None, ["--belief-aware"])
    for s, g in [(8, 19), (8, 24), (10, 14)]
] + [
    ("paper_room %d → %d, belief-aware measured" % (s, g), "paper_room", s, g, None,
     ["--belief-aware"] + MEASURED_START)
    for s, g in [(8, 19), (8, 24), (10, 14)]
] + [
    ("office 276 → 377, belief-aware", "office", 276, 377, 200,
     ["--belief-aware", "--samples", "1000", "--adaptive", "--max-mission-time", "900"]),
]
# Where planning under uncertainty should pay: eq. 4's motion noise high (eta 0.2, sigma 0.05) in the simulator, the
# EKF and the estimator alike, planned on the belief-aware measured estimate (2000 rollouts per hop).
HIGH_NOISE_EXPERIMENTS = [
    ("paper_room %d → %d, high noise" % (s, g), "paper_room", s, g, None,
     ["--noise", "high", "--samples", "2000", "--belief-aware"] + MEASURED_START)
    for s, g in [(8, 19), (8, 24), (10, 14)]
]
# The same paper_room experiments with the rendered camera and the real detector (about 100x slower per mission).
CAMERA_EXPERIMENTS = [
    ("paper_room 8 → 19, camera", "paper_room", 8, 19, 100, ["--camera"]),
]


def default_binary():
    ws = os.environ.get("UAV_MDP_NAV_WS", os.path.join(REPO, ".ws"))
    return os.path.join(ws, "build", "uav_mdp_nav", "devel", "lib", "uav_mdp_nav", "evaluate")


def slug(name):
    return "".join(c if c.isalnum() else "_" for c in name.replace("→", "to")).strip("_").replace("__", "_")


def run_experiment(binary, name, map_name, start, goal, runs, flags, threads):
    out = os.path.join(OUT_DIR, slug(name) + ".json")
    # Paths relative to the repository, so the reports do not name this checkout.
    cmd = ["nice", binary, "--map", os.path.join("maps", map_name + ".yaml"), "--start", str(start),
           "--goal", str(goal), "--runs", str(runs), "--threads", str(threads), "--json", out]
    cmd += TABLE1_BELIEF_ERROR + flags
    # These experiments predate the calibrated default (ekf, hop start measured): each names its belief model.
    if "--belief-aware" not in flags:
        cmd += ["--belief-model", "gauss_markov"]
    if "--ekf-hop-start" not in flags:
        cmd += ["--ekf-hop-start", "fixed"]
    print("evaluate_tables: " + " ".join(cmd), file=sys.stderr)
    run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=REPO)
    if run.returncode != 0:
        sys.exit("evaluate_tables: %s failed: %s" % (name, run.stderr.strip()[-2000:]))
    return out


def pct(x):
    return "%.1f" % (100.0 * x)


def ci(interval):
    return "%s–%s" % (pct(interval[0]), pct(interval[1]))


def fmt_time(x):
    return "—" if x is None else "%.1f" % x


def check_claims(report):
    """Issue 7's claims on one report: where A* and R1 take different paths, R1's measured success is at least A*'s;
    R2's mean time is at most R1's. Returns (claim, verdict, detail) with verdict "holds" (the point estimate
    satisfies it), "within CI" (it does not, but the 95% interval of the difference admits it: not significant)
    or "fails" (the interval excludes it)."""
    claims = []
    comparisons = report.get("comparisons", {})
    c = comparisons.get("mdp_r1_minus_astar")
    if c is not None and not c["same_path"]:
        d = c["success"]
        verdict = "holds" if d["difference"] >= 0.0 else ("within CI" if d["ci95"][1] >= 0.0 else "fails")
        claims.append(("R1 ≥ A* success", verdict, "%+.1f points [%+.1f, %+.1f]" % (
            100 * d["difference"], 100 * d["ci95"][0], 100 * d["ci95"][1])))
    c = comparisons.get("mdp_r2_minus_mdp_r1")
    if c is not None and c["mean_time_s"] is not None:
        d = c["mean_time_s"]
        verdict = "holds" if d["difference"] <= 1e-9 else ("within CI" if d["ci95"][0] <= 0.0 else "fails")
        claims.append(("R2 time ≤ R1 time", verdict, "%+.1f s [%+.1f, %+.1f]" % (
            d["difference"], d["ci95"][0], d["ci95"][1])))
    if report.get("belief_aware_estimation"):
        plans = report["calibration"]["plans"]
        inside = sum(1 for p in plans.values() if p["prediction_inside"])
        claims.append(("belief-aware predictions inside the measured 95% CI", "holds" if inside == len(plans) else
                       "fails", "%d of %d plans" % (inside, len(plans))))
    return claims


def results_table(entries):
    lines = ["| experiment | algorithm | path | predicted | measured success (95% CI) | strict (95% CI) | "
             "collision | lost loc. | mean / p95 time (s) | re-att. |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, report in entries:
        for key, label in ALGORITHMS:
            a = report.get(key)
            if a is None:
                continue
            if a["runs"] == 0:
                lines.append("| %s | %s | not flown: %s | | | | | | | |" % (name, label, a["message"]))
                continue
            path = "-".join(map(str, a["path"]))
            if len(a["path"]) > 12:
                path = "%d hops" % (len(a["path"]) - 1)
            lines.append("| %s | %s | %s | %s | %s (%s) | %s (%s) | %s | %s | %s / %s | %.2f |" % (
                name, label, path, pct(a["predicted_success_probability"]), pct(a["success_rate"]),
                ci(a["success_ci95"]), pct(a["strict_success_rate"]), ci(a["strict_success_ci95"]),
                pct(a["collision_rate"]), pct(a["lost_localization_rate"]), fmt_time(a["mean_time_s"]),
                fmt_time(a["p95_time_s"]), a["mean_reattachments"]))
    return "\n".join(lines)


def comparisons_table(entries):
    lines = ["| experiment | runs | R1 − A* success (95% CI) | R1 − A* time (s) | R2 − R1 success | R2 − R1 time (s) | "
             "claims |", "|---|---|---|---|---|---|---|"]
    failed = []
    for name, report in entries:
        comps = report.get("comparisons", {})

        def cell(key, field, scale, unit):
            c = comps.get(key)
            if c is None or c[field] is None:
                return "—"
            d = c[field]
            same = " (same path)" if c["same_path"] else ""
            return "%+.1f%s [%+.1f, %+.1f]%s" % (scale * d["difference"], unit, scale * d["ci95"][0],
                                                 scale * d["ci95"][1], same)

        claims = check_claims(report)
        for claim, verdict, detail in claims:
            if verdict != "holds":
                failed.append("%s: %s %s (%s)" % (name, claim, "fails" if verdict == "fails" else
                                                  "fails by a difference within its 95% interval", detail))
        lines.append("| %s | %d | %s | %s | %s | %s | %s |" % (
            name, report["runs"], cell("mdp_r1_minus_astar", "success", 100, ""),
            cell("mdp_r1_minus_astar", "mean_time_s", 1, ""), cell("mdp_r2_minus_mdp_r1", "success", 100, ""),
            cell("mdp_r2_minus_mdp_r1", "mean_time_s", 1, ""),
            "; ".join("%s: %s" % (c, v if v == "holds" else "**%s**" % v) for c, v, _ in claims) or "—"))
    return "\n".join(lines), failed


def calibration_table(entries):
    lines = ["| experiment | plans' predicted inside the measured strict 95% CI | hops inside | worst hop (predicted vs "
             "measured) |", "|---|---|---|---|"]
    for name, report in entries:
        cal = report["calibration"]
        plans = cal["plans"]
        inside = sum(1 for p in plans.values() if p["prediction_inside"])
        worst = None
        for e in cal["edges"]:
            if e["predicted"] is None or e["attempts"] < 20:
                continue
            gap = abs(e["predicted"] - e["measured"])
            if worst is None or gap > worst[0]:
                worst = (gap, e)
        worst_text = "—" if worst is None else "%d → %d: %s vs %s (%d attempts)" % (
            worst[1]["from"], worst[1]["to"], pct(worst[1]["predicted"]), pct(worst[1]["measured"]),
            worst[1]["attempts"])
        lines.append("| %s | %d of %d | %d of %d | %s |" % (name, inside, len(plans), cal["edges_inside"],
                                                           cal["edges_total"], worst_text))
    return "\n".join(lines)


def settings_text(report):
    e = report["estimation"]
    err = e["estimation_error"]
    ekf = e.get("ekf_rollout")
    if ekf:
        belief = "the EKF in the rollouts (hop start %s: belief error %.3f m / %.3f rad, truth offset %.3f m / "\
                 "%.3f rad, %.0f Hz observations)" % (
                     ekf.get("hop_start", "fixed"), ekf["initial_position_std_m"], ekf["initial_heading_std_rad"],
                     ekf.get("start_offset_position_std_m", 0.0), ekf.get("start_offset_heading_std_rad", 0.0),
                     ekf["camera_rate_hz"])
    else:
        belief = "belief-error model %.2f m / %.2f rad / %.0f s" % (
            err["position_std_m"], err["heading_std_rad"], err["correlation_time_s"])
    r2 = ("R2 time half-life %g s" % e["time_half_life_s"] if "time_half_life_s" in e
          else "R2 time weight %g" % e["time_weight"])
    return ("%s rollouts per hop%s, %s, margin %.2f m, %s, noise eta %.2f / sigma %.2f, "
            "observations %s" % (e["samples"], " (adaptive)" if e["adaptive"] else "", belief, e["margin_m"],
                                 r2, e["noise"]["eta_v"], e["noise"]["sigma_v"],
                                 report["observations"]))


def plot(entries, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(entries)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    colours = {"astar": "tab:red", "mdp_r1": "tab:green", "mdp_r2": "tab:blue"}
    for k, (name, report) in enumerate(entries):
        ax = axes[k // cols][k % cols]
        for key, label in ALGORITHMS:
            a = report.get(key)
            if a is None or a["runs"] == 0 or a["mean_time_s"] is None:
                continue
            rate = 100 * a["success_rate"]
            lo, hi = 100 * a["success_ci95"][0], 100 * a["success_ci95"][1]
            ax.errorbar([a["mean_time_s"]], [rate], yerr=[[max(0.0, rate - lo)], [max(0.0, hi - rate)]], fmt="o", capsize=4,
                        color=colours[key], label="%s (pred. %.0f%%)" % (label, 100 * a["predicted_success_probability"]))
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("mean mission time of successful runs (s)", fontsize=8)
        ax.set_ylabel("measured success (%), 95% CI", fontsize=8)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="lower right")
        else:
            ax.text(0.5, 0.5, "no successful mission", ha="center", va="center", transform=ax.transAxes)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def replace_section(path, text, begin, end, body):
    if begin not in text or end not in text:
        sys.exit("evaluate_tables: %s lacks %s ... %s" % (path, begin, end))
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + "\n" + body + "\n" + end + tail


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--evaluate", default=default_binary())
    parser.add_argument("--runs", type=int, default=500, help="missions per algorithm on paper_room")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--only", default="")
    parser.add_argument("--keep", default=None, help="reuse (do not run) the experiments whose name contains this")
    parser.add_argument("--no-camera", action="store_true", help="skip the camera experiment")
    args = parser.parse_args()

    os.makedirs(OUT_DIR, exist_ok=True)
    experiments = (EXPERIMENTS + BELIEF_AWARE_EXPERIMENTS + HIGH_NOISE_EXPERIMENTS +
                   ([] if args.no_camera else CAMERA_EXPERIMENTS))
    entries = []
    for name, map_name, start, goal, runs, flags in experiments:
        path = os.path.join(OUT_DIR, slug(name) + ".json")
        if not args.reuse and args.only in name and not (args.keep and args.keep in name):
            run_experiment(args.evaluate, name, map_name, start, goal, runs or args.runs, flags, args.threads)
        if not os.path.exists(path):
            print("evaluate_tables: no report for %s (%s): skipped" % (name, path), file=sys.stderr)
            continue
        with open(path) as f:
            entries.append((name, json.load(f)))

    results = results_table(entries)
    comparisons, failed = comparisons_table(entries)
    calibration = calibration_table(entries)
    settings = "\n".join("* %s: %s; %d runs per algorithm, seed %d." % (name, settings_text(r), r["runs"], r["seed"])
                         for name, r in entries)
    plot_path = os.path.join(REPO, "docs", "evaluation_success_vs_time.png")
    plot(entries, plot_path)

    body = "\n\n".join([
        "Generated by `scripts/evaluate_tables.py` from the reports in `docs/evaluation/` (do not edit by hand). "
        "Each mission: the noisy unicycle (eq. 3–4, per step), 4 Hz velocity readings, observations (eq. 5–6 with "
        "walls hiding markers, or the rendered camera + cv::aruco), the EKF (TimedEkf, prediction from the "
        "readings), the switching controller on the belief, the executive's MissionSupervisor; collisions, arrival "
        "within r and the final errors by ground truth (core/evaluation/mission_simulation.h). Rates in %; "
        "*predicted* = the plan's product of Algorithm 1's hop probabilities; *strict* = succeeded flying exactly "
        "the planned hops, each ending within r (what the MDP's model predicts); time over the successful missions; "
        "*re-att.* = mean re-attachments per mission. Settings:",
        settings, "### Results", results, "### Differences between algorithms", comparisons,
        "### Calibration: predicted against measured", calibration,
        "![success vs time](evaluation_success_vs_time.png)",
        ("Where a claim does not hold (R1's success ≥ A*'s where their paths differ; R2's mean time ≤ R1's): " +
         "; ".join(failed) + ".") if failed else
        "Every claim checked holds (R1's success ≥ A*'s where their paths differ; R2's mean time ≤ R1's)."])
    doc_path = os.path.join(REPO, "docs", "evaluation.md")
    with open(doc_path) as f:
        doc = f.read()
    with open(doc_path, "w") as f:
        f.write(replace_section(doc_path, doc, "<!-- evaluate:begin -->", "<!-- evaluate:end -->", body))
    for line in failed:
        print("evaluate_tables: " + line, file=sys.stderr)
    # The high-noise experiments probe the model's limits (turns in place are not in p): reported, not gating.
    stress = tuple(name for name, *_ in HIGH_NOISE_EXPERIMENTS)
    return 1 if any(" fails (" in line and not line.startswith(stress) for line in failed) else 0


if __name__ == "__main__":
    sys.exit(main())
