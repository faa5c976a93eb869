#!/usr/bin/env python3
"""The Python client over tls:// against the real daemon: frames (every one, and the newest),
a wrong CA and a wrong server name refused, and Goodbye(UNAUTHORISED) without the read token.

Run by CTest with PYTHONPATH=<build>/clients/python and HANDD_BIN set; the certificates are
made at test time with the openssl CLI."""

import os
import shutil
import subprocess
import tempfile
import time
import unittest

import handd_client
from handd_client import handd_pb2 as pb

from test_python_client import HANDD, free_port

READ_TOKEN = "0123456789abcdef0123456789abcdef"
EC = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-days", "2"]


def make_pki(d):
    """A CA, a server certificate it signed for the name localhost alone, a second CA."""
    def run(*args):
        subprocess.run(["openssl"] + list(args), cwd=d, check=True, capture_output=True)
    with open(os.path.join(d, "san.cnf"), "w") as f:
        f.write("subjectAltName=DNS:localhost\n")
    run("req", "-x509", *EC, "-keyout", "ca.key", "-out", "ca.pem", "-subj", "/CN=py-test-ca")
    run("req", *EC[:5], "-keyout", "server.key", "-out", "server.csr", "-subj", "/CN=localhost")
    run("x509", "-req", "-in", "server.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
        "-CAcreateserial", "-out", "server.pem", "-days", "2", "-extfile", "san.cnf")
    run("req", "-x509", *EC, "-keyout", "other.key", "-out", "other.pem", "-subj", "/CN=other")


class Tls(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="handd-py-tls-")
        make_pki(cls.dir)
        token = os.path.join(cls.dir, "read.token")
        with open(token, "w") as f:
            f.write(READ_TOKEN + "\n")
        os.chmod(token, 0o600)
        config = os.path.join(cls.dir, "handd.toml")
        with open(config, "w") as f:
            f.write('[server]\ntls_cert = "server.pem"\ntls_key = "server.key"\n'
                    'read_token_file = "read.token"\nrequire_read_token = true\n')
        cls.port = free_port()
        cls.tls = "tls://localhost:%d" % cls.port
        cls.ca = os.path.join(cls.dir, "ca.pem")
        cls.unix = "unix:" + os.path.join(cls.dir, "handd.sock")
        cls.log = open(os.path.join(cls.dir, "handd.log"), "w")
        cls.proc = subprocess.Popen(
            [HANDD, "--listen", cls.tls, "--listen", cls.unix, "--config", config,
             "--glove", "sim:roll-sphere", "--tracker", "sim:roll-sphere"],
            stdout=cls.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 15
        while True:
            try:
                handd_client.Client(cls.unix, timeout=1.0).close()
                return
            except handd_client.ClientError:
                if cls.proc.poll() is not None or time.monotonic() > deadline:
                    cls.tearDownClass()
                    raise RuntimeError("handd did not start: " + open(cls.log.name).read())
                time.sleep(0.05)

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

    def test_every_frame_and_newest_over_tls(self):
        every = handd_client.subscription(every_frame=True)
        with handd_client.Client(self.tls, subscription=every, ca_file=self.ca,
                                 read_token=READ_TOKEN) as c:
            self.assertEqual(c.welcome.protocol_minor, handd_client.PROTOCOL_MINOR)
            seqs = []
            for frame in c.frames(timeout=5.0):
                seqs.append(frame.seq)
                if len(seqs) == 300:
                    break
            self.assertEqual(seqs, list(range(seqs[0], seqs[0] + 300)))
        with handd_client.Client(self.tls, ca_file=self.ca, read_token=READ_TOKEN) as c:
            seqs = []
            for frame in c.frames(timeout=5.0, newest=True):
                seqs.append(frame.seq)
                if len(seqs) == 10:
                    break
            self.assertEqual(len(seqs), 10)
            self.assertEqual(seqs, sorted(set(seqs)))

    def test_wrong_ca_or_name_refused(self):
        with self.assertRaises(handd_client.ClientError) as wrong_ca:
            handd_client.Client(self.tls, ca_file=os.path.join(self.dir, "other.pem"),
                                read_token=READ_TOKEN)
        self.assertIn("certificate is refused", str(wrong_ca.exception))
        with self.assertRaises(handd_client.ClientError) as wrong_name:
            handd_client.Client("tls://127.0.0.1:%d" % self.port, ca_file=self.ca,
                                read_token=READ_TOKEN)
        self.assertIn("mismatch", str(wrong_name.exception).lower())

    def test_without_read_token_a_clear_goodbye(self):
        with self.assertRaises(handd_client.ClientError) as refused:
            handd_client.Client(self.tls, ca_file=self.ca)
        self.assertIn("read token", str(refused.exception))
        self.assertEqual(refused.exception.goodbye.reason, pb.GOODBYE_REASON_UNAUTHORISED)


if __name__ == "__main__":
    unittest.main(verbosity=2)
