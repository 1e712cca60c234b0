#!/usr/bin/env python3
"""The install space on its own: everything below runs in a clean environment that sources only the workspace's
install setup.bash (no devel space, no source tree on any path), so each test run checks the install rules.

* the package's install prefix holds files, not symlinks; both libraries are there and the tools load them from it
  (`plan --help`);
* `rospack find uav_mdp_nav` is the installed share directory, and every shipped launch file resolves there with
  roslaunch's own loader: each rosparam / include / path argument names an installed file and each node of the
  package is an installed executable;
* a short ideal-observation mission (launch/mission.launch, paper_room, state 0 -> 6, on sim time) arrives, with every
  node of the package started from the install prefix's lib/uav_mdp_nav (roslaunch's log of each process's
  command line).

Run by ctest with --install-prefix PATH (CMAKE_INSTALL_PREFIX: colcon's install/uav_mdp_nav or catkin's install/);
by hand: /usr/bin/python3 test/install/test_install_space.py --text --install-prefix .ws/install/uav_mdp_nav
"""
import glob
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGE = "uav_mdp_nav"
INSTALL_PREFIX = None  # --install-prefix PATH
# Each shipped launch file with the arguments that switch on its optional parts (and the required ones).
LAUNCH_ARGUMENTS = {
    "mission.launch": ["goal:=6", "rviz:=true", "record:=true"],
    "replay.launch": ["bag:=/nonexistent/mission.bag"],
    "localization.launch": ["record:=true"],
    "waypoints.launch": ["record:=true"],
    "bebop_mission.launch": ["rviz:=true", "record:=true"],
}
MISSION_ARGUMENTS = ["start:=0", "goal:=6", "goal_theta:=nan", "ideal_observations:=true", "samples:=40",
                     "use_cache:=false", "real_time_factor:=2.0", "result_timeout_s:=400.0"]
MISSION_TIMEOUT_S = 600.0  # wall-time guard of the whole launch; the mission itself runs on sim time


def setup_bash(prefix):
    """The setup.bash that brings the install prefix in: the prefix's own (catkin_make install) or its workspace's
    (colcon's isolated install/<package>)."""
    for candidate in (os.path.join(prefix, "setup.bash"), os.path.join(os.path.dirname(prefix), "setup.bash")):
        if os.path.isfile(candidate):
            return candidate
    raise FileNotFoundError("no setup.bash in %s or its parent: build and install first (scripts/setup.sh, or "
                            "catkin_make install)" % prefix)


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def run_installed(prefix, command, home, timeout_s=120.0, extra_env=None):
    """Runs a shell command with only the install space's setup.bash sourced; returns the CompletedProcess."""
    env = {"PATH": "/usr/bin:/bin", "HOME": home, "ROS_HOME": os.path.join(home, "ros"),
           "ROS_LOG_DIR": os.path.join(home, "log"), "LANG": "C.UTF-8"}
    env.update(extra_env or {})
    script = "source %s && %s" % (setup_bash(prefix), command)
    # A session of its own, so that a timeout ends roslaunch and every node it started, not only the shell.
    process = subprocess.Popen(["/bin/bash", "-c", script], env=env, cwd=home, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, universal_newlines=True, start_new_session=True)
    try:
        output, _ = process.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGINT)
        try:
            output, _ = process.communicate(timeout=30.0)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            output, _ = process.communicate()
        output += "\n(timed out after %.0f s: %s)" % (timeout_s, command)
    return subprocess.CompletedProcess(process.args, process.returncode, output)


def resolve_launch_file(path, arguments):
    """roslaunch's loader on one launch file (run inside the installed environment, see --resolve): every node with
    the executables roslaunch would start, and every string (parameter value, node argument) naming a file."""
    import roslaunch.config
    import roslib.packages
    import rospkg

    rospack = rospkg.RosPack()
    config = roslaunch.config.load_config_default([(path, arguments)], None, verbose=False)
    nodes = []
    for node in config.nodes + config.tests:
        nodes.append({"name": node.name, "package": node.package, "type": node.type,
                      "executables": roslib.packages.find_node(node.package, node.type, rospack) or []})
    paths = [token for node in config.nodes for token in (node.args or "").split() if token.startswith("/")]
    paths += [value for value in (p.value for p in config.params.values())
              if isinstance(value, str) and value.startswith("/") and "\n" not in value]
    return {"nodes": nodes, "paths": sorted(set(paths))}


def symlinks_under(directory):
    found = []
    for root, dirs, files in os.walk(directory):
        found += [os.path.join(root, name) for name in dirs + files if os.path.islink(os.path.join(root, name))]
    return found


class InstallSpaceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not INSTALL_PREFIX:
            raise ValueError("--install-prefix PATH is required")
        cls.prefix = os.path.realpath(INSTALL_PREFIX)
        cls.share = os.path.join(cls.prefix, "share", PACKAGE)
        cls.lib = os.path.join(cls.prefix, "lib", PACKAGE)
        cls.home = tempfile.mkdtemp(prefix="uav_mdp_nav_install_test_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.home, ignore_errors=True)

    def run_installed(self, command, **kwargs):
        return run_installed(self.prefix, command, self.home, **kwargs)

    def test_the_install_prefix_holds_files_not_symlinks(self):
        self.assertTrue(os.path.isdir(self.share), "%s is missing: the package is not installed" % self.share)
        for directory in (self.share, self.lib, os.path.join(self.prefix, "include", PACKAGE)):
            self.assertEqual([], symlinks_under(directory))

    def test_both_libraries_are_installed_and_the_tools_load_them(self):
        for library in ("libuav_mdp_nav_core.so", "libuav_mdp_nav_ros.so"):
            self.assertTrue(os.path.isfile(os.path.join(self.prefix, "lib", library)), library)
        plan = self.run_installed("%s/plan --help && ldd %s/plan" % (self.lib, self.lib))
        self.assertEqual(0, plan.returncode, plan.stdout)
        self.assertIn("--roadmap", plan.stdout)
        core = re.search(r"libuav_mdp_nav_core\.so => (\S+)", plan.stdout)
        self.assertIsNotNone(core, plan.stdout)
        self.assertEqual(os.path.join(self.prefix, "lib", "libuav_mdp_nav_core.so"), os.path.realpath(core.group(1)))

    def test_the_shipped_files_are_installed(self):
        for folder in ("launch", "config", "maps", "rviz"):
            shipped = sorted(os.path.relpath(p, REPO) for p in glob.glob(os.path.join(REPO, folder, "**", "*"),
                                                                          recursive=True) if os.path.isfile(p))
            installed = sorted(os.path.relpath(p, self.share) for p in glob.glob(
                os.path.join(self.share, folder, "**", "*"), recursive=True) if os.path.isfile(p))
            self.assertEqual(shipped, installed)
        for script in ("mission_client.py", "bag_latched_publisher.py", "play_bag.py", "plot_mission.py",
                       "static_transform.py"):
            self.assertTrue(os.access(os.path.join(self.lib, script), os.X_OK), script)

    def test_rospack_finds_the_installed_package(self):
        found = self.run_installed("rospack find %s" % PACKAGE)
        self.assertEqual(0, found.returncode, found.stdout)
        self.assertEqual(self.share, os.path.realpath(found.stdout.strip()))

    def test_every_launch_file_resolves_in_the_install_space(self):
        launch_files = sorted(glob.glob(os.path.join(self.share, "launch", "*.launch")))
        self.assertGreaterEqual(len(launch_files), 6)
        for launch_file in launch_files:
            arguments = LAUNCH_ARGUMENTS.get(os.path.basename(launch_file), [])
            with self.subTest(launch_file=os.path.basename(launch_file)):
                resolved = self.run_installed("/usr/bin/python3 %s --resolve %s %s" % (
                    os.path.abspath(__file__), launch_file, " ".join(arguments)))
                self.assertEqual(0, resolved.returncode, resolved.stdout)
                report = json.loads(resolved.stdout.strip().splitlines()[-1])
                ours = [n for n in report["nodes"] if n["package"] == PACKAGE]
                self.assertGreater(len(ours), 0)
                for node in ours:
                    self.assertEqual([os.path.join(self.lib, node["type"])],
                                     [os.path.realpath(e) for e in node["executables"]], node["name"])
                for path in report["paths"]:
                    if path.startswith(self.share) or path.startswith(REPO):
                        self.assertTrue(path.startswith(self.share), "%s points into the source tree" % path)
                        self.assertTrue(os.path.exists(path), "%s is not installed" % path)

    def test_a_short_ideal_observation_mission_arrives_from_the_install_space(self):
        summary = os.path.join(self.home, "mission_summary.txt")
        port = free_port()
        mission = self.run_installed(
            "roslaunch --port %d %s mission.launch %s summary_file:=%s" % (
                port, PACKAGE, " ".join(MISSION_ARGUMENTS), summary),
            timeout_s=MISSION_TIMEOUT_S, extra_env={"ROS_MASTER_URI": "http://localhost:%d" % port})
        self.assertTrue(os.path.isfile(summary), mission.stdout[-4000:])
        with open(summary, encoding="utf-8") as f:
            line = f.read()
        self.assertRegex(line, r"^mission: SUCCESS .*to state 6\b", mission.stdout[-4000:])
        started = {}  # roslaunch's process name -> the executable it ran
        for log in glob.glob(os.path.join(self.home, "log", "**", "roslaunch-*.log"), recursive=True):
            with open(log, encoding="utf-8", errors="replace") as f:
                for name, args in re.findall(r"process\[([^\]]+)\]: start w/ args \[(.*)\]$", f.read(), re.MULTILINE):
                    executable = re.search(r"'([^']+)'", args).group(1)  # the master's is a bare name
                    started[name] = os.path.realpath(executable) if os.path.isabs(executable) else executable
        for node in ("unicycle_sim", "ekf_localization", "roadmap_builder", "mdp_planner", "switching_controller",
                     "mission_executive", "mission_client"):
            self.assertTrue(any(name.startswith(node + "-") for name in started),
                            "%s not started: %s" % (node, started))
        ours = {name: exe for name, exe in started.items()
                if exe.startswith(REPO + os.sep) or os.path.basename(os.path.dirname(exe)) == PACKAGE}
        self.assertGreaterEqual(len(ours), 7, started)
        for name, executable in ours.items():
            self.assertEqual(self.lib, os.path.dirname(executable), name)

def main():
    global INSTALL_PREFIX
    if "--resolve" in sys.argv:
        index = sys.argv.index("--resolve")
        print(json.dumps(resolve_launch_file(sys.argv[index + 1], sys.argv[index + 2:])))
        return
    if "--install-prefix" in sys.argv:
        index = sys.argv.index("--install-prefix")
        INSTALL_PREFIX = sys.argv[index + 1]
        del sys.argv[index:index + 2]
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun(PACKAGE, "test_install_space", "__main__")  # every test case of this file


if __name__ == "__main__":
    main()
