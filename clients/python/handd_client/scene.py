"""The scene's objects kept from the frames' object deltas (protocol minor 8).

A daemon of minor 8 sends a frame's objects whole (``objects_scope`` COMPLETE: the first frame,
the first after a scene change or a SceneRequest) and otherwise only those that changed since
the frame it sent this session before (CHANGED, ``objects_base_seq``). docs/protocol.md,
"Object deltas"."""

from . import handd_pb2 as pb
from .framing import decode_varint

REPLACED = "replaced"  # COMPLETE (or a daemon before minor 8): the frame's objects are the scene
APPLIED = "applied"    # CHANGED on the frame applied last: its objects updated
LOST = "lost"          # CHANGED on another frame, or naming an unknown object: no longer current
WAITING = "waiting"    # CHANGED while not current: not applied until a COMPLETE frame


def carries_objects(subscription):
    """Whether the frames of ``subscription`` (a pb.Subscription) carry Frame.objects."""
    return not subscription.no_frames and (
        not subscription.contents or pb.CONTENT_OBJECTS in subscription.contents)


class KeptScene:
    """Every object of the daemon's scene (pb.ObjectFrame: pose, increments, grasp), from the
    frames of one session handed to ``apply`` in the order they came.

    ``objects``: the objects in scene order (the COMPLETE frame's), each as of the frame that
    last changed it; ``current``: they are the daemon's as of frame ``seq`` (a COMPLETE frame
    and every CHANGED one since were applied). A CHANGED frame whose ``objects_base_seq`` is
    not ``seq`` means a change was missed: ``current`` turns False and CHANGED frames wait for
    the next COMPLETE one (the Client asks the daemon for it, once)."""

    def __init__(self):
        self.clear()

    def clear(self):
        self.objects = []
        self._index = {}
        self.seq = 0
        self.current = False

    def find(self, object_id):
        """The pb.ObjectFrame of that id, or None."""
        i = self._index.get(object_id)
        return None if i is None else self.objects[i]

    def among(self, ids):
        """The objects of those ids (unknown ones left out), in scene order: looked up by id,
        not found by a walk of the scene, which costs a millisecond at 16,384 objects."""
        found = (self._index.get(i) for i in ids)
        return [self.objects[i] for i in sorted(i for i in found if i is not None)]

    def apply(self, frame):
        """One pb.Frame; returns REPLACED, APPLIED, LOST or WAITING."""
        if frame.objects_scope != pb.OBJECTS_SCOPE_CHANGED:
            # COMPLETE, UNSPECIFIED (before minor 8: every object each frame), or newer.
            self.objects = [_copy(o) for o in frame.objects]
            self._index = {o.id: i for i, o in enumerate(self.objects)}
            self.seq = frame.seq
            self.current = True
            return REPLACED
        if not self.current:
            return WAITING
        if frame.objects_base_seq != self.seq or any(o.id not in self._index for o in frame.objects):
            self.current = False
            return LOST
        for o in frame.objects:
            self.objects[self._index[o.id]] = _copy(o)
        self.seq = frame.seq
        return APPLIED

    def fill(self, frame):
        """``frame.objects`` replaced by every object kept, in scene order; the scope COMPLETE
        (base 0) when current, else left as the frame had it."""
        del frame.objects[:]
        frame.objects.extend(self.objects)
        if self.current:
            frame.objects_scope = pb.OBJECTS_SCOPE_COMPLETE
            frame.objects_base_seq = 0


class SceneStream:
    """A session's kept scene and what the frames handed out need of it: ``observe`` every
    frame handed out or skipped parsed, ``skipped`` the bytes of one skipped unparsed, in the
    order they came; ``hand_out`` each frame handed out. ``request()`` asks the daemon for
    the whole scene, once a loss until a COMPLETE frame."""

    def __init__(self, request):
        self.scene = KeptScene()
        self.keeping = False  # the session's frames carry objects
        self._request, self._requested = request, False
        # Since the last frame handed out: frames observed, ids their changes named, whether
        # one replaced the scene; and that frame's seq.
        self._observed, self._changed, self._replaced, self._handed_out = 0, set(), False, 0

    def observe(self, frame):
        if not self.keeping:
            return
        update = self.scene.apply(frame)
        self._observed += 1
        if update == REPLACED:
            self._requested = False
            self._replaced, self._changed = True, set()
        elif update == APPLIED:
            self._changed.update(o.id for o in frame.objects)
        elif update == LOST:
            self._lost()

    def skipped(self, body):
        if not self.keeping:
            return
        f = frame_objects(body)
        if f is None:  # unreadable: its changes are unknown
            self.scene.current = False
            self._lost()
        else:
            self.observe(f)

    def _lost(self):
        if not self._requested:
            self._requested = True
            self._request()

    def hand_out(self, frame, complete_objects):
        """Every object (``complete_objects``), or a delta on the frame handed out before,
        the changes of frames skipped since folded in."""
        if not self.keeping:
            return
        missed, replaced, changed = self._observed > 1, self._replaced, self._changed
        before, self._handed_out = self._handed_out, frame.seq
        self._observed, self._changed, self._replaced = 0, set(), False
        s = self.scene
        if frame.objects_scope != pb.OBJECTS_SCOPE_CHANGED or s.seq == 0:
            return
        if complete_objects or (missed and replaced and s.current):
            s.fill(frame)
        elif missed and s.current:
            del frame.objects[:]
            frame.objects.extend(s.among(changed))
            frame.objects_base_seq = before


def _copy(o):
    c = pb.ObjectFrame()
    c.CopyFrom(o)
    return c


_WANTED = (pb.Frame.SEQ_FIELD_NUMBER, pb.Frame.OBJECTS_FIELD_NUMBER,
           pb.Frame.OBJECTS_SCOPE_FIELD_NUMBER, pb.Frame.OBJECTS_BASE_SEQ_FIELD_NUMBER)


def frame_objects(body):
    """The seq and object fields of a ServerMessage that holds nothing but frame records
    (framing.only_records_of), as a pb.Frame without the rest: what the kept scene needs of a
    frame skipped unparsed. None when the bytes do not parse."""
    picked = bytearray()
    pos = 0
    while pos < len(body):
        tag = decode_varint(body, pos)
        length = tag and decode_varint(body, tag[1])
        if not length or length[1] + length[0] > len(body):
            return None
        start, pos = length[1], length[1] + length[0]
        if not _pick(body, start, pos, picked):
            return None
    f = pb.Frame()
    try:
        f.ParseFromString(bytes(picked))
    except Exception:  # google.protobuf.message.DecodeError
        return None
    return f


def _pick(data, pos, end, out):
    """Appends the wanted fields of the Frame in data[pos:end], tags included, to ``out``."""
    while pos < end:
        tag = decode_varint(data, pos)
        if tag is None or tag[1] > end:
            return False
        wire, after = tag[0] & 7, tag[1]
        if wire == 0:
            value = decode_varint(data, after)
            if value is None:
                return False
            stop = value[1]
        elif wire == 1:
            stop = after + 8
        elif wire == 2:
            length = decode_varint(data, after)
            if length is None:
                return False
            stop = length[1] + length[0]
        elif wire == 5:
            stop = after + 4
        else:
            return False
        if stop > end:
            return False
        if tag[0] >> 3 in _WANTED:
            out += data[pos:stop]
        pos = stop
    return True
