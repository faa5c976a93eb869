#!/usr/bin/env python3
"""The Python client's kept scene (protocol minor 8, object deltas) on hand-built frames and
against a scripted server: COMPLETE replaces, CHANGED applies on its base only, a missed base
asks for the scene once, frames skipped unparsed still count, a long run ends exact.

Run by CTest with PYTHONPATH=<build>/clients/python."""

import os
import random
import shutil
import socket
import tempfile
import threading
import unittest

import handd_client
from handd_client import handd_pb2 as pb
from handd_client import scene as kept
from handd_client.framing import DelimitedReader, encode_varint


def obj(object_id, version):
    """An object whose every field says its id and version."""
    o = pb.ObjectFrame(id=object_id)
    o.world_from_object.position.x = object_id + version
    o.world_from_object.position.y = -version
    o.world_from_object.orientation.w = 1.0
    o.world_from_object.orientation.z = version * 1e-3
    o.linear_increment.x = version * 1e-6
    o.angular_increment.y = object_id * 1e-7
    o.grasp = pb.GRASP_STATE_GRASPING if int(version) % 2 else pb.GRASP_STATE_FREE_HAND
    return o


def complete(seq, objects, scope=pb.OBJECTS_SCOPE_COMPLETE):
    f = pb.Frame(seq=seq, tick=seq, objects_scope=scope)
    f.objects.extend(objects)
    return f


def changed(seq, base, objects):
    f = complete(seq, objects, pb.OBJECTS_SCOPE_CHANGED)
    f.objects_base_seq = base
    return f


def raw(o):
    return o.SerializeToString(deterministic=True)


class KeptSceneCases(unittest.TestCase):
    def test_complete_then_changed(self):
        s = kept.KeptScene()
        self.assertFalse(s.current)
        self.assertEqual(s.apply(complete(10, [obj(7, 1), obj(3, 1), obj(5, 1)])), kept.REPLACED)
        self.assertEqual([o.id for o in s.objects], [7, 3, 5])
        self.assertEqual(s.apply(changed(11, 10, [obj(5, 2)])), kept.APPLIED)
        self.assertEqual([raw(o) for o in s.objects], [raw(obj(7, 1)), raw(obj(3, 1)), raw(obj(5, 2))])
        self.assertEqual(s.apply(changed(13, 11, [])), kept.APPLIED)
        self.assertEqual(s.seq, 13)
        self.assertEqual(raw(s.find(5)), raw(obj(5, 2)))
        self.assertIsNone(s.find(4))

    def test_a_gap_loses_track_until_complete(self):
        s = kept.KeptScene()
        s.apply(complete(10, [obj(1, 1), obj(2, 1)]))
        self.assertEqual(s.apply(changed(12, 11, [obj(1, 5)])), kept.LOST)
        self.assertFalse(s.current)
        self.assertEqual(s.apply(changed(13, 12, [obj(2, 6)])), kept.WAITING)
        self.assertEqual([raw(o) for o in s.objects], [raw(obj(1, 1)), raw(obj(2, 1))])
        self.assertEqual(s.apply(complete(14, [obj(1, 7)])), kept.REPLACED)
        self.assertTrue(s.current)

    def test_fewer_objects_and_reused_ids(self):
        s = kept.KeptScene()
        s.apply(complete(1, [obj(1, 1), obj(2, 1), obj(3, 1)]))
        s.apply(complete(2, [obj(3, 4), obj(1, 4)]))
        self.assertIsNone(s.find(2))
        self.assertEqual(s.apply(changed(3, 2, [obj(1, 5)])), kept.APPLIED)
        self.assertEqual([raw(o) for o in s.objects], [raw(obj(3, 4)), raw(obj(1, 5))])
        self.assertEqual(s.apply(changed(4, 3, [obj(2, 5)])), kept.LOST)  # not in the scene

    def test_frames_before_minor_8_are_complete(self):
        s = kept.KeptScene()
        s.apply(complete(1, [obj(1, 1)], pb.OBJECTS_SCOPE_UNSPECIFIED))
        self.assertEqual(s.apply(complete(2, [obj(2, 1)], pb.OBJECTS_SCOPE_UNSPECIFIED)),
                         kept.REPLACED)
        self.assertEqual([o.id for o in s.objects], [2])

    def test_fill(self):
        s = kept.KeptScene()
        s.apply(complete(1, [obj(4, 1), obj(2, 1)]))
        f = changed(2, 1, [obj(2, 2)])
        s.apply(f)
        s.fill(f)
        self.assertEqual(raw(f), raw(complete(2, [obj(4, 1), obj(2, 2)])))

    def test_among_gives_the_ids_asked_in_scene_order(self):
        s = kept.KeptScene()
        s.apply(complete(1, [obj(4, 1), obj(2, 1), obj(9, 1)]))
        s.apply(changed(2, 1, [obj(9, 2), obj(4, 2)]))
        self.assertEqual([raw(o) for o in s.among({9, 77, 4})], [raw(obj(4, 2)), raw(obj(9, 2))])
        self.assertEqual(s.among(set()), [])

    def test_frame_objects_reads_what_a_parse_would(self):
        f = changed(9, 8, [obj(1, 1), obj(2, 2)])
        f.sensors.add().fc = 3.0
        f.measured.joint_angles.extend([0.5] * 20)
        f.time_s = 1.5
        body = pb.ServerMessage(frame=f).SerializeToString()
        got = kept.frame_objects(body)
        want = pb.Frame(seq=9, objects_scope=pb.OBJECTS_SCOPE_CHANGED, objects_base_seq=8)
        want.objects.extend([obj(1, 1), obj(2, 2)])
        self.assertEqual(raw(got), raw(want))
        self.assertIsNone(kept.frame_objects(body[:-1]))

    def test_a_long_run_of_skipped_frames_ends_with_the_daemons_scene(self):
        rng = random.Random(23)
        ids = list(range(0, 300, 2))
        truth = {i: obj(i, 0) for i in ids}
        sent = {}
        s = kept.KeptScene()
        last, first = 0, True
        for seq in range(1, 6001):
            if seq % 2000 == 0:  # a scene change: other ids, some reused
                ids = sorted(rng.sample(range(0, 400), 120))
                truth = {i: obj(i, 0) for i in ids}
                first = True
            for _ in range(3):
                i = rng.choice(ids)
                truth[i] = obj(i, seq + rng.random())
            if rng.random() < 0.85 and not first:
                continue  # not sent to this session
            if first:
                f = complete(seq, [truth[i] for i in ids])
                sent = {}
            else:
                f = changed(seq, last, [truth[i] for i in ids if sent.get(i) != raw(truth[i])])
            sent = {i: raw(truth[i]) for i in ids}
            first, last = False, seq
            self.assertIn(s.apply(f), (kept.REPLACED, kept.APPLIED))
        self.assertTrue(s.current)
        self.assertEqual(s.seq, last)
        self.assertEqual([raw(o) for o in s.objects], [raw(truth[i]) for i in ids])


class ScriptedServer:
    """One client on a Unix socket: its Hello read, a Welcome of ``minor`` and the script
    written at once, then what it sends kept until it closes."""

    def __init__(self, script, minor=handd_client.PROTOCOL_MINOR, tail=None):
        self.dir = tempfile.mkdtemp(prefix="handd-py-scene-")
        self.path = os.path.join(self.dir, "s.sock")
        self.listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.listener.bind(self.path)
        self.listener.listen(1)
        welcome = pb.ServerMessage()
        welcome.welcome.protocol_major = 1
        welcome.welcome.protocol_minor = minor
        self.stream = handd_client.encode_delimited(welcome) + b"".join(
            handd_client.encode_delimited(pb.ServerMessage(frame=f)) for f in script)
        if tail is not None:
            self.stream += handd_client.encode_delimited(tail)
        self.received = []
        self.thread = threading.Thread(target=self.serve)
        self.thread.start()

    def serve(self):
        conn, _ = self.listener.accept()
        conn.settimeout(5.0)
        reader = DelimitedReader()
        welcomed = False
        try:
            while True:
                data = conn.recv(65536)
                if not data:
                    break
                reader.feed(data)
                while True:
                    body = reader.next()
                    if body is None:
                        break
                    self.received.append(pb.ClientMessage.FromString(body))
                if not welcomed:
                    conn.sendall(self.stream)
                    welcomed = True
        except OSError:
            pass
        conn.close()

    def endpoint(self):
        return "unix:" + self.path

    def finish(self):
        self.thread.join()
        self.listener.close()
        shutil.rmtree(self.dir, ignore_errors=True)
        return self.received


def scene_requests(sent):
    return sum(1 for m in sent if m.HasField("scene_request"))


class ClientScene(unittest.TestCase):
    def test_hello_says_minor_10(self):
        server = ScriptedServer([])
        handd_client.Client(server.endpoint()).close()
        sent = server.finish()
        # object deltas (8), two hands (9), the read token (10)
        self.assertEqual(sent[0].hello.protocol_minor, 10)

    def test_skipped_frames_still_change_the_scene(self):
        server = ScriptedServer([
            complete(1, [obj(1, 1), obj(2, 1), obj(3, 1)]),
            changed(2, 1, [obj(1, 2)]),
            changed(3, 2, [obj(2, 3)]),
            changed(4, 3, [obj(3, 4)]),
        ])
        with handd_client.Client(server.endpoint()) as c:
            frames = c.frames(timeout=2.0, newest=True)
            f = next(frames)  # everything came in one read: 2 and 3 are skipped unparsed
            whole = complete(4, [obj(1, 2), obj(2, 3), obj(3, 4)])
            self.assertEqual(raw(f), raw(whole))
            self.assertTrue(c.kept_scene.current)
            self.assertEqual([raw(o) for o in c.kept_scene.objects], [raw(o) for o in whole.objects])
        self.assertEqual(scene_requests(server.finish()), 0)

    def test_without_complete_objects_frames_are_as_sent(self):
        server = ScriptedServer([complete(1, [obj(1, 1), obj(2, 1)]), changed(2, 1, [obj(2, 2)])])
        with handd_client.Client(server.endpoint(), complete_objects=False) as c:
            frames = c.frames(timeout=2.0)
            self.assertEqual(len(next(frames).objects), 2)
            self.assertEqual(raw(next(frames)), raw(changed(2, 1, [obj(2, 2)])))
            self.assertEqual(raw(c.kept_scene.find(1)), raw(obj(1, 1)))
        server.finish()

    def test_without_complete_objects_skipped_changes_are_folded_in(self):
        server = ScriptedServer([
            complete(1, [obj(1, 1), obj(2, 1), obj(3, 1)]),
            changed(2, 1, [obj(3, 2)]),
            changed(3, 2, [obj(1, 3), obj(3, 3)]),
            changed(4, 3, []),
        ])
        with handd_client.Client(server.endpoint(), complete_objects=False) as c:
            frame = next(c.frames(timeout=2.0))  # frame 1 alone, as sent
            self.assertEqual(frame.seq, 1)
            frame = next(c.frames(timeout=2.0, newest=True))  # 2 and 3 skipped for 4
            self.assertEqual(raw(frame), raw(changed(4, 1, [obj(1, 3), obj(3, 3)])))
        server.finish()

    def test_frames_read_while_waiting_for_a_reply_count_when_handed_out(self):
        # The Pong comes after three frames: they wait, and each is handed out as of itself.
        pong = pb.ServerMessage()
        pong.pong.client_time_ns = 0
        server = ScriptedServer([
            complete(1, [obj(1, 1), obj(2, 1)]),
            changed(2, 1, [obj(1, 2)]),
            changed(3, 2, [obj(2, 3)]),
        ], tail=pong)
        with handd_client.Client(server.endpoint()) as c:
            with self.assertRaises(handd_client.ClientError):
                c.ping(timeout=0.5)  # the scripted Pong's time is not this one's
            self.assertEqual(c.kept_scene.seq, 0)  # nothing handed out yet
            frames = c.frames(timeout=2.0)
            self.assertEqual(raw(next(frames)), raw(complete(1, [obj(1, 1), obj(2, 1)])))
            f2 = next(frames)
            self.assertEqual(raw(f2), raw(complete(2, [obj(1, 2), obj(2, 1)])))
            self.assertEqual(raw(next(frames)), raw(complete(3, [obj(1, 2), obj(2, 3)])))
        server.finish()

    def test_a_missed_change_asks_for_the_scene_once(self):
        server = ScriptedServer([
            complete(1, [obj(1, 1), obj(2, 1)]),
            changed(3, 2, [obj(1, 3)]),
            changed(4, 3, [obj(2, 4)]),
            changed(5, 4, [obj(2, 5)]),
        ])
        with handd_client.Client(server.endpoint(),
                                 subscription=handd_client.subscription(every_frame=True)) as c:
            frames = c.frames(timeout=2.0)
            seqs = [next(frames).seq for _ in range(4)]
            self.assertEqual(seqs, [1, 3, 4, 5])
            self.assertFalse(c.kept_scene.current)
            self.assertEqual(c.kept_scene.seq, 1)
        self.assertEqual(scene_requests(server.finish()), 1)

    def test_a_daemon_before_minor_8_is_not_asked(self):
        server = ScriptedServer([complete(1, [obj(1, 1)]), changed(3, 2, [obj(1, 3)])], minor=7)
        with handd_client.Client(server.endpoint(),
                                 subscription=handd_client.subscription(every_frame=True)) as c:
            frames = c.frames(timeout=2.0)
            next(frames)
            next(frames)
            self.assertFalse(c.kept_scene.current)
        self.assertEqual(scene_requests(server.finish()), 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
