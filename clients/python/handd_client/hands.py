"""Every hand of a frame and of a Welcome, whichever daemon sent them (protocol minor 9).

A daemon that drives two hands lists them in ``Frame.hands`` and ``Welcome.hands``, in hand
order; one that drives one hand (or is older than minor 9) lists none, and its one hand is the
frame's top-level fields (``glove``, ``tracker``, ``measured``, ``corrected``, ``sensors``,
``openxr_joints``, ``wrist``) and the Welcome's ``hand``. These functions give both the same
way: a list of ``HandFrame`` (``HandModel``) messages, at most ``MAX_HANDS`` of them.
"""

from . import handd_pb2 as pb

# The most hands a daemon drives; a message listing more is read up to this many.
MAX_HANDS = 2

_HAND_MESSAGES = ("glove", "tracker", "measured", "corrected", "wrist")


def frame_hands(frame, welcome=None):
    """The hands of ``frame`` as ``HandFrame`` messages, hand 0 first.

    From ``frame.hands`` when it has them (the messages themselves, not copies); else one
    ``HandFrame`` made from the frame's top-level fields, its side the Welcome's
    (``welcome.hand.side``; unspecified without a Welcome). A content the subscription left
    out is unset in every hand, as at the top level.
    """
    if len(frame.hands) > 0:
        return list(frame.hands[:MAX_HANDS])
    hand = pb.HandFrame()
    if welcome is not None:
        hand.side = welcome.hand.side
    for name in _HAND_MESSAGES:
        if frame.HasField(name):
            getattr(hand, name).CopyFrom(getattr(frame, name))
    hand.sensors.extend(frame.sensors)
    hand.openxr_joints.extend(frame.openxr_joints)
    return [hand]


def welcome_hands(welcome):
    """The hand models of a Welcome, hand 0 first: ``welcome.hands``, else ``[welcome.hand]``."""
    if len(welcome.hands) > 0:
        return list(welcome.hands[:MAX_HANDS])
    return [welcome.hand]
