"""Endpoint strings as the daemon and the C++ clients spell them (docs/protocol.md)."""

import socket

DEFAULT_TCP = ("127.0.0.1", 7464)


def parse_endpoint(text):
    """'tcp://HOST:PORT', 'tcp://[V6]:PORT', 'tls://HOST:PORT' (TCP with TLS, is_tls),
    'unix:PATH' or 'unix://PATH' (or '' for the default TCP endpoint) -> (address family,
    address). Raises ValueError naming the part."""
    if not text:
        return socket.AF_INET, DEFAULT_TCP
    if text.startswith("unix:"):
        path = text[len("unix://"):] if text.startswith("unix://") else text[len("unix:"):]
        if not path:
            raise ValueError("'%s': a unix endpoint needs a path" % text)
        return socket.AF_UNIX, path
    if not text.startswith("tcp://") and not is_tls(text):
        raise ValueError("'%s': expected tcp://HOST:PORT, tls://HOST:PORT or unix:PATH" % text)
    rest = text[len("tcp://"):]
    if rest.startswith("["):
        host, sep, port = rest[1:].partition("]:")
        family = socket.AF_INET6
    else:
        host, sep, port = rest.rpartition(":")
        family = socket.AF_INET
    if not sep or not host:
        raise ValueError("'%s': expected HOST:PORT after %s" % (text, text[:6]))
    if not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError("'%s': the port must be 1..65535" % text)
    return family, (host, int(port))


def is_tls(text):
    """Whether the endpoint is TCP with TLS ('tls://HOST:PORT')."""
    return text.startswith("tls://")
