#!/usr/bin/env python3
"""Prints each object's pose and grasp state and every sensor's state, live.

    PYTHONPATH=build/release/clients/python python3 clients/python/examples/live.py \
        --connect tcp://127.0.0.1:7464 --rate 10 --count 20

Sensor states, one letter per sensor: '.' FREE, 'C' CORRECTION, 'T' CONTACT (touching).
"""

import argparse
import sys

import handd_client
from handd_client import handd_pb2 as pb

STATE_LETTER = {pb.SENSOR_STATE_FREE: ".", pb.SENSOR_STATE_CORRECTION: "C",
                pb.SENSOR_STATE_CONTACT: "T"}


def grasp_name(value):
    return pb.GraspState.Name(value).replace("GRASP_STATE_", "") if value in \
        pb.GraspState.values() else str(value)


def line(frame):
    sensors = "".join(STATE_LETTER.get(s.state, "?") for s in frame.sensors)
    objects = []
    for o in frame.objects:
        p = o.world_from_object.position
        q = o.world_from_object.orientation
        objects.append("object %d at (%+.4f %+.4f %+.4f) q(%+.3f %+.3f %+.3f %+.3f) %s" % (
            o.id, p.x, p.y, p.z, q.w, q.x, q.y, q.z, grasp_name(o.grasp)))
    return "seq %d t %.3f s  sensors %s  %s" % (frame.seq, frame.time_s, sensors,
                                              "  ".join(objects))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--connect", default="", help="tcp://HOST:PORT or unix:PATH")
    ap.add_argument("--rate", type=float, default=10.0, help="lines per second (default 10)")
    ap.add_argument("--count", type=int, default=0, help="stop after N frames (0: never)")
    args = ap.parse_args()

    # Only what is printed, at the rate printed: LATEST at max_rate_hz, each frame the newest
    # when due. A daemon older than protocol minor 2 ignores the rate (its Welcome echoes 0):
    # then a decimation from its tick rate instead.
    def connect(sub):
        return handd_client.Client(args.connect, name="live.py", subscription=sub)

    contents = ["sensors", "objects"]
    try:
        client = connect(handd_client.subscription(contents=contents, max_rate_hz=args.rate))
        if args.rate > 0 and client.welcome.subscription.max_rate_hz == 0:
            tick_hz = client.welcome.tick_rate_hz or 1000.0
            client.close()
            client = connect(handd_client.subscription(
                contents=contents, decimation=max(1, int(round(tick_hz / args.rate)))))
    except handd_client.ClientError as e:
        print("live.py: %s" % e, file=sys.stderr)
        return 1
    with client:
        offset, rtt = client.ping()
        print("connected to handd %s at %.0f Hz; clock offset %+.3f ms (rtt %.3f ms)" % (
            client.welcome.daemon_version, client.welcome.tick_rate_hz, offset / 1e6, rtt / 1e6))
        n = 0

        def event(e):
            print("event", str(e).replace("\n", " "))

        # newest: printing is slower than reading, so each line is the newest frame received.
        for frame in client.frames(timeout=5.0, on_event=event, newest=True):
            print(line(frame), flush=True)
            n += 1
            if args.count and n >= args.count:
                return 0
        if client.goodbye is not None:
            print("live.py: server said goodbye: %s" % client.goodbye.message, file=sys.stderr)
    return 0 if n else 1


if __name__ == "__main__":
    sys.exit(main())
