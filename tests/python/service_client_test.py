#!/usr/bin/python3
"""A Python grpcio client against a real diagd: health, reflection and Diagnose.

Run by CTest (tests/service.cmake) with the Debian python3-grpcio; the stubs are generated at
build time by protoc --python_out and grpc_python_plugin. Starts diagd on a free loopback
port against a database built by service_make_test_db, and stops it with SIGTERM.
"""
import argparse
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ARGS = None


def _import_stubs():
    sys.path.insert(0, ARGS.test_stubs)
    sys.path.insert(0, ARGS.stubs)
    global grpc, diagnosis_pb2, diagnosis_pb2_grpc, health_pb2, health_pb2_grpc
    global reflection_pb2, reflection_pb2_grpc
    import grpc  # noqa: F401
    from bearingdx.v1 import diagnosis_pb2, diagnosis_pb2_grpc  # noqa: F401
    import health_pb2, health_pb2_grpc  # noqa: F401
    import service_reflection_pb2 as reflection_pb2  # noqa: F401
    import service_reflection_pb2_grpc as reflection_pb2_grpc  # noqa: F401


def _synthetic_window(seconds=0.5, fs=12000.0, rpm=1797.0):
    """Noise-free bursts at the 6205-2RS outer-race pass frequency (BPFO = 3.5848 f_r)."""
    period = 1.0 / (3.5848 * rpm / 60.0)
    out = []
    for i in range(int(seconds * fs)):
        since = math.fmod(i / fs, period)
        out.append(0.6 * math.exp(-since / 0.0008) * math.sin(2 * math.pi * 3000 * since)
                   + 0.02 * math.sin(2 * math.pi * 37.0 * i / fs))
    return out


class DiagdPythonClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(dir=ARGS.work_dir)
        port_file = os.path.join(cls.tmp.name, "port")
        cls.log = open(os.path.join(cls.tmp.name, "diagd.log"), "w+")
        cls.proc = subprocess.Popen(
            [ARGS.diagd, "--listen", "127.0.0.1:0", "--port-file", port_file, "--db", ARGS.db,
             "--threads", "2"], stdout=subprocess.DEVNULL, stderr=cls.log)
        deadline = time.time() + 60
        port = None
        while time.time() < deadline and port is None:
            if cls.proc.poll() is not None:
                raise RuntimeError("diagd exited with %s" % cls.proc.returncode)
            try:
                with open(port_file) as f:
                    port = int(f.read().strip())
            except (OSError, ValueError):
                time.sleep(0.02)
        if port is None:
            raise RuntimeError("diagd wrote no port file")
        cls.channel = grpc.insecure_channel("127.0.0.1:%d" % port)
        grpc.channel_ready_future(cls.channel).result(timeout=30)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        cls.proc.send_signal(signal.SIGTERM)
        rc = cls.proc.wait(timeout=60)
        cls.log.seek(0)
        log = cls.log.read()
        cls.log.close()
        cls.tmp.cleanup()
        if rc != 0:
            raise AssertionError("diagd exited %d after SIGTERM:\n%s" % (rc, log))

    def test_health_is_serving(self):
        stub = health_pb2_grpc.HealthStub(self.channel)
        resp = stub.Check(health_pb2.HealthCheckRequest(service=""), timeout=10)
        self.assertEqual(resp.status, health_pb2.HealthCheckResponse.SERVING)

    def test_reflection_lists_services(self):
        stub = reflection_pb2_grpc.ServerReflectionStub(self.channel)
        responses = stub.ServerReflectionInfo(
            iter([reflection_pb2.ServerReflectionRequest(list_services="*")]), timeout=10)
        names = set()
        for r in responses:
            names.update(s.name for s in r.list_services_response.service)
        for want in ("bearingdx.v1.Diagnosis", "bearingdx.v1.DatabaseAdmin",
                     "grpc.health.v1.Health"):
            self.assertIn(want, names)

    def test_diagnose_answers_with_a_location_and_the_database_version(self):
        stub = diagnosis_pb2_grpc.DiagnosisStub(self.channel)
        req = diagnosis_pb2.DiagnoseRequest(sequence=5)
        req.window.samples.extend(_synthetic_window())
        req.window.sample_rate_hz = 12000
        req.window.shaft_speed_rpm = 1797
        resp = stub.Diagnose(req, timeout=60)
        self.assertNotEqual(resp.location, diagnosis_pb2.LOCATION_UNSPECIFIED)
        self.assertEqual(resp.database_version, "test-build-1")
        self.assertEqual(resp.sequence, 5)
        self.assertGreaterEqual(resp.distance, 0.0)
        self.assertTrue(0.0 <= resp.confidence <= 1.0)
        self.assertAlmostEqual(resp.envelope.bpfo_hz, 3.5848 * 1797 / 60, delta=0.01)
        if resp.location == diagnosis_pb2.LOCATION_NONE:
            self.assertEqual(resp.range_code, 0)
        else:
            self.assertTrue(resp.range_min_mm <= resp.width_mm <= resp.range_max_mm)
            # A fault answer carries its fit ratio (proto3 optional: presence is visible), and
            # one outside the model never claims a determined size.
            self.assertTrue(resp.HasField("fit_ratio"))
            self.assertGreaterEqual(resp.fit_ratio, 0.0)
            if resp.fit_ratio > 1:
                self.assertFalse(resp.size_determined)

    def test_bad_window_is_invalid_argument_naming_the_field(self):
        stub = diagnosis_pb2_grpc.DiagnosisStub(self.channel)
        req = diagnosis_pb2.DiagnoseRequest()
        req.window.samples.extend(_synthetic_window())
        req.window.sample_rate_hz = 0
        req.window.shaft_speed_rpm = 1797
        with self.assertRaises(grpc.RpcError) as ctx:
            stub.Diagnose(req, timeout=10)
        self.assertEqual(ctx.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
        self.assertIn("sample_rate_hz", ctx.exception.details())


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("--diagd", required=True)
    parser.add_argument("--db", required=True)
    parser.add_argument("--stubs", required=True)
    parser.add_argument("--test-stubs", required=True)
    parser.add_argument("--work-dir", default=None)
    ARGS, rest = parser.parse_known_args()
    _import_stubs()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
