"""The console page's HTTP server: three static files, on loopback, for this machine's browser.

The page (``console/`` of the package's share) talks to the live view's
Foxglove WebSocket. What this server can check, it checks:

- the Host header must name a loopback address and this server's port, so a
  page of another site that rebinds its DNS name to 127.0.0.1 gets nothing;
- an Origin header, where the browser sends one, must be this server's own;
- the answers forbid framing (no page of another site can wrap the console
  and trick clicks) and name the one WebSocket the page may open.

The run's token is not in any file served: it is in the URL's fragment,
which the browser never sends. It protects the pilot's commands (the
WebSocket server itself checks neither Host nor Origin: ``pilot_relay.py``).
"""

from __future__ import annotations

import socket
import threading
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from marine_operator.live_view.server import LOOPBACK, url_host

FILES = {"/": "index.html", "/index.html": "index.html", "/console.js": "console.js", "/console.css": "console.css"}
TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".css": "text/css"}
LOOPBACK_NAMES = tuple(url_host(h) for h in LOOPBACK)  # as a Host header writes them


@dataclass(frozen=True)
class Answer:
    status: int
    file: str = ""  # the file to send (status 200)
    reason: str = ""  # why not (other statuses)


def check_request(path: str, host_header: str | None, origin: str | None, port: int) -> Answer:
    """What to answer a GET of ``path`` with these headers, on a server at loopback ``port``."""
    allowed = {f"{name}:{port}" for name in LOOPBACK_NAMES}
    if host_header not in allowed:
        return Answer(403, reason=f"Host {host_header!r} is not this machine's console (loopback, port {port})")
    if origin is not None and origin not in {f"http://{h}" for h in allowed}:
        return Answer(403, reason=f"Origin {origin!r} is not the console's own")
    route = path.split("?", 1)[0]
    if route == "/favicon.ico":
        return Answer(204)  # the browser asks; there is none
    name = FILES.get(route)
    if name is None:
        return Answer(404, reason=f"{path!r}: the console serves {', '.join(sorted(FILES))}")
    return Answer(200, file=name)


def security_headers(ws_port: int) -> dict[str, str]:
    """Headers of every answer: no framing, no caching, only this page's scripts, the view's WebSocket.
    A CSP source cannot name an IPv6 address: open the console as 127.0.0.1 or localhost."""
    sockets = " ".join(f"ws://{h}:{ws_port}" for h in LOOPBACK_NAMES if ":" not in h)
    return {
        "Content-Security-Policy": (
            f"default-src 'self'; connect-src {sockets}; frame-ancestors 'none'; base-uri 'none'; form-action 'none'"
        ),
        "X-Frame-Options": "DENY",
        "X-Content-Type-Options": "nosniff",
        "Referrer-Policy": "no-referrer",
        "Cache-Control": "no-store",
    }


class ConsoleSite:
    """Serve ``root``'s files on ``host``:``port`` (0: any free one) in a thread of its own; ``port`` is
    the port in use. ``refused(text)`` is told of each refused request (to log it)."""

    def __init__(self, root: Path, host: str, port: int, ws_port: int, refused=lambda text: None) -> None:
        self.refused_count = 0
        site = self
        headers = security_headers(ws_port)

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self) -> None:
                answer = check_request(self.path, self.headers.get("Host"), self.headers.get("Origin"), site.port)
                body = (root / answer.file).read_bytes() if answer.status == 200 else answer.reason.encode()
                if answer.status >= 400:
                    site.refused_count += 1
                    refused(f"console: {self.command} {self.path!r} refused ({answer.status}): {answer.reason}")
                self.send_response(answer.status)
                content_type = TYPES[Path(answer.file).suffix] if answer.status == 200 else "text/plain"
                self.send_header("Content-Type", content_type)
                self.send_header("Content-Length", str(len(body)))
                for key, value in headers.items():
                    self.send_header(key, value)
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, format: str, *args) -> None:
                pass  # refusals are logged by the node; the rest is the browser's business

        class Server(ThreadingHTTPServer):
            address_family = socket.AF_INET6 if ":" in host else socket.AF_INET
            daemon_threads = True

        self._server = Server((host, port), Handler)
        self.port = self._server.server_address[1]
        self._thread = threading.Thread(target=self._server.serve_forever, name="console", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(timeout=2.0)
