#!/usr/bin/env python3
"""Checks the repo's mavros_msgs definitions (server/uav/ros/mavros_msgs) against MAVROS.

For each type: the MD5 sum Debian's genmsg computes from our definition (genmsg.gentools, the code
rosmsg/catkin use), the one in the C++ header gencpp generated at build time (argv[1]: that
folder), and MAVROS 1.x's own sum (the value its generated code carries, listed below) must agree.
Prints one line per type and exits 1 on any mismatch.
"""
import os
import re
import sys

import genmsg
import genmsg.gentools as gentools
import genmsg.msg_loader as loader
from std_msgs.msg import Header

MAVROS = {  # mavros_msgs 1.x (ROS 1 noetic) as published by MAVROS
    "State": "65cd0a9fff993b062b91e354554ec7e9",
    "ExtendedState": "ae780b1800fe17b917369d21b90058bd",
    "CommandBool": "e09abbb4e5bae6b558e5010966eb6e9e",
    "SetMode": "e4f18fa93379f9ff1780d270ce110203",
    "CommandTOL": "93ff4eaa9907f58c0e7a909cddce23e2",
    "CommandLong": "eb9034afc87577c0a235d45b8f3437d2",
}


def main(gen_dir, tmp):
    defs = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "server", "uav", "ros", "mavros_msgs")
    dep = os.path.join(tmp, "std_msgs", "msg")
    os.makedirs(dep, exist_ok=True)
    with open(os.path.join(dep, "Header.msg"), "w") as f:
        f.write(Header._full_text)
    search = {"std_msgs": [dep], "mavros_msgs": [os.path.join(defs, "msg")]}
    bad = 0
    for name, want in MAVROS.items():
        ctx = genmsg.MsgContext.create_default()
        is_msg = os.path.exists(os.path.join(defs, "msg", name + ".msg"))
        path = os.path.join(defs, "msg" if is_msg else "srv", name + (".msg" if is_msg else ".srv"))
        spec = (loader.load_msg_from_file if is_msg else loader.load_srv_from_file)(ctx, path, "mavros_msgs/" + name)
        loader.load_depends(ctx, spec, search)
        ours = gentools.compute_md5(ctx, spec)
        with open(os.path.join(gen_dir, "mavros_msgs", name + ".h")) as f:
            header = f.read()
        cpp = re.search(r'struct MD5Sum<[^>]*>\s*>?\s*\{\s*static const char\* value\(\)\s*\{\s*return "([0-9a-f]{32})"', header)
        cpp = cpp.group(1) if cpp else None
        ok = ours == want == cpp
        bad += not ok
        print("%s %s genmsg=%s gencpp=%s mavros=%s" % ("ok" if ok else "MISMATCH", name, ours, cpp, want))
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
