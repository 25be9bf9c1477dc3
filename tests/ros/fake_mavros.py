#!/usr/bin/env python3
"""A fake MAVROS for the ros:mavros system test (docs/ros.md, profile `mavros`).

mavros_msgs comes from the repo's definitions (server/uav/ros/gen_mavros_msgs.py --python DIR, on
PYTHONPATH), so the service types and MD5 sums are what a real MAVROS serves. In namespace NS:
publishes mavros/state (10 Hz), mavros/extended_state, mavros/local_position/pose and
velocity_local (30 Hz, ENU), mavros/battery; serves mavros/cmd/arming, mavros/set_mode,
mavros/cmd/takeoff, mavros/cmd/land, mavros/cmd/command. In the air and in OFFBOARD/GUIDED the body
velocity follows setpoint_velocity/cmd_vel_unstamped (body FLU, as MAVROS with mav_frame BODY_NED).
Prints "mavros: ..." per event and "mavros: cmd x=.. y=.. z=.. yaw=.." when the setpoint changes.

  --refuse-arming   cmd/arming answers success=false, result=4 (MAV_RESULT_FAILED)
  --no-gripper      no cmd/command service
"""
import math
import sys

import rospy
from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from mavros_msgs.msg import ExtendedState, State
from mavros_msgs.srv import CommandBool, CommandBoolResponse, CommandLong, CommandLongResponse
from mavros_msgs.srv import CommandTOL, CommandTOLResponse, SetMode, SetModeResponse
from sensor_msgs.msg import BatteryState

RATE_HZ = 30.0
TAU_S = 0.3
CLIMB_M_S = 0.6


def say(text):
    print("mavros: " + text, flush=True)


class Fcu:
    def __init__(self, refuse_arming):
        self.refuse_arming = refuse_arming
        self.armed = False
        self.mode = "POSCTL"
        self.phase = "ground"
        self.x = self.y = self.z = 0.0
        self.target_z = 0.0
        self.yaw = 0.4  # ENU, not east: a frame mix-up shows
        self.v = [0.0, 0.0, 0.0]  # world ENU
        self.cmd = Twist()
        self.shown = None

    def on_cmd(self, m):
        self.cmd = m
        key = tuple(round(v, 1) for v in (m.linear.x, m.linear.y, m.linear.z, m.angular.z))
        if key != self.shown:
            self.shown = key
            say("cmd x=%.1f y=%.1f z=%.1f yaw=%.1f" % key)

    def arming(self, req):
        if self.refuse_arming:
            say("arming refused")
            return CommandBoolResponse(success=False, result=4)
        self.armed = req.value
        say("armed" if req.value else "disarmed")
        return CommandBoolResponse(success=True, result=0)

    def set_mode(self, req):
        self.mode = req.custom_mode
        say("mode " + req.custom_mode)
        return SetModeResponse(mode_sent=True)

    def takeoff(self, req):
        if not self.armed or self.phase != "ground":
            return CommandTOLResponse(success=False, result=2)
        self.phase, self.target_z = "taking_off", req.altitude
        say("takeoff %.1f" % req.altitude)
        return CommandTOLResponse(success=True, result=0)

    def land(self, _):
        if self.phase == "ground":
            return CommandTOLResponse(success=False, result=2)
        self.phase = "landing"
        say("land")
        return CommandTOLResponse(success=True, result=0)

    def command(self, req):
        say("command %d p1=%.0f p2=%.0f" % (req.command, req.param1, req.param2))
        return CommandLongResponse(success=req.command == 211, result=0 if req.command == 211 else 3)

    def step(self, dt):
        vz = 0.0
        target = [0.0, 0.0]
        if self.phase == "taking_off":
            vz = CLIMB_M_S
            if self.z >= self.target_z:
                self.z, vz, self.phase = self.target_z, 0.0, "flying"
                say("airborne")
        elif self.phase == "landing":
            vz = -CLIMB_M_S
            if self.z <= 0.0:
                self.z, vz, self.phase, self.armed = 0.0, 0.0, "ground", False
                say("landed")
        elif self.phase == "flying" and self.mode in ("OFFBOARD", "GUIDED"):
            c, s = math.cos(self.yaw), math.sin(self.yaw)
            fx, fy = self.cmd.linear.x, self.cmd.linear.y  # body FLU -> world ENU
            target = [c * fx - s * fy, s * fx + c * fy]
            vz = self.cmd.linear.z
            self.yaw += self.cmd.angular.z * dt
        a = min(1.0, dt / TAU_S)
        self.v = [self.v[0] + a * (target[0] - self.v[0]), self.v[1] + a * (target[1] - self.v[1]), vz]
        self.x += self.v[0] * dt
        self.y += self.v[1] * dt
        self.z = max(0.0, self.z + vz * dt)

    def landed_state(self):
        return {"ground": 1, "flying": 2, "taking_off": 3, "landing": 4}[self.phase]


def main():
    rospy.init_node("mavros")
    fcu = Fcu("--refuse-arming" in sys.argv)
    rospy.Subscriber("mavros/setpoint_velocity/cmd_vel_unstamped", Twist, fcu.on_cmd)
    rospy.Service("mavros/cmd/arming", CommandBool, fcu.arming)
    rospy.Service("mavros/set_mode", SetMode, fcu.set_mode)
    rospy.Service("mavros/cmd/takeoff", CommandTOL, fcu.takeoff)
    rospy.Service("mavros/cmd/land", CommandTOL, fcu.land)
    if "--no-gripper" not in sys.argv:
        rospy.Service("mavros/cmd/command", CommandLong, fcu.command)
    state = rospy.Publisher("mavros/state", State, queue_size=5)
    ext = rospy.Publisher("mavros/extended_state", ExtendedState, queue_size=5)
    pose = rospy.Publisher("mavros/local_position/pose", PoseStamped, queue_size=5)
    vel = rospy.Publisher("mavros/local_position/velocity_local", TwistStamped, queue_size=5)
    bat = rospy.Publisher("mavros/battery", BatteryState, queue_size=5)
    say("ready state=%s md5=%s" % (state.resolved_name, State._md5sum))
    rate = rospy.Rate(RATE_HZ)
    n = 0
    while not rospy.is_shutdown():
        fcu.step(1.0 / RATE_HZ)
        now = rospy.Time.now()
        if n % 3 == 0:
            state.publish(State(connected=True, armed=fcu.armed, guided=fcu.mode in ("OFFBOARD", "GUIDED"),
                                mode=fcu.mode, system_status=4 if fcu.armed else 3))
            ext.publish(ExtendedState(landed_state=fcu.landed_state()))
            bat.publish(BatteryState(voltage=15.8, percentage=0.9))
        p = PoseStamped()
        p.header.stamp, p.header.frame_id = now, "map"
        p.pose.position.x, p.pose.position.y, p.pose.position.z = fcu.x, fcu.y, fcu.z
        p.pose.orientation.w, p.pose.orientation.z = math.cos(fcu.yaw / 2), math.sin(fcu.yaw / 2)
        pose.publish(p)
        t = TwistStamped()
        t.header.stamp, t.header.frame_id = now, "map"
        t.twist.linear.x, t.twist.linear.y, t.twist.linear.z = fcu.v
        vel.publish(t)
        n += 1
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == "__main__":
    main()
