#!/usr/bin/python3
"""Prints the seconds python3-rosbag takes to open a bag and read every message raw."""
import sys, time
import rosbag

t0 = time.perf_counter()
n = 0
with rosbag.Bag(sys.argv[1]) as bag:
    for m in bag.read_messages(raw=True):
        n += len(m[1][1])
print("%.4f" % (time.perf_counter() - t0))
