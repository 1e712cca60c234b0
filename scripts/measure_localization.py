#!/usr/bin/env python3
"""Measures a running localization graph (launch/localization.launch): CPU of each node (from /proc, over the
measurement window), the observation latency (receipt time - image stamp, sim time) and the belief and observation
rates. Usage: scripts/measure_localization.py [--duration-s 60] [--nodes unicycle_sim aruco_detector ekf_localization]
Prints one JSON object."""
import argparse
import json
import os
import time
import xmlrpc.client

import rosgraph
import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from uav_mdp_nav.msg import MarkerObservationArray


def node_pid(name):
    master = rosgraph.Master("/measure_localization")
    uri = master.lookupNode(name)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/measure_localization")
    return pid if code == 1 else None


def cpu_seconds(pid):
    """User + system CPU time of a process and all its threads, s."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--duration-s", type=float, default=60.0, help="wall time to measure over")
    parser.add_argument("--nodes", nargs="+", default=["unicycle_sim", "aruco_detector", "ekf_localization"])
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node("measure_localization")
    latencies, beliefs, frames = [], [0], [0]

    def on_observations(msg):
        latencies.append((rospy.Time.now() - msg.header.stamp).to_sec())
        frames[0] += 1

    def on_belief(_):
        beliefs[0] += 1

    rospy.Subscriber("/markers/observations", MarkerObservationArray, on_observations, queue_size=100)
    rospy.Subscriber("/belief", PoseWithCovarianceStamped, on_belief, queue_size=100)
    pids = {name: node_pid("/" + name) for name in args.nodes}
    start_cpu = {name: cpu_seconds(pid) for name, pid in pids.items() if pid}
    start_wall, start_sim = time.time(), rospy.Time.now().to_sec()
    time.sleep(args.duration_s)
    wall = time.time() - start_wall
    sim = rospy.Time.now().to_sec() - start_sim
    latencies.sort()
    result = {
        "wall_s": wall,
        "sim_over_wall": sim / wall,
        "cpu_share_of_one_core": {name: (cpu_seconds(pids[name]) - start_cpu[name]) / wall for name in start_cpu},
        "observation_arrays_per_sim_s": frames[0] / sim,
        "beliefs_per_sim_s": beliefs[0] / sim,
        "observation_latency_sim_ms_median": 1000 * latencies[len(latencies) // 2] if latencies else None,
        "observation_latency_sim_ms_p99": 1000 * latencies[int(0.99 * (len(latencies) - 1))] if latencies else None,
    }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
