"""Running the service: ``hindsched serve CONFIG [--host] [--port] [--db]`` under uvicorn.

The configuration and the database are checked and the socket bound before the
server starts, so a mistake (a bad config, an unreadable database, a port in
use) is one line on stderr and exit status 2. The bound address is printed on
stdout (``--port 0`` picks a free port).
"""

from __future__ import annotations

import socket
import sys
from pathlib import Path

from hindsched.core.config import load_run_config
from hindsched.core.errors import InputError
from hindsched.service.store import Store

__all__ = ["serve"]


def _bind(host: str, port: int) -> socket.socket:
    if not 0 <= port <= 65535:
        raise InputError(f"--port must be in 0..65535, got {port}")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as err:
        raise InputError(f"--host {host}: {err.strerror}") from None
    family, kind, proto, _, address = infos[0]
    sock = socket.socket(family, kind, proto)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(address)
    except OSError as err:
        sock.close()
        raise InputError(f"cannot listen on {host}:{port}: {err.strerror or err}") from None
    sock.listen(128)
    return sock


def serve(
    config: str,
    host: str,
    port: int,
    db: str,
    log_level: str = "info",
    synchronous: str = "normal",
) -> int:
    """Serve until interrupted; the exit status."""
    import uvicorn

    from hindsched.service.app import create_app

    loaded = load_run_config(config)
    sock = _bind(host, port)  # before the database: a refused start writes nothing
    try:
        Store(Path(db), synchronous).close()  # refuse an unusable database before serving
    except InputError:
        sock.close()
        raise
    bound_host, bound_port = sock.getsockname()[:2]
    app = create_app(loaded, db, synchronous)
    server = uvicorn.Server(uvicorn.Config(app, log_level=log_level, timeout_graceful_shutdown=5))
    print(f"hindsched: serving {config} on http://{bound_host}:{bound_port} (db {db})", flush=True)
    server.run(sockets=[sock])
    sys.stdout.flush()
    return 0
