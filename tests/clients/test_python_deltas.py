#!/usr/bin/env python3
"""The Python client's kept scene against the real daemon's object deltas (issue 23): after a
run in which two boxes are pushed and the scenario starts over (a scene change), LATEST clients
that skipped frames hold the daemon's scene bit for bit, compared with a reference client of
minor 7 (every object in every frame) at the same seq.

Run by CTest with PYTHONPATH=<build>/clients/python and HANDD_BIN set."""

import threading
import time
import unittest

import handd_client
from handd_client import client as client_module
from handd_client import handd_pb2 as pb

from test_python_client import WithDaemon


def raw(objects):
    return [o.SerializeToString(deterministic=True) for o in objects]


class Reference:
    """Every frame of an EVERY_FRAME session of minor 7, by seq (objects only)."""

    def __init__(self, endpoint):
        was = client_module.PROTOCOL_MINOR
        client_module.PROTOCOL_MINOR = 7  # a client before object deltas
        try:
            self.client = handd_client.Client(endpoint, name="py-deltas-reference",
                                              subscription=handd_client.subscription(
                                                  contents=["objects"], every_frame=True))
        finally:
            client_module.PROTOCOL_MINOR = was
        self.frames, self.newest, self.stop = {}, 0, False
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self.run)
        self.thread.start()

    def run(self):
        while not self.stop:
            try:
                m = self.client.next_message(0.1)
            except handd_client.ClientError:
                return
            if m is not None and m.HasField("frame"):
                with self.lock:
                    self.newest = m.frame.seq
                    self.frames[m.frame.seq] = raw(m.frame.objects)

    def objects(self, seq):
        """The objects of frame ``seq``, waiting for it up to 5 s; None when it never came."""
        deadline = time.monotonic() + 5
        while True:
            with self.lock:
                if seq in self.frames:
                    return self.frames[seq]
                if self.newest > seq or time.monotonic() > deadline:
                    return None
            time.sleep(0.005)

    def close(self):
        self.stop = True
        self.thread.join()
        self.client.close()


class ObjectDeltas(WithDaemon, unittest.TestCase):
    # The index pushes two boxes from about 1 s to 2 s; the scenario starts over every 4 s.
    ARGS = ["--glove", "sim:press-two-boxes", "--tracker", "sim:press-two-boxes"]

    def test_latest_clients_that_skip_frames_end_with_the_daemons_scene(self):
        ref = Reference(self.tcp)
        try:
            whole = handd_client.Client(self.tcp, name="py-deltas-20hz",
                                        subscription=handd_client.subscription(max_rate_hz=20.0))
            folded = handd_client.Client(self.tcp, name="py-deltas-slow", complete_objects=False,
                                         subscription=handd_client.subscription(max_rate_hz=0.0))
            mine = handd_client.KeptScene()  # from what `folded` hands out alone
            seen_whole, seen_folded, changed, folded_in = [], [], 0, 0
            end = time.monotonic() + 6.0
            frames_whole = whole.frames(timeout=2.0, newest=True)
            frames_folded = folded.frames(timeout=2.0, newest=True)
            reads = 0
            while time.monotonic() < end:
                f = next(frames_whole)
                self.assertNotEqual(f.objects_scope, pb.OBJECTS_SCOPE_CHANGED)
                seen_whole.append((f.seq, raw(f.objects)))
                g = next(frames_folded)
                if g.objects_scope == pb.OBJECTS_SCOPE_CHANGED:
                    changed += 1
                    folded_in += g.objects_base_seq + 1 < g.seq
                self.assertNotEqual(mine.apply(g), "lost", "seq %d" % g.seq)
                seen_folded.append((g.seq, raw(mine.objects)))
                reads += 1
                if reads % 10 == 0:
                    folded.ping()  # frames read while it waits are not handed out
                time.sleep(0.03)
            for who, c in (("20 Hz", whole), ("slow", folded)):
                self.assertTrue(c.kept_scene.current, who)
                seen = seen_whole if c is whole else seen_folded
                seen.append((c.kept_scene.seq, raw(c.kept_scene.objects)))
            whole.close()
            folded.close()
            self.assertGreater(len(seen_whole), 50)
            for who, seen in (("20 Hz", seen_whole), ("slow", seen_folded)):
                for seq, objects in seen:
                    want = ref.objects(seq)
                    self.assertIsNotNone(want, "%s: the reference has no frame %d" % (who, seq))
                    self.assertEqual(objects, want, "%s at seq %d" % (who, seq))
            self.assertGreater(changed, 0, "the daemon sent no deltas")
            self.assertGreater(folded_in, 0, "no frame folded in changes of frames skipped")
        finally:
            ref.close()


if __name__ == "__main__":
    unittest.main(verbosity=2)
