"""A blocking handd client: Hello -> Welcome, then frames and events, Ping and Control."""

import collections
import socket
import ssl
import time

from google.protobuf.message import DecodeError

from . import handd_pb2 as pb
from .endpoint import is_tls, parse_endpoint
from .framing import DelimitedReader, FramingError, encode_delimited, only_records_of
from .hands import frame_hands
from .scene import SceneStream, carries_objects

CONTENTS = {
    "measured": pb.CONTENT_MEASURED_HAND,
    "corrected": pb.CONTENT_CORRECTED_HAND,
    "sensors": pb.CONTENT_SENSORS,
    "objects": pb.CONTENT_OBJECTS,
    "openxr": pb.CONTENT_OPENXR_JOINTS,
}

PARAMETERS = {
    "mu_max": pb.PARAMETER_MU_MAX,
    "kt": pb.PARAMETER_KT,
    "kr": pb.PARAMETER_KR,
    "weighting": pb.PARAMETER_WEIGHTING,
    "mode": pb.PARAMETER_MODE,
    "t_durable": pb.PARAMETER_T_DURABLE,
    "t_release": pb.PARAMETER_T_RELEASE,
    "epsilon": pb.PARAMETER_EPSILON,
    "rho": pb.PARAMETER_RHO,
    "tangency_tolerance": pb.PARAMETER_TANGENCY_TOLERANCE,
    "mu_over": pb.PARAMETER_MU_OVER,
    "tau": pb.PARAMETER_TAU,
    "torsor": pb.PARAMETER_TORSOR,
    # Protocol minor 7: the tracker filter ([tracker] filter, min_cutoff, beta, d_cutoff).
    "tracker.filter": pb.PARAMETER_TRACKER_FILTER,
    "tracker.min_cutoff": pb.PARAMETER_TRACKER_MIN_CUTOFF,
    "tracker.beta": pb.PARAMETER_TRACKER_BETA,
    "tracker.d_cutoff": pb.PARAMETER_TRACKER_D_CUTOFF,
}

# The parameters that take a name, not a number: the SetParameter field and the names
# (handctl's, config/parameters.cpp).
CHOICES = {
    "weighting": ("weighting", {"paper": pb.MOMENT_WEIGHTING_PAPER,
                                "inverse-square": pb.MOMENT_WEIGHTING_INVERSE_SQUARE}),
    "mode": ("mode", {"contact": pb.MODE_CONTACT, "grasp": pb.MODE_GRASP,
                      "coupled": pb.MODE_COUPLED}),
    "mu_over": ("mu_over", {"tau": pb.MU_OVER_TAU, "step": pb.MU_OVER_STEP}),
    "torsor": ("torsor", {"mean": pb.TORSOR_MEAN, "sum": pb.TORSOR_SUM}),
    "tracker.filter": ("tracker_filter", {"off": pb.TRACKER_FILTER_OFF,
                                          "one-euro": pb.TRACKER_FILTER_ONE_EURO}),
}

# The protocol this package speaks; the same as wire/version.hpp (its test checks).
PROTOCOL_MAJOR = 1
PROTOCOL_MINOR = 10


class ClientError(Exception):
    """Connection, handshake or protocol trouble; ``goodbye`` is the server's, if any."""

    def __init__(self, text, goodbye=None):
        super().__init__(text)
        self.goodbye = goodbye


class ControlRefused(ClientError):
    """A Control answered with ok: false; ``reply`` is the ControlReply."""

    def __init__(self, reply):
        super().__init__("control refused: " + reply.message)
        self.reply = reply


def subscription(contents=(), decimation=0, every_frame=False, no_frames=False, max_rate_hz=0.0,
                 paced=None):
    """A Subscription: contents by name ('measured', 'corrected', 'sensors', 'objects',
    'openxr'; none means all), every Nth tick, LATEST (default) or EVERY_FRAME delivery.

    ``max_rate_hz`` (LATEST only, protocol minor 2): at most that many frames a second, each
    the newest when due; what a display or a printer wants. A daemon older than minor 2
    ignores it (its Welcome's subscription then says 0).

    ``paced`` (LATEST only, minor 4; None, the default: True for LATEST frames): the client
    says FrameRead for each frame it parses, and the server keeps at most its window of frames
    written and unread (one, more on a link of long round trip), so a slow link or a reader
    that falls behind gets the newest frame, not a backlog (docs/protocol.md, "How LATEST
    bounds a frame's age"). The Welcome says whether the daemon applies it; this client then
    acts on it. False: unpaced."""
    if paced is None:
        paced = not every_frame and not no_frames
    if paced and every_frame:
        raise ValueError("paced is for LATEST delivery; EVERY_FRAME sends every tick")
    if max_rate_hz < 0 or max_rate_hz != max_rate_hz:
        raise ValueError("max_rate_hz must be 0 (every tick) or positive, not %r" % max_rate_hz)
    if max_rate_hz > 0 and every_frame:
        raise ValueError("max_rate_hz is for LATEST delivery; EVERY_FRAME sends every tick")
    s = pb.Subscription()
    for c in contents:
        if c not in CONTENTS:
            raise ValueError("unknown content '%s' (known: %s)" % (c, ", ".join(CONTENTS)))
        s.contents.append(CONTENTS[c])
    s.decimation = decimation
    s.delivery = pb.DELIVERY_EVERY_FRAME if every_frame else pb.DELIVERY_LATEST
    s.no_frames = no_frames
    s.max_rate_hz = max_rate_hz
    s.paced = paced
    return s


def default_subscription():
    """What a Client without a subscription asks for: subscription()'s defaults."""
    return subscription()


class Client:
    """Connects and completes the handshake, or raises ClientError saying why.

    ``endpoint``: 'tcp://HOST:PORT', 'tls://HOST:PORT' or 'unix:PATH' ('' is
    tcp://127.0.0.1:7464). Control over TCP needs ``auth_token`` (the daemon's
    --auth-token-file); a Unix-socket peer of the daemon's own user needs none.

    tls:// (docs/protocol.md, "TLS and the read token"): the daemon's certificate must chain
    to ``ca_file`` (PEM; None: the system's trust store) and name HOST (checked, and sent as
    SNI); TLS 1.2 at least. ``read_token``: the daemon's server.read_token_file token, which
    a daemon that has one needs from TCP clients beyond loopback (every TCP client with
    require_read_token); without it the daemon says Goodbye (GOODBYE_REASON_UNAUTHORISED).
    Empty: ``auth_token`` is sent in its place. ``cert_file``/``key_file``: this client's
    certificate (PEM), for a daemon with server.tls_client_ca.

    ``scene`` is the daemon's scene (a pb.Scene): the Welcome's, then that of each
    SceneChanged event (protocol minor 5) as the stream hands it out, so that it is the scene
    of the frames that follow (docs/protocol.md, "Scene changes").

    ``kept_scene`` (a scene.KeptScene, protocol minor 8) is every object's frame (pose,
    increments, grasp) kept from the frames handed out and those ``frames(newest=True)``
    skipped, as of the newest of them (frames read while waiting for a reply wait, as
    events do, and count when they are handed out): a daemon of minor 8 sends only the objects that
    changed since the frame before (docs/protocol.md, "Object deltas"). When it loses track
    (``kept_scene.current`` False) the client asks the daemon for the whole scene, once.
    ``complete_objects`` (default True): the frames handed out carry every object, in scene
    order, from it, as before minor 8; False (for large scenes): a CHANGED frame lists the
    objects that changed since the frame handed out before (its ``objects_base_seq``), the
    changes of frames skipped folded in; the whole scene is in ``kept_scene``.
    """

    def __init__(self, endpoint="", name="handd-python", subscription=None, timeout=5.0,
                 max_message_bytes=16 * 1024 * 1024, auth_token="", complete_objects=True,
                 ca_file=None, read_token="", cert_file=None, key_file=None):
        self.endpoint = endpoint
        self.complete_objects = complete_objects
        self._deltas = SceneStream(self._request_scene)
        self.kept_scene = self._deltas.scene
        self.auth_token = auth_token
        self.goodbye = None
        self._reader = DelimitedReader(max_message_bytes)
        self._pending = collections.deque()  # read while waiting for a reply
        self._next_request = 1
        self._paced = False  # from the Welcome: FrameRead after each frame parsed
        family, address = parse_endpoint(endpoint)
        try:
            if family == socket.AF_UNIX:
                self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self._sock.settimeout(timeout)
                self._sock.connect(address)
            else:
                self._sock = socket.create_connection(address, timeout=timeout)
                self._sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                if is_tls(endpoint):
                    context = ssl.create_default_context(cafile=ca_file)
                    context.minimum_version = ssl.TLSVersion.TLSv1_2
                    if cert_file:
                        context.load_cert_chain(cert_file, key_file)
                    self._sock = context.wrap_socket(self._sock, server_hostname=address[0])
        except ssl.SSLCertVerificationError as e:
            raise ClientError("connect %s: TLS: the server's certificate is refused: %s"
                              % (endpoint, e.verify_message)) from e
        except OSError as e:
            raise ClientError("connect %s: %s" % (endpoint or "tcp://127.0.0.1:7464", e)) from e
        hello = pb.ClientMessage()
        hello.hello.protocol_major = PROTOCOL_MAJOR
        hello.hello.protocol_minor = PROTOCOL_MINOR
        hello.hello.client_name = name
        hello.hello.read_token = read_token or auth_token
        # None: LATEST, every tick, paced (subscription()'s defaults).
        hello.hello.subscription.CopyFrom(
            subscription if subscription is not None else default_subscription())
        self.send(hello)
        deadline = time.monotonic() + timeout
        while True:
            m = self._read(deadline - time.monotonic())
            if m is None:
                raise ClientError("no Welcome within %.1f s" % timeout)
            if m.HasField("goodbye"):
                raise ClientError("server said goodbye: " + m.goodbye.message, m.goodbye)
            if m.HasField("welcome"):
                self.welcome = m.welcome
                self.scene = m.welcome.scene
                self._paced = m.welcome.subscription.paced
                self._deltas.keeping = carries_objects(
                    subscription if subscription is not None else pb.Subscription())
                return

    def hands(self, frame):
        """Every hand of ``frame`` (``HandFrame`` messages, hand 0 first): its ``hands`` from a
        daemon that drives two, else its top-level fields with this Welcome's side
        (handd_client.hands, protocol minor 9)."""
        return frame_hands(frame, self.welcome)

    # -- plumbing

    def close(self):
        if self._sock is not None:
            try:
                self._sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            self._sock.close()
            self._sock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def connected(self):
        return self._sock is not None

    def send(self, message):
        if self._sock is None:
            raise ClientError("not connected", self.goodbye)
        try:
            self._sock.sendall(encode_delimited(message))
        except OSError as e:
            self.close()
            raise ClientError("send: %s" % e, self.goodbye) from e

    def _read(self, timeout):
        """The next ServerMessage from the socket; None on timeout; ClientError on close."""
        deadline = None if timeout is None else time.monotonic() + max(timeout, 0.0)
        while True:
            body = self._next_body()
            if body is not None:
                return self._parse(body)
            if self._sock is None:
                raise ClientError("connection closed", self.goodbye)
            if deadline is not None:
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self._sock.settimeout(left)
            else:
                self._sock.settimeout(None)
            try:
                data = self._sock.recv(65536)
            except socket.timeout:
                return None
            except OSError as e:
                self.close()
                raise ClientError("receive: %s" % e, self.goodbye) from e
            if not data:
                self.close()
                raise ClientError(
                    "server said goodbye: " + self.goodbye.message if self.goodbye
                    else "connection closed", self.goodbye)
            self._reader.feed(data)

    # -- the stream

    def next_message(self, timeout=None):
        """The next ServerMessage (frame, event, pong, reply, goodbye); None on timeout.
        Raises ClientError once the connection has ended (``goodbye`` says why, if known).
        A frame has every object when ``complete_objects``."""
        m = self._next_message(timeout)
        if m is not None and m.HasField("frame"):
            self._deltas.hand_out(m.frame, self.complete_objects)
        return m

    def _next_message(self, timeout):
        m = self._pending.popleft() if self._pending else self._read(timeout)
        if m is not None and m.HasField("frame"):
            self._deltas.observe(m.frame)  # handed out or skipped now, in the order they came
        return m

    def messages(self, timeout=None):
        """Frames and events (and anything else the server sends) until the connection ends
        or nothing arrives for ``timeout`` seconds."""
        while True:
            try:
                m = self.next_message(timeout)
            except ClientError:
                return
            if m is None:
                return
            yield m

    def frames(self, timeout=None, on_event=None, newest=False):
        """Frames only; events go to ``on_event(event)`` if given, in order.

        ``newest``: each frame yielded is the newest this client has received by then: the
        older frames already in the socket are skipped (their events still go to
        ``on_event``). What a LATEST reader that draws or prints slower than it receives
        wants, as clients/lib does (docs/protocol.md, "How LATEST bounds a frame's age")."""
        while True:
            try:
                m = self._next_message(timeout)
            except ClientError:
                return
            if m is None:
                return
            if m.HasField("event"):
                if on_event is not None:
                    on_event(m.event)
                continue
            if not m.HasField("frame"):
                continue
            frame = m.frame
            if newest:
                frame = self._newest(frame, on_event)
            self._deltas.hand_out(frame, self.complete_objects)
            yield frame

    def _newest(self, frame, on_event):
        """The newest of ``frame`` and the frames already received behind it; their events
        go to ``on_event`` in order. A message that holds nothing but a frame is skipped
        unparsed when a newer one follows; every other is parsed to know what it is, so no
        event is lost for a frame (only_records_of says why a tag peek would)."""
        unparsed = None
        for later in self._available():
            if isinstance(later, bytes):
                if only_records_of(later, pb.ServerMessage.FRAME_FIELD_NUMBER):
                    if unparsed is not None:
                        self._deltas.skipped(unparsed)  # its object changes still count
                    unparsed = later
                    continue
                if unparsed is not None:
                    # Perhaps a frame, whose changes come after the unparsed one's.
                    frame, unparsed = self._parse(unparsed).frame, None
                    self._deltas.observe(frame)
                later = self._parse(later)
            if later.HasField("frame"):
                self._deltas.observe(later.frame)
                frame, unparsed = later.frame, None
            elif later.HasField("event") and on_event is not None:
                on_event(later.event)
        if unparsed is not None:
            frame = self._parse(unparsed).frame
            self._deltas.observe(frame)
        return frame

    # At most this much is read ahead by one frames(newest=True) step: a stream faster than
    # this process cannot keep it reading for ever.
    _READ_AHEAD_BYTES = 1 << 20

    def _available(self):
        """The messages already received (parsed) and the bodies of those waiting in the
        socket (bytes), without blocking."""
        while self._pending:
            yield self._pending.popleft()
        read = 0
        if self._sock is not None:
            # Non-blocking: with a timeout set, Python waits for data before any recv, even
            # one with MSG_DONTWAIT. _read sets the timeout again before it reads.
            self._sock.settimeout(0.0)
        while self._sock is not None and read < self._READ_AHEAD_BYTES:
            try:
                data = self._sock.recv(65536)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                break  # the next blocking read reports it
            if not data:
                break  # closed: the next blocking read says so
            self._reader.feed(data)
            read += len(data)
        while True:
            body = self._next_body()
            if body is None:
                return
            yield body

    def _next_body(self):
        """The next whole message body, None until more arrives. A peer that is not handd
        (an HTTP server, a wrong port) ends the connection with a ClientError."""
        try:
            return self._reader.next()
        except FramingError as e:
            self.close()
            raise ClientError("server sent a bad or oversized length prefix: %s (is it handd?)"
                              % e, self.goodbye) from e

    def _parse(self, body):
        """One ServerMessage from its bytes; a Goodbye is kept for ``goodbye``."""
        m = pb.ServerMessage()
        try:
            m.ParseFromString(body)
        except DecodeError as e:
            self.close()
            raise ClientError("server sent a message that does not parse (is it handd?)",
                              self.goodbye) from e
        if m.HasField("goodbye"):
            self.goodbye = m.goodbye
        elif m.HasField("event") and m.event.HasField("scene_changed"):
            # As soon as it is read, also while waiting for a reply: the frames after it
            # carry the new objects.
            self.scene = m.event.scene_changed.scene
        elif self._paced and m.HasField("frame"):
            self._frame_read(m.frame.seq)
        return m

    def _request_scene(self):
        """Only a daemon of minor 8 knows the request (SceneStream asks once a loss)."""
        if self.welcome.protocol_minor >= 8:
            m = pb.ClientMessage()
            m.scene_request.SetInParent()
            self._send_quietly(m)

    def _frame_read(self, seq):
        """Paced: the server writes the next frame once told this one was read."""
        read = pb.ClientMessage()
        read.frame_read.seq = seq
        self._send_quietly(read)

    def _send_quietly(self, message):
        """A failed send is left to the next read, which sees the connection end."""
        if self._sock is None:
            return
        # Blocking, whatever the read in progress set: a FrameRead lost would stop the stream.
        was = self._sock.gettimeout()
        try:
            self._sock.settimeout(None)
            self._sock.sendall(encode_delimited(message))
            self._sock.settimeout(was)
        except OSError:
            pass

    def _await(self, wanted, timeout, what):
        # Other messages read meanwhile wait in _pending: nothing of the stream is lost.
        deadline = time.monotonic() + timeout
        skipped = []
        try:
            while True:
                m = self._read(deadline - time.monotonic())
                if m is None:
                    raise ClientError("no %s within %.1f s" % (what, timeout), self.goodbye)
                if wanted(m):
                    return m
                skipped.append(m)
        finally:
            self._pending.extend(skipped)

    # -- Ping and Control

    def ping(self, timeout=5.0):
        """One round trip: (offset_ns, rtt_ns) with offset = daemon monotonic clock minus
        this process's time.monotonic_ns() (NTP-style, from the round trip's midpoint)."""
        t0 = time.monotonic_ns()
        m = pb.ClientMessage()
        m.ping.client_time_ns = t0
        self.send(m)
        reply = self._await(lambda r: r.HasField("pong") and r.pong.client_time_ns == t0,
                            timeout, "Pong")
        t1 = time.monotonic_ns()
        return reply.pong.server.monotonic_ns - (t0 + t1) // 2, t1 - t0

    def control(self, control, timeout=5.0, check=True):
        """Sends a Control (its request_id and auth token filled in) and returns the
        ControlReply; raises ControlRefused when it says ok: false and ``check``."""
        if control.request_id == 0:
            control.request_id = self._next_request
            self._next_request += 1
        if not control.auth_token and self.auth_token:
            control.auth_token = self.auth_token
        m = pb.ClientMessage()
        m.control.CopyFrom(control)
        self.send(m)
        rid = control.request_id
        reply = self._await(
            lambda r: r.HasField("control_reply") and r.control_reply.request_id == rid,
            timeout, "ControlReply").control_reply
        if check and not reply.ok:
            raise ControlRefused(reply)
        return reply

    def status(self, **kw):
        c = pb.Control()
        c.status.SetInParent()
        return self.control(c, **kw).status

    def set_parameter(self, name, value, object_id=None, **kw):
        """name: mu_max, kt, kr, t_durable, t_release, epsilon, rho, tangency_tolerance, tau
        (numbers), weighting ('paper' | 'inverse-square'), mode ('contact' | 'grasp' |
        'coupled'), mu_over ('tau' | 'step'), torsor ('mean' | 'sum'); the tracker filter
        (protocol minor 7): tracker.filter ('off' | 'one-euro'), tracker.min_cutoff,
        tracker.beta, tracker.d_cutoff (numbers). The names and values are handctl's."""
        if name not in PARAMETERS:
            raise ValueError("unknown parameter '%s' (known: %s)" % (name, ", ".join(PARAMETERS)))
        c = pb.Control()
        p = c.set_parameter
        p.parameter = PARAMETERS[name]
        if name in CHOICES:
            field, names = CHOICES[name]
            if value not in names:
                raise ValueError("parameter '%s' takes %s, not %r"
                                 % (name, " | ".join(names), value))
            setattr(p, field, names[value])
        else:
            p.number = float(value)
        if object_id is not None:
            p.object_id = object_id
        return self.control(c, **kw)

    def reset_contacts(self, **kw):
        c = pb.Control()
        c.reset_contacts.SetInParent()
        return self.control(c, **kw)

    def load_scene(self, objects, **kw):
        """objects: pb.Object messages; replaces the whole scene."""
        c = pb.Control()
        for o in objects:
            c.load_scene.objects.add().CopyFrom(o)
        return self.control(c, **kw)
