"""Subscribe-and-record for the rostest nodes: every message of a topic (or what a function makes of it) kept with
its wall-clock receipt time, read under a lock from the test thread."""
import threading
import time

import rospy


class Recorder:
    """Subscribes to topic and keeps each message, or convert(message) when convert is given, with the wall time it
    arrived (the tests wait on wall-clock deadlines, sim time may run at any speed); with accept, only the messages
    for which accept(message) is true."""

    def __init__(self, topic, msg_type, convert=None, accept=None, queue_size=200, **subscriber_args):
        self.lock = threading.Lock()
        self._convert = convert
        self._accept = accept
        self._entries = []  # (wall receipt time, value)
        self.sub = rospy.Subscriber(topic, msg_type, self._on_message, queue_size=queue_size, **subscriber_args)

    def _on_message(self, msg):
        if self._accept is not None and not self._accept(msg):
            return
        value = msg if self._convert is None else self._convert(msg)
        with self.lock:
            self._entries.append((time.time(), value))

    def values(self):
        """Everything kept so far, oldest first (a copy)."""
        with self.lock:
            return [value for (_, value) in self._entries]

    def since(self, wall_time_s):
        """What arrived at or after wall_time_s (time.time()), oldest first."""
        with self.lock:
            return [value for (received, value) in self._entries if received >= wall_time_s]

    def latest(self):
        """The last value, or None before the first message."""
        with self.lock:
            return self._entries[-1][1] if self._entries else None

    def count(self):
        with self.lock:
            return len(self._entries)

    def clear(self):
        with self.lock:
            self._entries = []

    def unregister(self):
        self.sub.unregister()
