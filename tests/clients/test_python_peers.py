#!/usr/bin/env python3
"""The Python client against peers that are not handd, and every parameter handctl can set.

Run by CTest with PYTHONPATH=<build>/clients/python:<this folder> and HANDD_BIN set."""

import socket
import threading
import unittest

import handd_client
from handd_client import handd_pb2 as pb

from test_python_client import WithDaemon


class FakePeer:
    """A loopback server that answers one connection with `reply` and closes it."""

    def __init__(self, reply):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(1)
        self.endpoint = "tcp://127.0.0.1:%d" % self.sock.getsockname()[1]
        self.reply = reply
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    def _serve(self):
        conn, _ = self.sock.accept()
        with conn:
            conn.recv(4096)  # the Hello
            conn.sendall(self.reply)

    def close(self):
        self.thread.join(5)
        self.sock.close()


class NotHandd(unittest.TestCase):
    """What a user gets from a wrong port: a ClientError that says so, never protobuf's or
    the framing's own exception (README: Client() raises ClientError with the reason)."""

    def refusal(self, reply):
        peer = FakePeer(reply)
        try:
            with self.assertRaises(handd_client.ClientError) as raised:
                handd_client.Client(peer.endpoint, timeout=5.0)
            return str(raised.exception)
        finally:
            peer.close()

    def test_an_http_server(self):
        text = self.refusal(b"HTTP/1.1 400 Bad Request\r\nContent-Type: text/html\r\n"
                            b"Content-Length: 120\r\nConnection: close\r\n\r\n" + b"x" * 120)
        self.assertIn("does not parse", text)

    def test_a_length_beyond_the_cap(self):
        text = self.refusal(b"\xff\xff\xff\xff\x0f")  # 2^32 - 1
        self.assertIn("oversized length prefix", text)

    def test_a_varint_longer_than_ten_bytes(self):
        text = self.refusal(b"\xff" * 11)
        self.assertIn("length prefix", text)


class EveryParameter(WithDaemon, unittest.TestCase):
    """Each of handctl's parameters through set_parameter(), read back from the daemon."""

    def test_numbers_and_choices(self):
        with handd_client.Client(self.unix, subscription=handd_client.subscription(
                no_frames=True)) as c:
            numbers = {"epsilon": 2e-4, "rho": 0.02, "tangency_tolerance": 2e-6, "tau": 0.04}
            for name, value in numbers.items():
                reply = c.set_parameter(name, value)
                self.assertTrue(reply.ok, reply.message)
            self.assertTrue(c.set_parameter("mu_over", "step").ok)
            self.assertTrue(c.set_parameter("torsor", "sum").ok)
            params = c.status().params
            for name, value in numbers.items():
                self.assertAlmostEqual(getattr(params, name), value, places=12)
            self.assertEqual(params.mu_over, pb.MU_OVER_STEP)
            self.assertEqual(params.torsor, pb.TORSOR_SUM)
            self.assertTrue(c.set_parameter("mu_over", "tau").ok)
            self.assertTrue(c.set_parameter("torsor", "mean").ok)
            params = c.status().params
            self.assertEqual(params.mu_over, pb.MU_OVER_TAU)
            self.assertEqual(params.torsor, pb.TORSOR_MEAN)

    def test_a_choice_it_does_not_know_names_those_it_does(self):
        with handd_client.Client(self.unix, subscription=handd_client.subscription(
                no_frames=True)) as c:
            with self.assertRaises(ValueError) as raised:
                c.set_parameter("torsor", "median")
            self.assertIn("mean | sum", str(raised.exception))


if __name__ == "__main__":
    unittest.main()
