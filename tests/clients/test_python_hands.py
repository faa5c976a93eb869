#!/usr/bin/env python3
"""The Python client's hands of a frame and a Welcome (protocol minor 9): Frame.hands when a
frame has them, the top-level fields with the Welcome's side when not, at most MAX_HANDS; and
a real one-hand daemon's frames, whose one hand is their top level.

Run by CTest with PYTHONPATH=<build>/clients/python (HANDD_BIN for the daemon part)."""

import os
import shutil
import subprocess
import tempfile
import time
import unittest

import handd_client
from handd_client import handd_pb2 as pb


def two_hand_frame():
    f = pb.Frame(seq=5)
    for h, side in enumerate((pb.HAND_SIDE_RIGHT, pb.HAND_SIDE_LEFT)):
        hand = f.hands.add(side=side)
        hand.glove.age_ns = 100 + h
        hand.corrected.joint_angles.extend([0.1 * h] * 20)
        for i in range(3 + h):
            hand.sensors.add(index=i, fc=h + 0.25 * i)
        hand.wrist.raw.position.x = 0.5 * h
    f.sensors.extend(f.hands[0].sensors)  # the top level: hand 0's
    return f


class Hands(unittest.TestCase):
    def test_a_two_hand_frame_is_its_hands_in_order(self):
        f = two_hand_frame()
        welcome = pb.Welcome()
        welcome.hand.side = pb.HAND_SIDE_RIGHT
        welcome.hands.add(side=pb.HAND_SIDE_RIGHT)
        welcome.hands.add(side=pb.HAND_SIDE_LEFT)
        hands = handd_client.frame_hands(f, welcome)
        self.assertEqual(len(hands), 2)
        self.assertEqual(hands[1].side, pb.HAND_SIDE_LEFT)
        self.assertEqual(hands[1].glove.age_ns, 101)
        self.assertEqual(len(hands[1].sensors), 4)
        self.assertAlmostEqual(hands[1].sensors[3].fc, 1.75)
        self.assertAlmostEqual(hands[1].wrist.raw.position.x, 0.5)
        self.assertFalse(hands[1].HasField("measured"))
        models = handd_client.welcome_hands(welcome)
        self.assertEqual([m.side for m in models], [pb.HAND_SIDE_RIGHT, pb.HAND_SIDE_LEFT])

    def test_a_one_hand_frame_is_its_top_level_with_the_welcomes_side(self):
        f = pb.Frame(seq=3)
        f.glove.age_ns = 77
        f.tracker.stale = True
        f.measured.joint_angles.extend([0.5] * 20)
        f.sensors.add(index=0, fc=2.0)
        f.sensors.add(index=1, fc=3.0)
        f.openxr_joints.add(radius=0.01)
        f.wrist.filter_on = True
        welcome = pb.Welcome()
        welcome.hand.side = pb.HAND_SIDE_LEFT
        hands = handd_client.frame_hands(f, welcome)
        self.assertEqual(len(hands), 1)
        h = hands[0]
        self.assertEqual(h.side, pb.HAND_SIDE_LEFT)
        self.assertEqual(h.glove.age_ns, 77)
        self.assertTrue(h.tracker.stale)
        self.assertEqual(list(h.measured.joint_angles), [0.5] * 20)
        self.assertFalse(h.HasField("corrected"))
        self.assertEqual([s.fc for s in h.sensors], [2.0, 3.0])
        self.assertEqual(len(h.openxr_joints), 1)
        self.assertTrue(h.wrist.filter_on)
        self.assertEqual(handd_client.welcome_hands(welcome), [welcome.hand])

    def test_more_hands_than_the_most_are_not_read(self):
        f = pb.Frame()
        w = pb.Welcome()
        for _ in range(100):
            f.hands.add()
            w.hands.add()
        self.assertEqual(len(handd_client.frame_hands(f, w)), handd_client.MAX_HANDS)
        self.assertEqual(len(handd_client.welcome_hands(w)), handd_client.MAX_HANDS)

    @unittest.skipUnless(os.environ.get("HANDD_EXAMPLES"), "HANDD_EXAMPLES: the examples folder")
    def test_to_table_has_hand_ones_columns_after_hand_zeros(self):
        import sys
        sys.path.insert(0, os.environ["HANDD_EXAMPLES"])
        import to_table
        welcome = pb.Welcome()
        welcome.hand.sensors.add()
        welcome.scene.objects.add(id=3)
        one = to_table.columns(welcome)
        self.assertNotIn("o3_hand", one)
        self.assertFalse(any(c.startswith("h1_") for c in one))
        welcome.hands.add().CopyFrom(welcome.hand)
        left = welcome.hands.add(side=pb.HAND_SIDE_LEFT)
        left.sensors.add()
        left.sensors.add()
        cols = to_table.columns(welcome)
        f = two_hand_frame()
        f.objects.add(id=3, grasp=pb.GRASP_STATE_SECURE_GRASP, hand=1)
        cells = dict(zip(cols, to_table.row(f, welcome, True)))
        self.assertEqual(len(cols), len(to_table.row(f, welcome, True)))
        self.assertEqual(cols[:len(one) - 8], one[:len(one) - 8])
        self.assertEqual(cells["h1_glove_age_ns"], 101)
        self.assertAlmostEqual(cells["h1_s1_mu"], 0.0)
        self.assertEqual(cells["h1_s1_object"], 0)
        self.assertEqual(cells["o3_grasp"], "SECURE_GRASP")
        self.assertEqual(cells["o3_hand"], 1)
        self.assertEqual(cols[-1], "o3_hand")

    @unittest.skipUnless(os.environ.get("HANDD_BIN"), "HANDD_BIN: the daemon binary")
    def test_a_one_hand_daemons_frames_are_one_hand(self):
        tmp = tempfile.mkdtemp()
        sock = os.path.join(tmp, "h.sock")
        daemon = subprocess.Popen([os.environ["HANDD_BIN"], "--glove", "sim:roll-sphere",
                                   "--tracker", "sim:roll-sphere", "--listen", "unix:" + sock,
                                   "--duration", "20"], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL)
        try:
            deadline = time.monotonic() + 10
            while not os.path.exists(sock) and time.monotonic() < deadline:
                time.sleep(0.02)
            with handd_client.Client("unix:" + sock,
                                     subscription=handd_client.subscription(every_frame=True)) as c:
                self.assertEqual(c.welcome.protocol_minor, handd_client.PROTOCOL_MINOR)
                self.assertEqual(len(c.welcome.hands), 0)
                n = 0
                for frame in c.frames(timeout=5):
                    hands = c.hands(frame)
                    self.assertEqual(len(frame.hands), 0)
                    self.assertEqual(len(hands), 1)
                    self.assertEqual(hands[0].side, c.welcome.hand.side)
                    self.assertEqual(hands[0].measured, frame.measured)
                    self.assertEqual(list(hands[0].sensors), list(frame.sensors))
                    n += 1
                    if n == 20:
                        break
                self.assertEqual(n, 20)
        finally:
            daemon.terminate()
            daemon.wait(10)
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
