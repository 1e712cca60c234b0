#!/usr/bin/env python3
"""The calibration study's short version (scripts/calibration_study.py --quick: paper_room, 2 pairs, 20 missions
per plan, noise default and high) as a user runs it, and its JSON checked for consistency: every plan's counts add
up (successes and failures by phase make the runs), the Wilson intervals contain the measured rates, the inside
flag and the summary agree with the rows, the pairs are >= 3 roadmap hops apart, the same seed draws the same pairs
and another seed others; bad input (an unknown noise level, a missing map) exits 2 naming the flag.

Run by ctest (catkin writes the JUnit result) with --evaluate PATH; by hand:
/usr/bin/python3 test/unit/tools/test_calibration_study.py --text [--evaluate PATH]
"""
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCRIPT = os.path.join(REPO, "scripts", "calibration_study.py")
EVALUATE = None  # --evaluate PATH, else the script finds the binary built under .ws


def load_script():
    spec = importlib.util.spec_from_file_location("calibration_study", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def run_script(*args):
    command = [sys.executable, SCRIPT] + list(args) + (["--evaluate", EVALUATE] if EVALUATE else [])
    return subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)


def hops_apart(roadmap_path, start, goal):
    """Breadth-first hop count over the roadmap's edges, written here independently of the script."""
    import yaml

    with open(roadmap_path) as f:
        data = yaml.safe_load(f)
    neighbours = {}
    for e in data["edges"]:
        neighbours.setdefault(e["from"], set()).add(e["to"])
        neighbours.setdefault(e["to"], set()).add(e["from"])
    seen, frontier, hops = {start}, [start], 0
    while frontier:
        if goal in frontier:
            return hops
        frontier = [n for s in frontier for n in neighbours.get(s, ()) if n not in seen and not seen.add(n)]
        hops += 1
    return None


class QuickStudy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="test_calibration_study_")
        cls.proc = run_script("--quick", "--out-dir", cls.dir, "--cache-dir", os.path.join(cls.dir, "cache"),
                             "--docs", os.path.join(cls.dir, "calibration.md"))
        path = os.path.join(cls.dir, "calibration_study.json")
        cls.study = None
        if os.path.isfile(path):
            with open(path) as f:
                cls.study = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def setUp(self):
        self.assertEqual(0, self.proc.returncode, self.proc.stderr)
        self.assertIsNotNone(self.study)

    def test_every_plan_counts_add_up(self):
        plans = self.study["plans"]
        # 2 pairs x 2 noise levels x 3 algorithms, each flown or said why not.
        self.assertEqual(12, len(plans))
        flown = [p for p in plans if p["flown"]]
        self.assertGreater(len(flown), 0)
        for p in flown:
            self.assertEqual(20, p["runs"])
            self.assertLessEqual(0, p["successes"])
            self.assertLessEqual(p["successes"], p["runs"])
            self.assertEqual(p["runs"] - p["successes"], sum(p["failures_by_phase"].values()), p)
            self.assertAlmostEqual(p["successes"] / p["runs"], p["measured"])
            low, high = p["ci95"]
            self.assertLessEqual(low, p["measured"] + 1e-12)
            self.assertGreaterEqual(high, p["measured"] - 1e-12)
            self.assertEqual(low <= p["predicted"] <= high, p["inside"])
            self.assertAlmostEqual(abs(p["predicted"] - p["measured"]), p["abs_error"])
            self.assertEqual(p["pair"][0], p["path"][0])
            self.assertEqual(p["pair"][1], p["path"][-1])
        for p in plans:
            if not p["flown"]:
                self.assertTrue(p["message"], p)

    def test_the_summary_agrees_with_the_rows(self):
        for c in self.study["summary"]["calibration"]:
            rows = [p for p in self.study["plans"]
                    if p["flown"] and p["noise"] == c["noise"] and p["observations"] == c["observations"]]
            self.assertEqual(len(rows), c["plans"])
            self.assertEqual(sum(p["inside"] for p in rows), c["inside"])
            self.assertAlmostEqual(max(p["abs_error"] for p in rows), c["max_abs_error"])
            self.assertLessEqual(c["mean_abs_error"], c["max_abs_error"] + 1e-12)
        for f in self.study["summary"]["failures_by_phase"]:
            rows = [p for p in self.study["plans"] if p["flown"] and p["noise"] == f["noise"] and
                    p["algorithm"] == f["algorithm"] and p["observations"] == f["observations"]]
            self.assertEqual(sum(p["runs"] - p["successes"] for p in rows), sum(f["failures"].values()))
        for d in self.study["summary"]["r1_vs_astar"]:
            self.assertLessEqual(d["ci95"][0], d["difference"] + 1e-12)
            self.assertGreaterEqual(d["ci95"][1], d["difference"] - 1e-12)

    def test_pairs_are_three_hops_apart_and_drawn_by_the_seed(self):
        roadmap = os.path.join(REPO, "maps", "paper_room_roadmap.yaml")
        pairs = self.study["pairs"]["paper_room"]
        self.assertEqual(2, len(pairs))
        for p in pairs:
            self.assertGreaterEqual(hops_apart(roadmap, p["start"], p["goal"]), 3, p)
            self.assertEqual(hops_apart(roadmap, p["start"], p["goal"]), p["hops"], p)
        script = load_script()
        seed = self.study["meta"]["seed"]
        again = script.draw_pairs("paper_room", roadmap, 2, 3, seed)
        self.assertEqual(pairs, again)
        ten = [(p["start"], p["goal"]) for p in script.draw_pairs("paper_room", roadmap, 10, 3, seed)]
        other = [(p["start"], p["goal"]) for p in script.draw_pairs("paper_room", roadmap, 10, 3, seed + 1)]
        self.assertNotEqual(ten, other)
        self.assertEqual(len(set(ten)), 10)

    def test_the_plots_and_the_page_are_written(self):
        for name in ("calibration_reliability.png", "calibration_success_vs_noise.png", "calibration.md"):
            path = os.path.join(self.dir, name)
            self.assertTrue(os.path.isfile(path) and os.path.getsize(path) > 0, name)
        with open(os.path.join(self.dir, "calibration.md")) as f:
            page = f.read()
        self.assertIn("| ideal_eq5_eq6 | high |", page)


class BadInput(unittest.TestCase):
    def expect_error(self, run, text):
        self.assertEqual(2, run.returncode, run.stderr)
        self.assertIn(text, run.stderr)

    def test_an_unknown_noise_level_is_named(self):
        self.expect_error(run_script("--noise", "default,extreme", "--no-docs"), "--noise: unknown noise level 'extreme'")

    def test_a_missing_map_is_named(self):
        out = tempfile.mkdtemp(prefix="test_calibration_study_bad_")
        try:
            self.expect_error(run_script("--maps", "atlantis", "--out-dir", out, "--no-docs"), "--maps: 'maps/atlantis.yaml'")
            self.expect_error(run_script("--reuse", "--out-dir", out, "--no-docs"), "--reuse")
        finally:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    if "--evaluate" in sys.argv:
        i = sys.argv.index("--evaluate")
        EVALUATE = sys.argv[i + 1]
        del sys.argv[i:i + 2]
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun("uav_mdp_nav", "test_calibration_study", "__main__")
