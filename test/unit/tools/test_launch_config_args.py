#!/usr/bin/env python3
"""Every config/*.yaml a launch file loads is a launch argument (docs/launch.md): no <rosparam load> names the
package's config/ directly, each node file is a NODE_config argument defaulting to $(arg config_dir)/NODE.yaml or the
package's file, and the launch files that include navigation.launch pass every NODE_config it has, and (the mission
ones) the camera mount, through. A launch file breaking one of these fails naming the file and the argument.

Run by ctest (catkin writes the JUnit result); by hand: /usr/bin/python3 test/unit/tools/test_launch_config_args.py --text
"""
import glob
import os
import sys
import unittest
import xml.etree.ElementTree as ElementTree

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PACKAGE_CONFIG = "$(find uav_mdp_nav)/config/"
NAVIGATION = "launch/include/navigation.launch"
CAMERA_ARGS = ("camera_x", "camera_y", "camera_yaw")


def launch_files():
    return sorted(os.path.relpath(p, REPO) for p in glob.glob(os.path.join(REPO, "launch", "**", "*.launch"),
                                                               recursive=True))


def parse(path):
    return ElementTree.parse(os.path.join(REPO, path)).getroot()


def declared_args(root):
    """name -> default (None when the argument has a value, i.e. is not settable)."""
    return {a.get("name"): a.get("default") for a in root.iter("arg") if a.get("value") is None or
            a.get("default") is not None}


def hard_wired_loads(root):
    """The <rosparam load> files that name the package's config/ directly."""
    return [r.get("file") for r in root.iter("rosparam")
            if r.get("command") == "load" and r.get("file", "").startswith(PACKAGE_CONFIG)]


def passed_to(root, included):
    """The argument names each <include> of `included` passes."""
    passed = []
    for include in root.iter("include"):
        if include.get("file", "").endswith(included) or include.get("file") == "$(arg navigation_launch)":
            passed.append({a.get("name") for a in include.findall("arg")})
    return passed


class LaunchConfigArgsTest(unittest.TestCase):
    def test_no_launch_file_loads_a_package_config_file_directly(self):
        for path in launch_files():
            self.assertEqual([], hard_wired_loads(parse(path)), "%s: load these through a NODE_config argument" % path)

    def test_every_node_file_is_an_argument_named_after_it(self):
        for path in launch_files():
            root = parse(path)
            args = declared_args(root)
            for rosparam in root.iter("rosparam"):
                source = rosparam.get("file", "")
                if rosparam.get("command") != "load" or not source.startswith("$(arg ") or "_config)" not in source:
                    continue
                name = source[len("$(arg "):-1]
                stem = name[:-len("_config")]
                self.assertIn(name, args, "%s: %s is not declared" % (path, name))
                self.assertIn(args[name], ("$(arg config_dir)/%s.yaml" % stem, PACKAGE_CONFIG + stem + ".yaml"),
                              "%s: %s defaults to %s" % (path, name, args[name]))
                self.assertTrue(os.path.exists(os.path.join(REPO, "config", stem + ".yaml")), "%s: %s" % (path, name))

    def test_the_including_files_pass_every_config_and_the_camera_mount_through(self):
        navigation_configs = {n for n in declared_args(parse(NAVIGATION)) if n.endswith("_config")}
        self.assertGreaterEqual(len(navigation_configs), 8)
        for path in ("launch/mission.launch", "launch/bebop_mission.launch", "launch/drone_host.launch",
                     "launch/ground_host.launch"):
            includes = passed_to(parse(path), "navigation.launch")
            self.assertEqual(1, len(includes), path)
            self.assertEqual(set(), navigation_configs - includes[0], "%s does not pass these through" % path)
        for path in ("launch/mission.launch", "launch/bebop_mission.launch"):
            includes = passed_to(parse(path), "navigation.launch")
            self.assertEqual(set(), set(CAMERA_ARGS) - includes[0], "%s does not pass the camera mount" % path)

    def test_a_hard_wired_file_is_found(self):
        root = ElementTree.fromstring('<launch><node pkg="p" type="t" name="n"><rosparam command="load" '
                                      'file="$(find uav_mdp_nav)/config/unicycle_sim.yaml"/></node></launch>')
        self.assertEqual(["$(find uav_mdp_nav)/config/unicycle_sim.yaml"], hard_wired_loads(root))


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun("uav_mdp_nav", "test_launch_config_args", "__main__")  # every test case of this file
