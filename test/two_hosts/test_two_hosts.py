#!/usr/bin/env python3
"""Two hosts, as the paper flew it: the drone's host and the ground station's in two network namespaces joined by a
veth pair, one master (on the ground station), ROS_IP pinned on each side (docs/two_hosts.md).

* ground namespace: roscore, `roslaunch uav_mdp_nav ground_host.launch` (roadmap builder, planner, executive with
  its heartbeat, a mission client flying paper_room 0 -> 6 with ideal observations on sim time);
* drone namespace: `roslaunch uav_mdp_nav drone_host.launch` (unicycle_sim, EKF, controller, cmd_vel_watchdog) and
  this file's monitor (--monitor), a rospy node that records the drone's /ground_truth/odom by the drone's sim
  clock, drops the link mid-hop (`ip link set <veth> down` for DROP_WALL_S of wall time) and brings it back.

Each host's ROS address sits on its loopback with a route over the veth to the other's: the drop takes the route
away, as a WiFi link lost out of range does, while each host's own nodes keep talking to each other.

Asserts: the drone was moving when the link dropped and stood still from heartbeat_timeout_s (+ slack) after the
drop until the link returned (by the drone's sim time); the mission then ended, arrived or aborted with its outcome
named, within END_WITHIN_SIM_S of sim time after the link returned. The namespaces are removed in every case.
Needs root (ip netns); skipped otherwise. Run: python3 test/two_hosts/test_two_hosts.py (with the workspace's
setup.bash sourced); --gtest_output=xml:FILE writes a JUnit result (rosunit), as the other script tests do."""
import argparse
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

HEARTBEAT_TIMEOUT_S = 0.5  # config/cmd_vel_watchdog.yaml
STOP_SLACK_S = 0.5  # sim time for the last heartbeat in flight, the stop timer and the simulator's step
DROP_WALL_S = 3.0
STILL_WINDOW_S = 0.5  # the drone is still when it moves less than STILL_M in any window this long: a third of its
STILL_M = 0.05  # cruise (0.3-0.4 m/s), three times the simulator's motion noise at rest (about 0.015 m)
MOVING_MPS = 0.05
END_WITHIN_SIM_S = 150.0  # a resumption may hold, turn in place and re-attach (min_hop_timeout_s 30 s)
WALL_GUARD_S = 900.0  # the whole run; the mission itself runs on sim time
MISSION_ARGS = ["goal:=6", "goal_theta:=nan", "samples:=40", "use_cache:=false", "algorithm:=mdp_r1"]
DRONE_ARGS = ["start:=0", "ideal_observations:=true", "real_time_factor:=2.0"]


def run(*command):
    subprocess.run(command, check=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


class Link:
    """Two namespaces named after this process, a veth pair between them, a /32 host address on each loopback."""

    def __init__(self):
        n = os.getpid() % 250 + 1
        tag = "%d" % os.getpid()
        self.ground, self.drone = "uav_ground_" + tag, "uav_drone_" + tag
        self.ground_veth, self.drone_veth = "uvg" + tag, "uvd" + tag
        self.ground_link, self.drone_link = "10.230.%d.1" % n, "10.230.%d.2" % n
        self.ground_ip, self.drone_ip = "10.231.%d.1" % n, "10.232.%d.1" % n

    def create(self):
        run("ip", "netns", "add", self.ground)
        run("ip", "netns", "add", self.drone)
        run("ip", "link", "add", self.ground_veth, "netns", self.ground, "type", "veth", "peer", "name",
            self.drone_veth, "netns", self.drone)
        for ns, veth, link, host in ((self.ground, self.ground_veth, self.ground_link, self.ground_ip),
                                     (self.drone, self.drone_veth, self.drone_link, self.drone_ip)):
            run("ip", "-n", ns, "link", "set", "lo", "up")
            run("ip", "-n", ns, "addr", "add", host + "/32", "dev", "lo")
            run("ip", "-n", ns, "addr", "add", link + "/30", "dev", veth)
            run("ip", "-n", ns, "link", "set", veth, "up")
        self.route()

    def route(self):
        """The routes to the other host's address (a device going down drops the routes through it)."""
        run("ip", "-n", self.ground, "route", "replace", self.drone_ip + "/32", "via", self.drone_link)
        run("ip", "-n", self.drone, "route", "replace", self.ground_ip + "/32", "via", self.ground_link)

    def down(self):
        run("ip", "-n", self.drone, "link", "set", self.drone_veth, "down")

    def up(self):
        run("ip", "-n", self.drone, "link", "set", self.drone_veth, "up")
        self.route()

    def remove(self):
        for ns in (self.ground, self.drone):
            subprocess.run(["ip", "netns", "del", ns], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def exists(self):
        listed = subprocess.run(["ip", "netns", "list"], stdout=subprocess.PIPE, universal_newlines=True).stdout
        return any(line.split()[0] in (self.ground, self.drone) for line in listed.splitlines() if line.strip())


class Host:
    """The processes started in one namespace, each in a session of its own (stopped with its children)."""

    def __init__(self, ns, ip, master_ip, home):
        self.ns, self.env = ns, dict(os.environ)
        self.env.pop("ROS_HOSTNAME", None)  # it would win over ROS_IP
        self.env.update(ROS_IP=ip, ROS_MASTER_URI="http://%s:11311" % master_ip, ROS_HOME=home,
                        ROS_LOG_DIR=os.path.join(home, "log"))
        self.home, self.processes = home, []

    def start(self, name, *command):
        out = open(os.path.join(self.home, name + ".out"), "w")
        process = subprocess.Popen(["ip", "netns", "exec", self.ns] + list(command), env=self.env, stdout=out,
                                   stderr=subprocess.STDOUT, start_new_session=True)
        self.processes.append((name, process, out))
        return process

    def stop(self):
        for _, process, _ in reversed(self.processes):
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGINT)
        deadline = time.time() + 20.0
        for _, process, out in reversed(self.processes):
            try:
                process.wait(timeout=max(0.1, deadline - time.time()))
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
            out.close()

    def tail(self, name, lines=40):
        with open(os.path.join(self.home, name + ".out"), errors="replace") as f:
            return "".join(f.readlines()[-lines:])


def speeds_ok(odom, since_s, until_s):
    """The largest distance (m) the drone moved within STILL_WINDOW_S of sim time in [since_s, until_s]."""
    samples = [o for o in odom if since_s <= o[0] <= until_s]
    worst, j = 0.0, 0
    for i, (t, x, y) in enumerate(samples):
        while samples[j][0] < t - STILL_WINDOW_S:
            j += 1
        for tj, xj, yj in samples[j:i]:
            worst = max(worst, math.hypot(x - xj, y - yj))
    return worst, len(samples)


class TwoHostsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if os.geteuid() != 0 or shutil.which("ip") is None:
            raise unittest.SkipTest("needs root and iproute2 (ip netns)")
        # A SIGTERM (a test runner's timeout) unwinds through the finally below, so the namespaces go too.
        signal.signal(signal.SIGTERM, lambda *_: sys.exit("test_two_hosts: terminated"))
        cls.tmp = tempfile.mkdtemp(prefix="uav_two_hosts_")
        cls.link = Link()
        cls.hosts = []
        cls.result, cls.summary = None, None
        try:
            cls.fly()
        finally:
            cls.cleanup()
        if cls.summary is not None and cls.result is not None and "end_sim_s" in cls.result:
            shutil.rmtree(cls.tmp, ignore_errors=True)  # kept for a look when the run failed

    @classmethod
    def cleanup(cls):
        for host in reversed(cls.hosts):
            host.stop()
        cls.link.remove()

    @classmethod
    def fly(cls):
        link = cls.link
        link.create()
        ground_home, drone_home = os.path.join(cls.tmp, "ground"), os.path.join(cls.tmp, "drone")
        os.makedirs(ground_home)
        os.makedirs(drone_home)
        ground = Host(link.ground, link.ground_ip, link.ground_ip, ground_home)
        drone = Host(link.drone, link.drone_ip, link.ground_ip, drone_home)
        cls.hosts = [ground, drone]
        cls.ground, cls.drone = ground, drone
        summary_file = os.path.join(cls.tmp, "summary.txt")
        result_file = os.path.join(cls.tmp, "monitor.json")
        ground.start("roscore", "roscore", "-p", "11311")
        drone.start("drone_host", "roslaunch", "--wait", "uav_mdp_nav", "drone_host.launch", *DRONE_ARGS)
        ground.start("ground_host", "roslaunch", "--wait", "uav_mdp_nav", "ground_host.launch",
                     "summary_file:=" + summary_file, "result_timeout_s:=%.0f" % WALL_GUARD_S, *MISSION_ARGS)
        monitor = drone.start("monitor", sys.executable, os.path.abspath(__file__), "--monitor", result_file,
                              "--summary", summary_file, "--drone-ns", link.drone, "--drone-veth", link.drone_veth,
                              "--routes", json.dumps(cls.route_commands()))
        try:
            monitor.wait(timeout=WALL_GUARD_S)
        except subprocess.TimeoutExpired:
            pass
        if os.path.exists(result_file):
            with open(result_file) as f:
                cls.result = json.load(f)
        if os.path.exists(summary_file):
            with open(summary_file) as f:
                cls.summary = f.read().strip()
        cls.logs = "\n".join("---- %s\n%s" % (name, host.tail(name)) for host in (ground, drone)
                             for name, _, _ in host.processes)

    @classmethod
    def route_commands(cls):
        link = cls.link
        return [["ip", "-n", link.drone, "route", "replace", link.ground_ip + "/32", "via", link.ground_link],
                ["ip", "-n", link.ground, "route", "replace", link.drone_ip + "/32", "via", link.drone_link]]

    def test_1_the_namespaces_are_gone(self):
        self.assertFalse(self.link.exists())

    def test_2_the_drone_stops_within_the_timeout_of_the_drop(self):
        r = self.result
        self.assertIsNotNone(r, self.logs)
        self.assertIn("drop_sim_s", r, r.get("error", "") + self.logs)
        odom = r["odom"]
        moving, _ = speeds_ok(odom, r["drop_sim_s"] - 1.0, r["drop_sim_s"])
        self.assertGreater(moving, MOVING_MPS * STILL_WINDOW_S, "the drone was not moving when the link dropped")
        still_from = r["drop_sim_s"] + HEARTBEAT_TIMEOUT_S + STOP_SLACK_S
        self.assertGreater(r["up_sim_s"] - still_from, 1.0, "the drop was too short in sim time: %s" % r)
        print("two hosts: phases (sim s) %s" % r["phases"])
        moved, samples = speeds_ok(odom, still_from, r["up_sim_s"])
        print("two hosts: drop at %.2f s sim, link back at %.2f s; from %.2f s the drone moved at most %.4f m in "
              "%.1f s windows (%d truth samples)" % (r["drop_sim_s"], r["up_sim_s"], still_from, moved,
                                                    STILL_WINDOW_S, samples))
        self.assertGreater(samples, 20)
        self.assertLess(moved, STILL_M)
        # What the drone was told (the watchdog's cmd_vel on the drone host): zero from the timeout on, exactly.
        held = [c for c in r["commands"] if still_from <= c[0] <= r["up_sim_s"]]
        self.assertGreater(len(held), 20)
        self.assertEqual([c for c in held if c[1:] != [0.0, 0.0]], [])
        last_moving = max((c[0] for c in r["commands"] if r["drop_sim_s"] <= c[0] <= r["up_sim_s"] and
                           c[1:] != [0.0, 0.0]), default=r["drop_sim_s"])
        print("two hosts: the last non-zero cmd_vel %.2f s of sim time after the drop" % (last_moving -
                                                                                         r["drop_sim_s"]))

    def test_3_the_mission_ends_cleanly_after_the_link_returns(self):
        self.assertIsNotNone(self.summary, "no mission summary\n" + self.logs)
        print("two hosts: " + self.summary)
        match = re.match(r"^mission: ([A-Z_]+) \((\d+)\)", self.summary)
        self.assertIsNotNone(match, self.summary)
        self.assertNotIn(match.group(1), ("INTERNAL_ERROR", "TIMEOUT", "FAILURE"), self.summary)
        r = self.result
        self.assertIsNotNone(r, self.logs)
        self.assertIn("end_sim_s", r, r.get("error", "") + self.logs)
        print("two hosts: the mission ended %.1f s of sim time after the link returned" % (r["end_sim_s"] -
                                                                                            r["up_sim_s"]))
        self.assertLess(r["end_sim_s"] - r["up_sim_s"], END_WITHIN_SIM_S)
        if match.group(1) == "SUCCESS":
            moved, _ = speeds_ok(r["odom"], r["up_sim_s"], r["end_sim_s"])
            self.assertGreater(moved, STILL_M, "arrived without moving after the link returned")


# ---------------------------------------------------------------------------------------------- the monitor
def monitor(args):
    """Inside the drone's namespace: record the truth, drop the link mid-hop, restore it, wait for the summary."""
    import rospy
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from uav_mdp_nav.msg import MissionStatus

    rospy.init_node("two_hosts_monitor")
    lock = threading.Lock()
    odom, phases, commands = [], [], []

    def on_odom(msg):
        with lock:
            odom.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x, msg.pose.pose.position.y))

    def sim_now():
        """The drone's sim time: the latest truth stamp (this node may have started before /use_sim_time was set)."""
        with lock:
            return odom[-1][0] if odom else float("nan")

    def on_status(msg):
        now = sim_now()
        with lock:
            if not phases or phases[-1][1] != msg.phase_name:
                phases.append((now, msg.phase_name))

    def on_command(msg):
        now = sim_now()
        with lock:
            commands.append((now, msg.linear.x, msg.angular.z))

    rospy.Subscriber("/ground_truth/odom", Odometry, on_odom, queue_size=200)
    rospy.Subscriber("/cmd_vel", Twist, on_command, queue_size=200)
    rospy.Subscriber("/mission/status", MissionStatus, on_status, queue_size=10)
    result = {}

    def write(error=None):
        with lock:
            result.update(odom=list(odom), phases=list(phases), commands=list(commands))
        if error:
            result["error"] = error
        with open(args.monitor, "w") as f:
            json.dump(result, f)

    def hopping_and_moving():
        with lock:
            if not phases or phases[-1][1] != "HOPPING" or not odom:
                return False
            now = odom[-1][0]
            moved, _ = speeds_ok(odom, now - 1.0, now)
            return moved > 2.0 * MOVING_MPS * STILL_WINDOW_S

    deadline = time.time() + WALL_GUARD_S - 120.0
    while not hopping_and_moving():
        if time.time() > deadline or rospy.is_shutdown() or os.path.exists(args.summary):
            return write("never saw the drone moving in HOPPING (phases %s)" % phases)
        time.sleep(0.05)
    result["drop_sim_s"] = sim_now()
    subprocess.run(["ip", "-n", args.drone_ns, "link", "set", args.drone_veth, "down"], check=True)
    time.sleep(DROP_WALL_S)
    result["up_sim_s"] = sim_now()
    subprocess.run(["ip", "-n", args.drone_ns, "link", "set", args.drone_veth, "up"], check=True)
    for command in json.loads(args.routes):
        subprocess.run(command, check=True)
    while not os.path.exists(args.summary):
        if time.time() > deadline or rospy.is_shutdown():
            return write("no mission summary after the link returned")
        time.sleep(0.05)
    result["end_sim_s"] = sim_now()
    time.sleep(0.5)
    return write()


def main():
    if "--monitor" in sys.argv:
        parser = argparse.ArgumentParser(description="the drone-side monitor of " + __file__)
        parser.add_argument("--monitor", required=True, help="write the recording (JSON) here")
        parser.add_argument("--summary", required=True, help="the mission client's summary file")
        parser.add_argument("--drone-ns", required=True)
        parser.add_argument("--drone-veth", required=True)
        parser.add_argument("--routes", required=True, help="JSON list of the commands that restore the routes")
        monitor(parser.parse_args())
    elif any(a.startswith("--gtest_output") for a in sys.argv):
        import rosunit

        rosunit.unitrun("uav_mdp_nav", "test_two_hosts", TwoHostsTest)  # writes the JUnit file of --gtest_output
    else:
        unittest.main(verbosity=2)


if __name__ == "__main__":
    main()
