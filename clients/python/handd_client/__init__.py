"""A small client for the handd daemon: handshake, frames and events, Ping, Control.

The messages are protobuf's, from ``handd_pb2``, protoc's output for proto/handd/v1/handd.proto
shipped in the package (the CTest test python_pb2_matches_proto keeps it so); framing is the
varint-delimited format of docs/protocol.md, implemented in :mod:`handd_client.framing`.
"""

from .client import PROTOCOL_MAJOR, PROTOCOL_MINOR, Client, ClientError, ControlRefused, subscription
from .endpoint import parse_endpoint
from .scene import KeptScene, carries_objects
from .hands import MAX_HANDS, frame_hands, welcome_hands
from .framing import DelimitedReader, FramingError, encode_delimited, encode_varint

from . import handd_pb2  # noqa: F401

__all__ = [
    "PROTOCOL_MAJOR", "PROTOCOL_MINOR", "Client", "ClientError", "ControlRefused", "subscription", "parse_endpoint",
    "KeptScene", "carries_objects", "MAX_HANDS", "frame_hands", "welcome_hands",
    "DelimitedReader", "FramingError", "encode_delimited", "encode_varint", "handd_pb2",
]
