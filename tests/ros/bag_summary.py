#!/usr/bin/env python3
"""Summarises a rosbag for the --ros-publish system test (tests/system/ros_publish.test.mjs).

Prints one JSON object: per topic the message type, count, whether header stamps strictly
increase, the largest |header stamp - time recorded| (s), the median stamp spacing (s), and the
first message's fields the test checks (frame_id, joint names, gesture names).
Run with Debian's /usr/bin/python3 (rosbag is a Debian package).
"""
import json
import statistics
import sys

import rosbag


def main(path):
    topics = {}
    with rosbag.Bag(path) as bag:
        for topic, msg, t in bag.read_messages():
            s = topics.setdefault(topic, {"type": msg._type, "count": 0, "increasing": True,
                                          "max_lag_s": 0.0, "stamps": [], "frame_id": msg.header.frame_id,
                                          "names": sorted(set())})
            stamp = msg.header.stamp.to_sec()
            if s["stamps"] and stamp <= s["stamps"][-1]:
                s["increasing"] = False
            s["stamps"].append(stamp)
            s["count"] += 1
            s["max_lag_s"] = max(s["max_lag_s"], abs(t.to_sec() - stamp))
            if hasattr(msg, "name"):
                s["names"] = sorted(set(s["names"]) | set(msg.name))
    for s in topics.values():
        st = s.pop("stamps")
        gaps = [b - a for a, b in zip(st, st[1:])]
        s["median_spacing_s"] = statistics.median(gaps) if gaps else None
        s["span_s"] = st[-1] - st[0] if st else 0.0
    print(json.dumps(topics))


if __name__ == "__main__":
    main(sys.argv[1])
