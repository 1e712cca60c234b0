#!/usr/bin/python3
"""Publishes one static transform on /tf_static (latched), as tf2_ros's static_transform_publisher does with the
same arguments (that binary is not in Debian's ROS packages). Used by launch/include/navigation.launch for the
camera's mount, base_link -> camera_link (docs/frames.md).

  static_transform.py X Y Z YAW PITCH ROLL PARENT CHILD     (metres, radians)
"""
import math
import sys

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped


def transform_from_args(args):
    """The TransformStamped of X Y Z YAW PITCH ROLL PARENT CHILD; ValueError naming the bad argument."""
    if len(args) != 8:
        raise ValueError("expected 8 arguments X Y Z YAW PITCH ROLL PARENT CHILD, got %d: %s" % (len(args), args))
    names = ["X", "Y", "Z", "YAW", "PITCH", "ROLL"]
    values = []
    for name, text in zip(names, args[:6]):
        try:
            value = float(text)
        except ValueError:
            raise ValueError("%s must be a number, got '%s'" % (name, text))
        if not math.isfinite(value):
            raise ValueError("%s must be finite, got '%s'" % (name, text))
        values.append(value)
    x, y, z, yaw, pitch, roll = values
    parent, child = args[6], args[7]
    if not parent or not child or parent == child:
        raise ValueError("PARENT and CHILD must be two different frame ids, got '%s' and '%s'" % (parent, child))
    t = TransformStamped()
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    # ZYX (yaw, pitch, roll) Euler angles to a quaternion, as tf2's setRPY.
    cy, sy = math.cos(yaw / 2.0), math.sin(yaw / 2.0)
    cp, sp = math.cos(pitch / 2.0), math.sin(pitch / 2.0)
    cr, sr = math.cos(roll / 2.0), math.sin(roll / 2.0)
    t.transform.rotation.w = cr * cp * cy + sr * sp * sy
    t.transform.rotation.x = sr * cp * cy - cr * sp * sy
    t.transform.rotation.y = cr * sp * cy + sr * cp * sy
    t.transform.rotation.z = cr * cp * sy - sr * sp * cy
    return t


def main():
    args = rospy.myargv(argv=sys.argv)[1:]
    try:
        transform = transform_from_args(args)
    except ValueError as e:
        sys.stderr.write("static_transform.py: %s\n" % e)
        return 1
    rospy.init_node("static_transform", anonymous=True)
    transform.header.stamp = rospy.Time.now()
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform(transform)
    rospy.loginfo("static_transform: %s -> %s (%.3f, %.3f, %.3f)", transform.header.frame_id,
                  transform.child_frame_id, transform.transform.translation.x, transform.transform.translation.y,
                  transform.transform.translation.z)
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
