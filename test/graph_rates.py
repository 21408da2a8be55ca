#!/usr/bin/python3
"""rostest of the node graph's rates (test/graph_rates.test).

The expected rates are not written down: they come from the run itself. δt
and root.record_interval are read from soil_sim's latched run_scene, the
other intervals (steps) from soil_sim's parameters, so a topic published
every k steps must arrive at 1/(k δt) Hz of sim time. As hztest does, the
rate is (messages − 1) / (last − first arrival), arrival times in sim time;
sim time advances by /clock every clock_interval steps, which sets the
tolerance.
"""
import threading
import time
import unittest

import rospy
import rostest
import yaml
from std_msgs.msg import String

PKG = "rhizodem"


class Arrivals:
    """Sim-time arrivals of one topic inside the measuring window."""

    def __init__(self, topic):
        self.lock = threading.Lock()
        self.first = None
        self.last = None
        self.count = 0
        self.measuring = False
        self.sub = rospy.Subscriber(topic, rospy.AnyMsg, self.callback)

    def callback(self, _):
        now = rospy.get_time()
        with self.lock:
            if not self.measuring:
                return
            if self.first is None:
                self.first = now
            self.last = now
            self.count += 1

    def rate(self):
        with self.lock:
            if self.count < 2 or self.last <= self.first:
                return None
            return (self.count - 1) / (self.last - self.first)


class GraphRates(unittest.TestCase):
    def test_rates_follow_the_runs_dt_and_intervals(self):
        rospy.init_node("graph_rates")
        steps = rospy.get_param("~test_steps")
        wait = rospy.get_param("~wait_time", 60.0)
        sim = rospy.get_param("~soil_sim", "/soil_sim")
        scene_msg = rospy.wait_for_message("run_scene", String, timeout=wait)
        run = yaml.safe_load(scene_msg.data)
        dt = float(run["dt"])
        self.assertGreater(dt, 0.0, "run_scene has no dt")
        intervals = {
            "cap_force": int(run["root"]["record_interval"]),
            "particles": int(rospy.get_param(sim + "/particles_interval")),
            "root_state": int(rospy.get_param(sim + "/root_state_interval")),
        }
        clock = int(rospy.get_param(sim + "/clock_interval"))
        # Each end of the window is known to one /clock tick; 2 % more for
        # messages that arrive just before or after a tick.
        tolerance = 2.0 * clock / steps + 0.02
        arrivals = {topic: Arrivals(topic) for topic in intervals}
        while rospy.get_time() == 0.0 and not rospy.is_shutdown():
            time.sleep(0.01)  # sim time starts with the first /clock
        for a in arrivals.values():
            a.measuring = True
        end = rospy.get_time() + steps * dt
        while rospy.get_time() < end and not rospy.is_shutdown():
            rospy.sleep(clock * dt)
        for a in arrivals.values():
            a.measuring = False
            a.sub.unregister()
        for topic, k in intervals.items():
            expected = 1.0 / (k * dt)
            rate = arrivals[topic].rate()
            self.assertIsNotNone(rate, "%s: fewer than two messages in %d steps" % (topic, steps))
            self.assertLess(abs(rate / expected - 1.0), tolerance,
                            "%s: %.6g Hz in sim time, expected 1/(%d steps x dt %.6g s) = %.6g Hz "
                            "within %.1f %%" % (topic, rate, k, dt, expected, 100 * tolerance))


if __name__ == "__main__":
    rostest.rosrun(PKG, "graph_rates", GraphRates)
