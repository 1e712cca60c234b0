#!/usr/bin/env python3
"""Sharded estimation as a cluster user runs it: `plan --shard I/4` for I = 0..3 run by GNU parallel (Debian's
`parallel`, for real), `plan --merge` of the four parts, and the merged transitions file compared byte for byte
with a one-process `plan --write-transitions` (paper_room, belief model ekf, phases flown on, m = 10). A part of
another seed or of another map is refused naming the field and the file; a missing shard is named.

Run by ctest (catkin writes the JUnit result) with --plan PATH; by hand:
/usr/bin/python3 test/unit/tools/test_sharded_estimation.py --text --plan .ws/devel/lib/uav_mdp_nav/plan
"""
import filecmp
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
MAPS = os.path.join(REPO, "maps")
PLAN = None  # --plan PATH


def estimate_flags(seed=1, map_name="paper_room"):
    return ["--map", os.path.join(MAPS, map_name + ".yaml"), "--roadmap", os.path.join(MAPS, "paper_room_roadmap.yaml"),
            "--markers", os.path.join(MAPS, "paper_room_markers.yaml"), "--belief-model", "ekf", "--ekf-hop-start",
            "fixed", "--samples", "10", "--seed", str(seed), "--threads", "1", "--no-cache", "--quiet"]


def run(args):
    return subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)


class ShardedEstimation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="test_sharded_estimation_")
        cls.whole = os.path.join(cls.dir, "whole.yaml")
        cls.one = run([PLAN] + estimate_flags() + ["--start", "0", "--goal", "15", "--algorithm", "astar",
                                                    "--write-transitions", cls.whole])
        # GNU parallel: {} is the shard index, one process per shard.
        cls.shards = run(["parallel", "--halt", "now,fail=1", "-j", "2", PLAN] + estimate_flags() +
                         ["--shard", "{}/4", "--write-transitions", os.path.join(cls.dir, "part_{}.json"),
                          ":::", "0", "1", "2", "3"])
        cls.parts = [os.path.join(cls.dir, "part_%d.json" % i) for i in range(4)]

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def merge(self, parts, out):
        return run([PLAN, "--roadmap", os.path.join(MAPS, "paper_room_roadmap.yaml"), "--merge"] + parts +
                   ["--write-transitions", out])

    def test_the_merged_parts_are_the_one_process_file_byte_for_byte(self):
        self.assertEqual(0, self.one.returncode, self.one.stderr)
        self.assertEqual(0, self.shards.returncode, self.shards.stderr)
        merged = os.path.join(self.dir, "merged.yaml")
        result = self.merge(list(reversed(self.parts)), merged)  # the order of the parts does not matter
        self.assertEqual(0, result.returncode, result.stderr)
        with open(self.whole) as f:
            text = f.read()
        self.assertIn("transitions:", text)
        self.assertIn("phase_risks:", text)
        self.assertTrue(filecmp.cmp(self.whole, merged, shallow=False), "merged file differs from one process")

    def test_a_part_of_another_seed_is_refused_naming_the_field(self):
        other = os.path.join(self.dir, "seed2_part_1.json")
        made = run([PLAN] + estimate_flags(seed=2) + ["--shard", "1/4", "--write-transitions", other])
        self.assertEqual(0, made.returncode, made.stderr)
        result = self.merge([self.parts[0], other, self.parts[2], self.parts[3]], os.path.join(self.dir, "bad.yaml"))
        self.assertEqual(2, result.returncode, result.stderr)
        self.assertIn("'estimator/seed'", result.stderr)
        self.assertIn(other, result.stderr)

    def test_a_part_of_another_map_is_refused_naming_the_field(self):
        room = os.path.join(self.dir, "room.yaml")  # the same grid, other YAML bytes
        shutil.copy(os.path.join(MAPS, "paper_room.pgm"), self.dir)
        with open(os.path.join(MAPS, "paper_room.yaml")) as f:
            text = f.read()
        with open(room, "w") as f:
            f.write(text + "# another map file\n")
        other = os.path.join(self.dir, "map_part_3.json")
        flags = estimate_flags()
        flags[flags.index("--map") + 1] = room
        made = run([PLAN] + flags + ["--shard", "3/4", "--write-transitions", other])
        self.assertEqual(0, made.returncode, made.stderr)
        result = self.merge(self.parts[:3] + [other], os.path.join(self.dir, "bad.yaml"))
        self.assertEqual(2, result.returncode, result.stderr)
        self.assertIn("'map_key'", result.stderr)

    def test_a_missing_shard_is_named(self):
        result = self.merge(self.parts[:3], os.path.join(self.dir, "bad.yaml"))
        self.assertEqual(2, result.returncode, result.stderr)
        self.assertIn("shard 3/4 is missing", result.stderr)


if __name__ == "__main__":
    if "--plan" in sys.argv:
        i = sys.argv.index("--plan")
        PLAN = sys.argv[i + 1]
        del sys.argv[i:i + 2]
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun("uav_mdp_nav", "test_sharded_estimation", "__main__")
