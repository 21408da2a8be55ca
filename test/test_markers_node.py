#!/usr/bin/python3
"""rostest: the markers node turns published messages into a MarkerArray on
`markers` with the expected namespaces, ids and geometry."""
import math
import unittest

import rospy
import rostest
from rhizodem.msg import ContactForces, ParticleStates, RootCapForce, RootState
from visualization_msgs.msg import Marker, MarkerArray


class MarkersNodeTest(unittest.TestCase):
    def setUp(self):
        self.latest = None
        rospy.Subscriber("markers", MarkerArray, self.on_markers)
        self.pubs = {
            "particles": rospy.Publisher("particles", ParticleStates, queue_size=1, latch=True),
            "contacts": rospy.Publisher("contacts", ContactForces, queue_size=1, latch=True),
            "root_state": rospy.Publisher("root_state", RootState, queue_size=1, latch=True),
            "cap_force": rospy.Publisher("cap_force", RootCapForce, queue_size=1, latch=True),
        }

    def on_markers(self, m):
        self.latest = {(k.ns, k.id): k for k in m.markers}

    def wait_for(self, key, timeout=15.0):
        end = rospy.get_time() + timeout
        while not rospy.is_shutdown() and rospy.get_time() < end:
            if self.latest and key in self.latest:
                return self.latest
            rospy.sleep(0.05)
        self.fail("no marker %s on markers within %.0f s (got %s)" % (key, timeout, self.latest and sorted(self.latest)))

    def test_markers_from_messages(self):
        p = ParticleStates(x=[0.010, 0.012], y=[0.02, 0.02], radius=[1e-3, 1e-3])
        p.theta = p.vx = p.vy = p.omega = [0.0, 0.0]
        self.pubs["contacts"].publish(ContactForces(i=[0], j=[1], normal_force=[0.5], tangential_force=[0.0],
                                                    point_x=[0.011], point_y=[0.02]))
        self.pubs["particles"].publish(p)
        got = self.wait_for(("force_chains", 0))
        disks = got[("particles", 0)]
        self.assertEqual(disks.type, Marker.TRIANGLE_LIST)
        self.assertEqual(disks.header.frame_id, "map")
        self.assertEqual(len(disks.points), 2 * 16 * 3)
        chain = got[("force_chains", 0)]
        self.assertEqual([(q.x, q.y) for q in chain.points], [(0.010, 0.02), (0.012, 0.02)])
        self.assertIn(("box", 0), got)

        self.pubs["root_state"].publish(RootState(elements=1, radius=5e-4, joint_x=[0.06, 0.06],
                                                  joint_y=[0.118, 0.11], angle=[-math.pi / 2]))
        self.pubs["cap_force"].publish(RootCapForce(force_x=0.0, force_y=2.0, tip_x=0.06, tip_y=0.11))
        got = self.wait_for(("cap_force", 0))
        self.wait_for(("root", 0))
        got = self.latest
        self.assertAlmostEqual(got[("root", 0)].scale.x, 1e-3)
        arrow = got[("cap_force", 0)]
        self.assertEqual(arrow.type, Marker.ARROW)
        self.assertAlmostEqual(arrow.points[1].y - arrow.points[0].y, 2.0 * 2e-3)


if __name__ == "__main__":
    rospy.init_node("test_markers_node")
    rostest.rosrun("rhizodem", "test_markers_node", MarkersNodeTest)
