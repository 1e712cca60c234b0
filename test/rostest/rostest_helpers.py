"""Shared helpers of the rostest nodes: waiting on conditions by wall-clock deadline (sim time may run at any
speed) and reading yaw from messages."""
import math
import time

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
