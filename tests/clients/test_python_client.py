#!/usr/bin/env python3
"""The Python client against the real daemon: framing, endpoints, handshake, frames and
events, ping, authorised and refused controls, and both examples run as a user would.

Run by CTest with PYTHONPATH=<build>/clients/python, HANDD_BIN and HANDD_EXAMPLES set."""

import csv
import os
import random
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import handd_client
from handd_client import handd_pb2 as pb
from handd_client.framing import DelimitedReader, FramingError, encode_varint

HANDD = os.environ.get("HANDD_BIN", "handd")
EXAMPLES = os.environ.get("HANDD_EXAMPLES", "")
SOURCE = os.environ.get("HANDD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def free_port():
    # Below the ephemeral range, as tests/unit/harness/listen_port.hpp says why.
    for _ in range(200):
        port = random.randint(20000, 32767)
        with socket.socket() as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
            return port
    raise RuntimeError("no free loopback port in 20000-32767")


class Framing(unittest.TestCase):
    def test_varints_of_the_protocol_doc(self):
        self.assertEqual(encode_varint(4), b"\x04")
        self.assertEqual(encode_varint(300), b"\xac\x02")
        m = pb.ClientMessage()
        m.ping.client_time_ns = 5
        self.assertEqual(handd_client.encode_delimited(m), bytes.fromhex("041a020805"))

    def test_round_trip_byte_by_byte(self):
        bodies = [b"", b"x", b"a" * 127, b"b" * 128, b"c" * 300, b"d" * 70000]
        stream = b"".join(encode_varint(len(b)) + b for b in bodies)
        r = DelimitedReader()
        out = []
        for i in range(len(stream)):
            r.feed(stream[i:i + 1])
            while True:
                body = r.next()
                if body is None:
                    break
                out.append(body)
        self.assertEqual(out, bodies)
        self.assertEqual(r.buffered(), 0)

    def test_length_cap_and_malformed_varint(self):
        r = DelimitedReader(max_message_bytes=1000)
        r.feed(encode_varint(1001))
        with self.assertRaises(FramingError):
            r.next()
        r = DelimitedReader()
        r.feed(b"\xff" * 11)
        with self.assertRaises(FramingError):
            r.next()

    def test_endpoints(self):
        parse = handd_client.parse_endpoint
        self.assertEqual(parse("tcp://127.0.0.1:7464"), (socket.AF_INET, ("127.0.0.1", 7464)))
        self.assertEqual(parse("tcp://[::1]:9"), (socket.AF_INET6, ("::1", 9)))
        self.assertEqual(parse("unix:/run/handd/handd.sock"),
                         (socket.AF_UNIX, "/run/handd/handd.sock"))
        self.assertEqual(parse("unix:///tmp/x.sock")[1], "/tmp/x.sock")
        self.assertEqual(parse(""), (socket.AF_INET, ("127.0.0.1", 7464)))
        for bad in ("tcp://host", "tcp://h:0", "tcp://h:99999", "http://x:1", "unix:"):
            with self.assertRaises(ValueError, msg=bad):
                parse(bad)


def record(field, body):
    """A length-delimited field of a message, encoded by hand."""
    return encode_varint((field << 3) | 2) + encode_varint(len(body)) + body


def frame_body(seq, tick=0):
    f = pb.Frame()
    f.seq = seq
    f.tick = tick
    return f.SerializeToString()


class NewestFrames(unittest.TestCase):
    """frames(newest=True) skips frames by what protobuf would parse, not by a first byte."""

    def script(self):
        event = pb.Event(monotonic_ns=42).SerializeToString()
        pong = pb.Pong(client_time_ns=77).SerializeToString()
        return [
            record(2, frame_body(1)),
            # Starts like a frame (0x12) but sets event last: it parses as the event.
            record(2, frame_body(2)) + record(3, event),
            record(15, b"") + record(2, frame_body(3)),  # an unknown field, then a frame
            record(2, frame_body(4)) + b"\x18\x07",  # event as a varint: an unknown field
            record(2, frame_body(5)) + record(2, frame_body(0, 50)),  # merged: seq 5, tick 50
            record(2, frame_body(6)) + record(5, pong),  # the pong
            record(2, frame_body(8)),
        ]

    def test_the_frame_check_of_the_scripts_messages(self):
        frame = pb.ServerMessage.FRAME_FIELD_NUMBER
        verdicts = [handd_client.framing.only_records_of(m, frame) for m in self.script()]
        self.assertEqual(verdicts, [True, False, False, False, True, False, True])
        for m in self.script():  # and what each parses as, which the check never contradicts
            parsed = pb.ServerMessage.FromString(m)
            if handd_client.framing.only_records_of(m, frame):
                self.assertTrue(parsed.HasField("frame"))
        self.assertEqual(pb.ServerMessage.FromString(self.script()[1]).WhichOneof("msg"), "event")
        self.assertEqual(pb.ServerMessage.FromString(self.script()[5]).WhichOneof("msg"), "pong")
        self.assertFalse(handd_client.framing.only_records_of(b"", frame))
        self.assertFalse(handd_client.framing.only_records_of(record(2, b"abc")[:-1], frame))

    def test_skipped_frames_keep_their_events(self):
        listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        path = os.path.join(tempfile.mkdtemp(prefix="handd-py-newest-"), "s.sock")
        listener.bind(path)
        listener.listen(1)
        welcome = pb.ServerMessage()
        welcome.welcome.protocol_major = 1
        stream = handd_client.encode_delimited(welcome) + b"".join(
            encode_varint(len(m)) + m for m in self.script())

        def serve():
            conn, _ = listener.accept()
            conn.recv(65536)  # the Hello
            conn.sendall(stream)
            conn.recv(65536)  # until the client closes
            conn.close()

        server = threading.Thread(target=serve)
        server.start()
        try:
            events = []
            with handd_client.Client("unix:" + path) as c:
                frame = next(c.frames(timeout=2.0, on_event=events.append, newest=True))
            self.assertEqual(frame.seq, 8)
            self.assertEqual([e.monotonic_ns for e in events], [42])
        finally:
            server.join()
            listener.close()
            shutil.rmtree(os.path.dirname(path), ignore_errors=True)


class WithDaemon:
    """A test class's own handd on a free TCP port and a Unix socket; ARGS are its devices."""
    ARGS = ["--glove", "sim:roll-sphere", "--tracker", "sim:roll-sphere"]

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="handd-py-")
        cls.tcp = "tcp://127.0.0.1:%d" % free_port()
        cls.unix = "unix:" + os.path.join(cls.dir, "handd.sock")
        cls.log = open(os.path.join(cls.dir, "handd.log"), "w")
        cls.proc = subprocess.Popen(
            [HANDD, "--listen", cls.tcp, "--listen", cls.unix, "--rate", "1000"] +
            cls.args(cls.dir), stdout=cls.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 15
        while True:
            try:
                handd_client.Client(cls.tcp, timeout=1.0).close()
                handd_client.Client(cls.unix, timeout=1.0).close()
                return
            except handd_client.ClientError:
                if cls.proc.poll() is not None or time.monotonic() > deadline:
                    cls.tearDownClass()
                    raise RuntimeError("handd did not start: " + open(cls.log.name).read())
                time.sleep(0.05)

    @classmethod
    def args(cls, directory):
        return cls.ARGS

    @classmethod
    def tearDownClass(cls):
        cls.proc.terminate()
        try:
            cls.proc.wait(10)
        except subprocess.TimeoutExpired:
            cls.proc.kill()
            cls.proc.wait()
        cls.log.close()
        shutil.rmtree(cls.dir, ignore_errors=True)

class Daemon(WithDaemon, unittest.TestCase):
    def test_handshake_and_decimated_frames_of_the_contents_asked(self):
        sub = handd_client.subscription(contents=["sensors", "objects"], decimation=10)
        with handd_client.Client(self.tcp, subscription=sub) as c:
            self.assertEqual(c.welcome.protocol_major, 1)
            self.assertEqual(c.welcome.tick_rate_hz, 1000.0)
            self.assertEqual(len(c.welcome.hand.sensors), 15)
            self.assertEqual(c.welcome.scene.objects[0].shape.kind, pb.SHAPE_KIND_SPHERE)
            self.assertEqual(c.welcome.subscription.decimation, 10)
            frames = []
            for f in c.frames(timeout=3.0):
                frames.append(f)
                if len(frames) == 20:
                    break
            self.assertEqual(len(frames), 20)
            for f in frames:
                self.assertEqual(f.seq % 10, 0)
                self.assertEqual(len(f.sensors), 15)
                self.assertEqual(len(f.objects), 1)
                self.assertFalse(f.HasField("measured"))
                self.assertEqual(len(f.openxr_joints), 0)
            self.assertTrue(all(b.seq > a.seq for a, b in zip(frames, frames[1:])))

    def test_latest_at_a_display_rate_and_the_newest_frame_after_a_pause(self):
        sub = handd_client.subscription(contents=["objects"], max_rate_hz=50)
        with handd_client.Client(self.tcp, subscription=sub) as c:
            self.assertEqual(c.welcome.subscription.max_rate_hz, 50)
            frames = []
            for f in c.frames(timeout=3.0):
                frames.append(f)
                if len(frames) == 26:
                    break
            # 25 intervals of 20 ms at 50 Hz: 0.5 s of ticks, not 25 consecutive ticks.
            span_s = (frames[-1].tick_monotonic_ns - frames[0].tick_monotonic_ns) / 1e9
            self.assertGreater(span_s, 0.45)
            self.assertLess(span_s, 0.75)
            # The schedule spaces frames by the ticks' time (never sooner than 7/8 of 20 ms
            # after the last); a tick the loop missed makes no seq, so seq alone may step less.
            gaps = [(b.seq - a.seq, (b.tick_monotonic_ns - a.tick_monotonic_ns) / 1e6)
                    for a, b in zip(frames, frames[1:])]
            self.assertTrue(all(ms >= 15.0 for _, ms in gaps), gaps)
        with self.assertRaises(ValueError):
            handd_client.subscription(max_rate_hz=-1)
        with self.assertRaises(ValueError):
            handd_client.subscription(every_frame=True, max_rate_hz=60)
        # Unpaced, every tick wanted, then 300 ms without reading: over TCP frames wait in
        # this side's receive buffer. newest skips them: the frame it yields is younger than
        # the pause, the plain one is not. (Paced, the default, one frame waits: below.)
        with handd_client.Client(self.tcp, subscription=handd_client.subscription(
                contents=["objects"], paced=False)) as c:
            next(c.frames(timeout=3.0))
            time.sleep(0.3)
            plain = next(c.frames(timeout=3.0))
            age_plain_ms = (time.monotonic_ns() - plain.tick_monotonic_ns) / 1e6
            before = next(c.frames(timeout=3.0))
            time.sleep(0.3)
            newest = next(c.frames(timeout=3.0, newest=True))
            age_newest_ms = (time.monotonic_ns() - newest.tick_monotonic_ns) / 1e6
            self.assertGreater(age_plain_ms, 200, "the pause left no frame waiting")
            self.assertLess(age_newest_ms, 100)
            # It stopped at what had arrived: about the pause's 300 ticks on, not a reading
            # on and on while the stream flows.
            self.assertGreater(newest.seq - before.seq, 200)
            self.assertLess(newest.seq - before.seq, 1000)

    def test_paced_latest_leaves_one_frame_waiting_after_a_pause(self):
        # Paced (minor 4): the client says FrameRead for each frame it parses, and the daemon
        # writes the next only then. After 300 ms without reading, one frame waited (written
        # at the tick after the last read), and the one after it is fresh, 300 ticks on: not
        # the next seq, as a plain reader of an unpaced TCP stream gets.
        sub = handd_client.subscription(contents=["objects"], paced=True)
        self.assertEqual(handd_client.subscription(contents=["objects"]), sub, "the default")
        self.assertFalse(handd_client.subscription(every_frame=True).paced)
        self.assertFalse(handd_client.subscription(no_frames=True).paced)
        with handd_client.Client(self.tcp, subscription=sub) as c:
            self.assertTrue(c.welcome.subscription.paced)
            frames = c.frames(timeout=3.0)
            next(frames)
            time.sleep(0.3)
            waited = next(frames)
            age_waited_ms = (time.monotonic_ns() - waited.tick_monotonic_ns) / 1e6
            fresh = next(frames)
            age_fresh_ms = (time.monotonic_ns() - fresh.tick_monotonic_ns) / 1e6
            self.assertGreater(age_waited_ms, 200, "no frame was held for the pause")
            self.assertLess(age_fresh_ms, 100)
            self.assertGreater(fresh.seq - waited.seq, 200)
            # And a stream, one FrameRead a frame.
            seqs = [next(frames).seq for _ in range(50)]
            self.assertEqual(seqs, sorted(set(seqs)))
        with self.assertRaises(ValueError):
            handd_client.subscription(every_frame=True, paced=True)

    def test_protocol_version_is_the_trees(self):
        with open(os.path.join(SOURCE, "wire", "version.hpp")) as f:
            text = f.read()
        self.assertIn("kProtocolMajor = %d;" % handd_client.PROTOCOL_MAJOR, text)
        self.assertIn("kProtocolMinor = %d;" % handd_client.PROTOCOL_MINOR, text)
        with handd_client.Client(self.tcp) as c:
            self.assertEqual(c.welcome.protocol_minor, handd_client.PROTOCOL_MINOR)

    def test_every_frame_over_unix_has_no_gaps_and_events_arrive(self):
        sub = handd_client.subscription(every_frame=True)
        with handd_client.Client(self.unix, subscription=sub) as c:
            seqs, events = [], []
            deadline = time.monotonic() + 12  # the scenario grasps within 8.5 s
            for m in c.messages(timeout=3.0):
                if m.HasField("frame"):
                    seqs.append(m.frame.seq)
                elif m.HasField("event"):
                    events.append(m.event)
                if (events and len(seqs) >= 500) or time.monotonic() > deadline:
                    break
            self.assertGreaterEqual(len(seqs), 500)
            self.assertEqual(seqs, list(range(seqs[0], seqs[0] + len(seqs))))
            self.assertTrue(any(e.HasField("grasp") for e in events), events)

    def test_ping_offset_is_within_a_round_trip_of_this_hosts_clock(self):
        with handd_client.Client(self.tcp) as c:
            offset, rtt = min((c.ping() for _ in range(5)), key=lambda p: p[1])
            self.assertGreater(rtt, 0)
            self.assertLess(rtt, 1e9)
            # The daemon and this process both read this host's CLOCK_MONOTONIC.
            self.assertLessEqual(abs(offset), rtt + 1_000_000)
            # Frames read while waiting for the Pong are kept, not dropped.
            f = next(c.frames(timeout=3.0))
            self.assertGreater(f.seq, 0)

    def test_control_authorised_over_unix_refused_over_tcp(self):
        with handd_client.Client(self.unix, subscription=handd_client.subscription(
                no_frames=True)) as c:
            status = c.status()
            self.assertEqual(status.loop.tick_rate_hz, 1000.0)
            self.assertEqual(len(status.scene.objects), 1)
            reply = c.set_parameter("kt", 0.25)
            self.assertTrue(reply.ok, reply.message)
            self.assertAlmostEqual(c.status().params.kt, 0.25)
        with handd_client.Client(self.tcp) as c:
            with self.assertRaises(handd_client.ControlRefused) as refused:
                c.status()
            self.assertIn("not authorised", refused.exception.reply.message)
            self.assertEqual(c.ping()[1] > 0, True)  # the connection stays open

    def test_the_tracker_filter_is_set_at_run_time_and_frames_carry_both_wrists(self):
        with handd_client.Client(self.unix) as c:
            f = next(c.frames(timeout=3.0))
            self.assertFalse(f.wrist.filter_on)  # off by default
            self.assertEqual(f.wrist.raw, f.wrist.filtered)
            self.assertTrue(c.set_parameter("tracker.beta", 12.5).ok)
            reply = c.set_parameter("tracker.filter", "one-euro")
            self.assertTrue(reply.ok, reply.message)
            params = c.status().params
            self.assertEqual(params.tracker_filter, pb.TRACKER_FILTER_ONE_EURO)
            self.assertAlmostEqual(params.tracker_beta, 12.5)
            on = next(f for f in c.frames(timeout=3.0) if f.wrist.filter_on)
            self.assertEqual(on.measured.world_from_wrist, on.wrist.filtered)
            self.assertTrue(on.wrist.HasField("raw"))
            with self.assertRaises(handd_client.ControlRefused) as refused:
                c.set_parameter("tracker.min_cutoff", 0.0)
            self.assertIn("tracker.min_cutoff: expected a number in [0.01, 1000] Hz",
                          refused.exception.reply.message)
            self.assertTrue(c.set_parameter("tracker.filter", "off").ok)

    def test_wrong_major_version_is_refused_with_the_reason(self):
        s = socket.create_connection(("127.0.0.1", int(self.tcp.rsplit(":", 1)[1])))
        m = pb.ClientMessage()
        m.hello.protocol_major = 2
        s.sendall(handd_client.encode_delimited(m))
        r = DelimitedReader()
        reply = None
        while reply is None:
            data = s.recv(65536)
            self.assertTrue(data, "closed before a Goodbye")
            r.feed(data)
            body = r.next()
            if body is not None:
                reply = pb.ServerMessage.FromString(body)
        s.close()
        self.assertEqual(reply.goodbye.reason, pb.GOODBYE_REASON_VERSION_MISMATCH)

    def run_example(self, *args):
        env = dict(os.environ)
        return subprocess.run([sys.executable, os.path.join(EXAMPLES, args[0])] + list(args[1:]),
                              capture_output=True, text=True, timeout=60, env=env)

    def test_live_example_prints_poses_and_sensor_states(self):
        r = self.run_example("live.py", "--connect", self.tcp, "--count", "5", "--rate", "50")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [l for l in r.stdout.splitlines() if l.startswith("seq ")]
        self.assertEqual(len(lines), 5, r.stdout)
        self.assertIn("clock offset", r.stdout)
        for l in lines:
            states = l.split("sensors ")[1].split()[0]
            self.assertEqual(len(states), 15)
            self.assertTrue(set(states) <= set(".CT"), states)
            self.assertRegex(l, r"object 1 at \([+-]\d\.\d{4} [+-]\d\.\d{4} [+-]\d\.\d{4}\)")
            self.assertRegex(l, r"(FREE_HAND|GRASPING|SECURE_GRASP)$")

    def test_table_example_writes_csv_and_numpy(self):
        out = os.path.join(self.dir, "frames.csv")
        r = self.run_example("to_table.py", "--connect", self.unix, "--count", "300", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 300)
        seqs = [int(row["seq"]) for row in rows]
        self.assertEqual(seqs, list(range(seqs[0], seqs[0] + 300)))
        self.assertIn(rows[0]["s0_state"], ("FREE", "CORRECTION", "CONTACT"))
        self.assertAlmostEqual(float(rows[-1]["o1_qw"]) ** 2 + float(rows[-1]["o1_qx"]) ** 2 +
                               float(rows[-1]["o1_qy"]) ** 2 + float(rows[-1]["o1_qz"]) ** 2, 1.0,
                               places=6)
        try:
            import numpy
        except ImportError:
            self.skipTest("python3-numpy not installed")
        npy = os.path.join(self.dir, "frames.npy")
        r = self.run_example("to_table.py", "--connect", self.tcp, "--count", "100", "--out", npy)
        self.assertEqual(r.returncode, 0, r.stderr)
        a = numpy.load(npy)
        self.assertEqual(a.shape, (100,))
        self.assertEqual(list(a.dtype.names[:6]), ["seq", "tick", "time_s", "tick_monotonic_ns",
                                                   "glove_age_ns", "tracker_age_ns"])
        self.assertTrue((numpy.diff(a["seq"].astype(numpy.int64)) == 1).all())
        self.assertTrue(set(numpy.unique(a["s2_state"])) <= {1, 2, 3})


class SceneChanges(WithDaemon, unittest.TestCase):
    """A scene of its own from a file (so no scenario loads its scene again meanwhile)."""

    @classmethod
    def args(cls, directory):
        scene = os.path.join(directory, "scene.toml")
        with open(scene, "w") as f:
            f.write('[[object]]\nid = 1\nshape = "sphere"\nradius = 0.03\n'
                    'position = [0.0, 0.1, 0.0]\n')
        return ["--glove", "sim:still-hand", "--tracker", "sim:still-hand", "--scene", scene]

    def test_a_loaded_scene_is_told_before_its_first_frame_and_kept_in_scene(self):
        sub = handd_client.subscription(contents=["objects"], every_frame=True)
        with handd_client.Client(self.unix, subscription=sub) as c, \
                handd_client.Client(self.unix, subscription=handd_client.subscription(
                    no_frames=True)) as ctl:
            self.assertEqual([o.id for o in c.scene.objects], [1])
            box = pb.Object(id=31, mu_max=0.5)
            box.shape.kind = pb.SHAPE_KIND_BOX
            box.shape.half_extents.x, box.shape.half_extents.y = 0.02, 0.03
            box.shape.half_extents.z = 0.04
            box.world_from_object.position.x = 0.25
            box.world_from_object.orientation.w = 1.0
            ctl.load_scene([box])
            change = None
            for m in c.messages(timeout=3.0):
                if m.HasField("event") and m.event.HasField("scene_changed"):
                    change = m.event.scene_changed
                    self.assertEqual([o.id for o in c.scene.objects], [31])
                    continue
                if not m.HasField("frame"):
                    continue
                seen = [o.id for o in m.frame.objects]
                if change is not None and m.frame.seq >= change.first_seq:
                    self.assertEqual(seen, [31])
                    break
                self.assertEqual(seen, [1], "a frame of the new scene before the event")
            self.assertIsNotNone(change, "no SceneChanged")
            told = change.scene.objects[0]
            self.assertEqual(told.shape.kind, pb.SHAPE_KIND_BOX)
            self.assertAlmostEqual(told.shape.half_extents.z, 0.04)
            self.assertAlmostEqual(told.world_from_object.position.x, 0.25)
            self.assertAlmostEqual(told.mu_max, 0.5)
            self.assertEqual(c.scene, change.scene)
            # Read ahead while waiting for a reply, the event still updates scene in order.
            box.id = 32
            ctl.load_scene([box])
            c.ping()  # the event, read meanwhile, waits among the pending messages
            frames = c.frames(timeout=3.0)
            while [o.id for o in next(frames).objects] != [32]:
                pass
            self.assertEqual([o.id for o in c.scene.objects], [32])


if __name__ == "__main__":
    unittest.main(verbosity=2)
