"""``hindsched serve`` as a child process on loopback (a free port), for a controller, a
benchmark or a test that runs its own server.

The child runs this interpreter on this ``hindsched`` (its source folder first on
``PYTHONPATH``), prints the bound address once it listens (:mod:`hindsched.service.server`)
and is stopped by :meth:`ServerProcess.kill` (``kill -9``) or :meth:`ServerProcess.stop`
(Ctrl-C, a graceful stop). Its stderr goes to a temporary file (a pipe nobody reads could
fill and stall it); a server that does not start is an error quoting it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import hindsched
from hindsched.core.errors import HindschedError
from hindsched.service.client import Client

__all__ = ["ServerProcess", "serve_env"]


def serve_env() -> dict[str, str]:
    """The environment a child ``hindsched`` needs to import this ``hindsched``."""
    src = str(Path(hindsched.__file__).resolve().parents[1])
    paths = [src, *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(paths)}


class ServerProcess:
    """``hindsched serve CONFIG --port 0 --db DB [ARGS]`` on 127.0.0.1: ``url`` once it
    listens, ``began`` (``time.perf_counter`` at the start) and ``started_s`` (to the
    address line)."""

    def __init__(
        self, config: Path, db: Path, args: Sequence[str] = (), log_level: str = "warning"
    ) -> None:
        argv = ["serve", str(config), "--port", "0", "--db", str(db), "--log-level", log_level]
        self._stderr = tempfile.TemporaryFile(mode="w+")  # noqa: SIM115 (closed by kill/stop)
        self.began = time.perf_counter()
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "hindsched", *argv, *args],
            stdout=subprocess.PIPE,
            stderr=self._stderr,
            text=True,
            env=serve_env(),
        )
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()  # the address line, printed once bound
        if "http://" not in line:
            self.proc.kill()
            self.proc.wait(30)
            raise HindschedError(f"the server did not start: {line.strip()!r} {self.stderr()}")
        self.url = "http://" + line.split("http://", 1)[1].split()[0]
        self.started_s = time.perf_counter() - self.began

    def client(self, timeout: float = 120) -> Client:
        """The package's client on this server."""
        return Client(self.url, timeout=timeout)

    def stderr(self) -> str:
        """What the server wrote to stderr so far."""
        self._stderr.seek(0)
        return self._stderr.read()

    def kill(self) -> None:
        """``kill -9``."""
        self.proc.kill()
        self.proc.wait(30)
        self._close()

    def stop(self) -> None:
        """Ctrl-C: a graceful stop (``kill -9`` when it takes over 20 s)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        self._close()

    def _close(self) -> None:
        if self.proc.stdout is not None:
            self.proc.stdout.close()
        self._stderr.close()
