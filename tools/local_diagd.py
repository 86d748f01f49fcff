"""A diagd on this machine for the sweep scripts: serves a copy of a database on a free port.

    with LocalDiagd(build_dir, db_path, extra_flags) as server:
        subprocess.run([server.diagctl, "--server", server.address, ...])
"""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LocalDiagd:
    """Serves a copy of `db` (the original is never written) until the block ends."""

    def __init__(self, build_dir, db, extra_flags=()):
        self.diagctl = os.path.join(build_dir, "client/diagctl")
        self._diagd = os.path.join(build_dir, "server/diagd")
        self._work = tempfile.mkdtemp(prefix="local-diagd-")
        self._db = os.path.join(self._work, "copy.db")
        shutil.copy(db, self._db)
        self._flags = list(extra_flags)
        self.address = f"127.0.0.1:{free_port()}"
        self._proc = None

    def __enter__(self):
        self._proc = subprocess.Popen(
            [self._diagd, "--listen", self.address, "--db", self._db] + self._flags,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            if subprocess.run([self.diagctl, "--server", self.address, "health"],
                              capture_output=True).returncode == 0:
                return self
            time.sleep(0.2)
        self.__exit__(None, None, None)
        sys.exit(f"diagd on {self.address} did not start")

    def __exit__(self, *exc):
        if self._proc:
            self._proc.terminate()
            self._proc.wait()
        shutil.rmtree(self._work, ignore_errors=True)
        return False
