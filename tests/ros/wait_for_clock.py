"""Waits until the ROS clock (/clock of a player) reaches TARGET seconds, then prints it.

Usage: wait_for_clock.py TARGET   (exit 1 when no clock reaches it within TIMEOUT wall seconds, default 600)
"""
import sys
import threading

import rospy
from rosgraph_msgs.msg import Clock


def main(target, timeout=600.0):
    reached = threading.Event()
    now = [0.0]

    def on_clock(msg):
        now[0] = msg.clock.to_sec()
        if now[0] >= target:
            reached.set()

    rospy.init_node("fednav_wait_for_clock", anonymous=True, disable_signals=True)
    rospy.Subscriber("/clock", Clock, on_clock, queue_size=10)
    if not reached.wait(timeout):
        sys.exit(f"no clock reached {target:.3f} s (last {now[0]:.3f} s)")
    print(f"{now[0]:.3f}")


if __name__ == "__main__":
    main(float(sys.argv[1]))
