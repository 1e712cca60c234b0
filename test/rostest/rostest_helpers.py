"""Shared helpers of the rostest nodes: waiting on conditions by wall-clock deadline (sim time may run at any
speed) and reading yaw from messages."""
import math
import subprocess
import threading
import time

import roslib.packages
import rospy


def wait_for(condition, timeout_s, poll_s=0.02):
    """Polls condition() until it is truthy or timeout_s of wall time passed; returns its last value."""
    deadline = time.time() + timeout_s
    value = condition()
    while not value and time.time() < deadline and not rospy.is_shutdown():
        time.sleep(poll_s)
        value = condition()
    return value


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(angle):
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def run_node(node_type, *params):
    """Runs a node of this package with private parameters (name, value) and returns (exit code, output). It must
    exit by itself within 60 s (a node refusing to start)."""
    binary = roslib.packages.find_node("uav_mdp_nav", node_type)[0]
    # A fresh node name each run: private parameters set on the command line stay on the parameter server.
    name = "bad_%s_%s_%d" % (node_type, "_".join(p[0].replace("/", "_") for p in params),
                              int(time.time() * 1000) % 100000)
    args = [binary, "__name:=" + name] + ["_%s:=%s" % p for p in params]
    done = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60)
    return done.returncode, done.stdout.decode(errors="replace")


def start_node_briefly(node_type, until, *params, timeout_s=30.0):
    """Starts a node of this package with private parameters (name, value), reads its output until a line contains
    `until` (or timeout_s passes), stops it and returns the output so far."""
    binary = roslib.packages.find_node("uav_mdp_nav", node_type)[0]
    name = "brief_%s_%d" % (node_type, int(time.time() * 1000) % 100000)
    args = [binary, "__name:=" + name] + ["_%s:=%s" % p for p in params]
    process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    output = []
    reader = threading.Thread(target=lambda: output.extend(iter(process.stdout.readline, b"")), daemon=True)
    reader.start()
    deadline = time.time() + timeout_s
    while time.time() < deadline and not any(until.encode() in line for line in list(output)):
        time.sleep(0.1)
    process.terminate()
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    reader.join(timeout=5)
    return b"".join(output).decode(errors="replace")


def target_pose(x, y, theta, frame="map"):
    """A geometry_msgs/PoseStamped target at (x, y) with heading theta, stamped now."""
    from geometry_msgs.msg import PoseStamped

    target = PoseStamped()
    target.header.frame_id = frame
    target.header.stamp = rospy.Time.now()
    target.pose.position.x = x
    target.pose.position.y = y
    target.pose.orientation.z = math.sin(theta / 2.0)
    target.pose.orientation.w = math.cos(theta / 2.0)
    return target


def node_pid(name, caller="/rostest"):
    """A running node's pid, by the ROS master's lookupNode and the node's own getPid (XML-RPC)."""
    import os
    import xmlrpc.client

    code, _, api = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).lookupNode(caller, name)
    assert code == 1, "the master does not know %s" % name
    code, _, pid = xmlrpc.client.ServerProxy(api).getPid(caller)
    assert code == 1, "no pid from %s" % name
    return pid


def paced(rate_hz, keep_going):
    """Yields 0, 1, 2, ... at rate_hz of wall time while keep_going() (a flood's loop; it catches up after a stall)."""
    next_time = time.time()
    n = 0
    while keep_going() and not rospy.is_shutdown():
        yield n
        n += 1
        next_time += 1.0 / rate_hz
        delay = next_time - time.time()
        if delay > 0:
            time.sleep(delay)
