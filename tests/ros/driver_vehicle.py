#!/usr/bin/env python3
"""A small ROS drone driver for the system tests (docs/ros.md, profile `driver`).

Subscribes cmd_vel (geometry_msgs/Twist, body FLU), takeoff and land (std_msgs/Empty); publishes
odom (nav_msgs/Odometry: pose in `odom` ENU, twist in `base_link` FLU) at 30 Hz. Takeoff climbs
at 0.5 m/s to 1.0 m; land descends at 0.5 m/s; in the air the body velocity follows cmd_vel with
a 0.3 s time constant and the yaw turns at angular.z. Prints one line per event on stdout
("vehicle: ..."), and "vehicle: cmd x=.. y=.. z=.. yaw=.." whenever the command changes.

  --wrong-type   publish std_msgs/String on odom instead (the console must report it, not crash)
  --garbage      publish odometry with NaN positions (refused and counted by the console)
"""
import math
import sys

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty, String

RATE_HZ = 30.0
TAU_S = 0.3
CLIMB_M_S = 0.5
TAKEOFF_ALT_M = 1.0


def say(text):
    print("vehicle: " + text, flush=True)


class Vehicle:
    def __init__(self):
        self.x = self.y = self.z = 0.0
        self.yaw = 0.3  # rad, ENU: not facing east, so a frame mix-up shows
        self.v_body = [0.0, 0.0]  # forward, left (m/s)
        self.cmd = Twist()
        self.shown = None
        self.phase = "ground"
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd)
        rospy.Subscriber("takeoff", Empty, self.on_takeoff)
        rospy.Subscriber("land", Empty, self.on_land)

    def on_cmd(self, m):
        self.cmd = m
        key = (round(m.linear.x, 1), round(m.linear.y, 1), round(m.linear.z, 1), round(m.angular.z, 1))
        if key != self.shown:
            self.shown = key
            say("cmd x=%.1f y=%.1f z=%.1f yaw=%.1f" % key)

    def on_takeoff(self, _):
        if self.phase == "ground":
            self.phase = "taking_off"
            say("takeoff")

    def on_land(self, _):
        if self.phase in ("flying", "taking_off"):
            self.phase = "landing"
            say("land")

    def step(self, dt):
        vz = 0.0
        if self.phase == "taking_off":
            vz = CLIMB_M_S
            if self.z >= TAKEOFF_ALT_M:
                self.z, vz, self.phase = TAKEOFF_ALT_M, 0.0, "flying"
                say("airborne")
        elif self.phase == "landing":
            vz = -CLIMB_M_S
            if self.z <= 0.0:
                self.z, vz, self.phase = 0.0, 0.0, "ground"
                self.v_body = [0.0, 0.0]
                say("landed")
        target = [self.cmd.linear.x, self.cmd.linear.y] if self.phase == "flying" else [0.0, 0.0]
        a = min(1.0, dt / TAU_S)
        self.v_body = [v + a * (t - v) for v, t in zip(self.v_body, target)]
        if self.phase == "flying":
            vz = self.cmd.linear.z
            self.yaw += self.cmd.angular.z * dt
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        self.x += (c * self.v_body[0] - s * self.v_body[1]) * dt
        self.y += (s * self.v_body[0] + c * self.v_body[1]) * dt
        self.z = max(0.0, self.z + vz * dt)
        return vz

    def odometry(self, vz):
        m = Odometry()
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = "odom"
        m.child_frame_id = "base_link"
        m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z = self.x, self.y, self.z
        m.pose.pose.orientation.w = math.cos(self.yaw / 2)
        m.pose.pose.orientation.z = math.sin(self.yaw / 2)
        m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z = self.v_body[0], self.v_body[1], vz
        m.twist.twist.angular.z = self.cmd.angular.z if self.phase == "flying" else 0.0
        return m


def main():
    rospy.init_node("vehicle", disable_signals=False)
    wrong = "--wrong-type" in sys.argv
    garbage = "--garbage" in sys.argv
    v = Vehicle()
    pub = rospy.Publisher("odom", String if wrong else Odometry, queue_size=10)
    say("ready odom=%s" % pub.resolved_name)
    rate = rospy.Rate(RATE_HZ)
    while not rospy.is_shutdown():
        vz = v.step(1.0 / RATE_HZ)
        if wrong:
            pub.publish(String(data="not odometry"))
        else:
            m = v.odometry(vz)
            if garbage:
                m.pose.pose.position.x = float("nan")
            pub.publish(m)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == "__main__":
    main()
