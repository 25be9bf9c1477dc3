#!/usr/bin/env python3
"""Generates the mavros_msgs interfaces of the ros:mavros link with Debian's ROS generators.

  gen_mavros_msgs.py --cpp OUT      C++ headers OUT/mavros_msgs/*.h (Debian's gencpp; build time)
  gen_mavros_msgs.py --python OUT   a python package OUT/mavros_msgs (Debian's genpy; the tests)

The definitions are server/uav/ros/mavros_msgs/{msg,srv}. They depend on std_msgs/Header, whose
.msg file Debian does not ship: it is written from the installed python std_msgs module's own
definition text, so it is byte for byte the definition ROS computes its MD5 sum from.
Run with Debian's /usr/bin/python3 (the generators are Debian packages).
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFS = os.path.join(HERE, "mavros_msgs")
MSGS = ["State", "ExtendedState"]
SRVS = ["CommandBool", "SetMode", "CommandTOL", "CommandLong"]


def write_deps(out):
    from std_msgs.msg import Header

    d = os.path.join(out, "deps", "std_msgs", "msg")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "Header.msg"), "w") as f:
        f.write(Header._full_text)
    return d


def includes(dep_dir):
    return ["-I", "mavros_msgs:" + os.path.join(DEFS, "msg"), "-I", "std_msgs:" + dep_dir]


def files():
    return [os.path.join(DEFS, "msg", m + ".msg") for m in MSGS] + [os.path.join(DEFS, "srv", s + ".srv") for s in SRVS]


def gen_cpp(out):
    dep = write_deps(out)
    target = os.path.join(out, "mavros_msgs")
    os.makedirs(target, exist_ok=True)
    for f in files():
        subprocess.run([sys.executable, "/usr/lib/gencpp/gen_cpp.py", f, "-p", "mavros_msgs", "-o", target,
                        "-e", "/usr/share/gencpp"] + includes(dep), check=True)


def gen_python(out):
    dep = write_deps(out)
    pkg = os.path.join(out, "mavros_msgs")
    for kind, script, names in (("msg", "genmsg_py.py", MSGS), ("srv", "gensrv_py.py", SRVS)):
        target = os.path.join(pkg, kind)
        os.makedirs(target, exist_ok=True)
        paths = [os.path.join(DEFS, kind, n + "." + kind) for n in names]
        for p in paths:
            subprocess.run([sys.executable, "/usr/lib/genpy/" + script, p, "-p", "mavros_msgs", "-o", target]
                           + includes(dep), check=True)
        subprocess.run([sys.executable, "/usr/lib/genpy/" + script, "--initpy", "-p", "mavros_msgs", "-o", target],
                       check=True)
    with open(os.path.join(pkg, "__init__.py"), "w") as f:
        f.write("")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cpp")
    ap.add_argument("--python")
    a = ap.parse_args()
    if a.cpp:
        gen_cpp(a.cpp)
    if a.python:
        gen_python(a.python)


if __name__ == "__main__":
    main()
