#!/usr/bin/env python3
"""Writes frames into a pandas-friendly CSV file or a NumPy structured array (.npy).

    PYTHONPATH=build/release/clients/python python3 clients/python/examples/to_table.py \
        --connect tcp://127.0.0.1:7464 --count 1000 --out frames.csv     # or frames.npy

    import pandas; pandas.read_csv("frames.csv")
    import numpy; numpy.load("frames.npy")      # fields as in the CSV header

The columns are those of `handlog convert --all-objects` without its last, objects_scope
(every row here has every object, which the client keeps from the object deltas): seq, tick,
time_s, tick_monotonic_ns, glove_age_ns, tracker_age_ns, then per sensor sI_state, sI_transition, sI_object, sI_mu,
sI_penetration, then per object oID_x, oID_y, oID_z, oID_qw, oID_qx, oID_qy, oID_qz,
oID_grasp. From a daemon that drives two hands (protocol minor 9) hand 1's columns follow hand
0's sensors (h1_glove_age_ns, h1_tracker_age_ns, then h1_sI_state .. h1_sI_penetration) and an
oID_hand column each object's oID_grasp, as handlog's. States are short names in the CSV (FREE, CONTACT, ...) and enum numbers in the
array; mu is inf when Fc is zero. Every frame is asked for (EVERY_FRAME delivery) and a
frames_dropped event, if the daemon had to drop some, is reported on stderr.
"""

import argparse
import csv
import sys

import handd_client
from handd_client import handd_pb2 as pb


def short(enum, value, prefix):
    return enum.Name(value)[len(prefix):] if value in enum.values() else str(value)


def columns(welcome):
    models = handd_client.welcome_hands(welcome)
    cols = ["seq", "tick", "time_s", "tick_monotonic_ns", "glove_age_ns", "tracker_age_ns"]
    for h, model in enumerate(models):
        p = "h%d_" % h if h else ""
        if h:
            cols += [p + "glove_age_ns", p + "tracker_age_ns"]
        for i in range(len(model.sensors)):
            cols += ["%ss%d_%s" % (p, i, c) for c in ("state", "transition", "object", "mu",
                                                      "penetration")]
    cells = ("x", "y", "z", "qw", "qx", "qy", "qz", "grasp") + (("hand",) if len(models) > 1 else ())
    for o in welcome.scene.objects:
        cols += ["o%d_%s" % (o.id, c) for c in cells]
    return cols


def sensor_cells(sensors, n, names):
    r = []
    for i in range(n):
        if i < len(sensors):
            s = sensors[i]
            r += [short(pb.SensorState, s.state, "SENSOR_STATE_") if names else s.state,
                  short(pb.Transition, s.transition, "TRANSITION_") if names else s.transition,
                  s.object_id, s.mu, s.residual_penetration]
        else:
            r += ["" if names else 0, "" if names else 0, -1, float("nan"), float("nan")]
    return r


def row(frame, welcome, names):
    """One frame as a list in columns() order; enums as names if ``names``, else numbers."""
    models = handd_client.welcome_hands(welcome)
    hands = handd_client.frame_hands(frame, welcome)
    r = [frame.seq, frame.tick, frame.time_s, frame.tick_monotonic_ns, frame.glove.age_ns,
         frame.tracker.age_ns]
    r += sensor_cells(frame.sensors, len(models[0].sensors), names)
    for h in range(1, len(models)):
        hand = hands[h] if h < len(hands) else pb.HandFrame()
        r += [hand.glove.age_ns, hand.tracker.age_ns]
        r += sensor_cells(hand.sensors, len(models[h].sensors), names)
    two = len(models) > 1
    by_id = {o.id: o for o in frame.objects}
    for w in welcome.scene.objects:
        o = by_id.get(w.id)
        if o is None:
            r += [float("nan")] * 7 + ["" if names else 0] + ([0] if two else [])
            continue
        p, q = o.world_from_object.position, o.world_from_object.orientation
        r += [p.x, p.y, p.z, q.w, q.x, q.y, q.z,
              short(pb.GraspState, o.grasp, "GRASP_STATE_") if names else o.grasp]
        if two:
            r.append(o.hand)
    return r


def numpy_dtype(cols):
    import numpy as np
    kinds = {"seq": np.uint64, "tick": np.uint64, "tick_monotonic_ns": np.int64,
             "glove_age_ns": np.int64, "tracker_age_ns": np.int64}
    dtype = []
    for c in cols:
        if c in kinds:
            dtype.append((c, kinds[c]))
        elif c.endswith(("_state", "_transition", "_grasp")):
            dtype.append((c, np.int8))
        elif c.endswith(("_object", "_hand")):
            dtype.append((c, np.int32))
        else:
            dtype.append((c, np.float64))
    return np.dtype(dtype)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--connect", default="", help="tcp://HOST:PORT or unix:PATH")
    ap.add_argument("--count", type=int, default=1000, help="frames to write (default 1000)")
    ap.add_argument("--out", required=True, help="FILE.csv or FILE.npy")
    args = ap.parse_args()
    as_numpy = args.out.endswith(".npy")
    if as_numpy:
        import numpy as np  # optional: only for .npy

    sub = handd_client.subscription(contents=["sensors", "objects"], every_frame=True)
    try:
        client = handd_client.Client(args.connect, name="to_table.py", subscription=sub)
    except handd_client.ClientError as e:
        print("to_table.py: %s" % e, file=sys.stderr)
        return 1

    def on_event(event):
        if event.HasField("frames_dropped"):
            print("to_table.py: the daemon dropped %d frames (%d..%d)" % (
                event.frames_dropped.count, event.frames_dropped.first_seq,
                event.frames_dropped.last_seq), file=sys.stderr)

    with client:
        cols = columns(client.welcome)
        rows = []
        for frame in client.frames(timeout=5.0, on_event=on_event):
            rows.append(row(frame, client.welcome, names=not as_numpy))
            if len(rows) >= args.count:
                break
    if as_numpy:
        np.save(args.out, np.array([tuple(r) for r in rows], dtype=numpy_dtype(cols)))
    else:
        with open(args.out, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            w.writerows(rows)
    print("to_table.py: %d frames written to %s" % (len(rows), args.out), file=sys.stderr)
    return 0 if len(rows) == args.count else 1


if __name__ == "__main__":
    sys.exit(main())
