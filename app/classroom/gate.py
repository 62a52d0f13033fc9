"""Join codes: who may open the page and the websocket, checked before Viser sees them.

Viser checks nothing about who connects. Its websocket server answers plain HTTP requests
(the page) and websocket upgrades in one ``process_request`` hook, which sees each request
before any byte of the scene is sent. :func:`gated_server` wraps that hook while the
:class:`viser.ViserServer` is being built: a request must carry a valid code, either as
``?code=...`` in its URL or in the ``guidesim_code`` cookie the page sets when it is opened
with a valid code (the page's websocket URL drops the query string, the cookie goes along).
A request without one gets a small "this classroom needs a join code" page (HTTP 403) or
a refused upgrade; a wrong code is logged without the code itself.

Codes come from the command line, else an environment variable, else are random
(:func:`make_code`); they are printed only in the start banner.
"""

from __future__ import annotations

import contextlib
import hmac
import http
import os
import secrets
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from http.cookies import SimpleCookie
from typing import TYPE_CHECKING, Any
from urllib.parse import parse_qs, urlsplit

if TYPE_CHECKING:  # websockets (and asyncio) load when a server is built, not with the CLI
    from websockets.http11 import Response

COOKIE = "guidesim_code"
SEAT_COOKIE = "guidesim_seat"  # a random id per browser: a reload finds its session again
ENV_STUDENT = "GUIDESIM_STUDENT_CODE"
ENV_TEACHER = "GUIDESIM_TEACHER_CODE"
ENV_CODE = "GUIDESIM_CODE"  # the single shared robot on a non-loopback host
CODE_CHARS = "abcdefghjkmnpqrstuvwxyz23456789"  # no 0/o, 1/l/i: read aloud in a classroom
MIN_CODE_LEN = 4
MAX_CODE_LEN = 64

REFUSED_PAGE = """<!doctype html><html><head><meta charset="utf-8"><title>guidesim</title>
<style>body{{font-family:sans-serif;max-width:36em;margin:4em auto;line-height:1.5}}</style>
</head><body><h1>{title}</h1><p>{text}</p></body></html>"""
NEEDS_CODE = (
    "This classroom needs a join code",
    "Open the link your teacher gave you: it ends in <code>?code=...</code>.",
)
WRONG_CODE = (
    "This join code is not valid",
    "Check the link your teacher gave you (the part after <code>?code=</code>).",
)


class CodeError(ValueError):
    """A join code given on the command line or in the environment is unusable."""


def make_code(n: int = 8) -> str:
    """A random code of ``n`` characters a person can read out loud."""
    return "".join(secrets.choice(CODE_CHARS) for _ in range(n))


def check_code(code: str, what: str) -> str:
    """``code`` if it is 4-64 URL-safe characters, else :class:`CodeError`."""
    ok = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_")
    if not (MIN_CODE_LEN <= len(code) <= MAX_CODE_LEN) or not set(code) <= ok:
        raise CodeError(
            f"{what}: a join code needs {MIN_CODE_LEN}-{MAX_CODE_LEN} letters, digits, - or _"
        )
    return code


def pick_code(given: str | None, env: str, what: str) -> str:
    """The command-line code, else the environment variable ``env``, else a random one."""
    code = given if given else os.environ.get(env, "")
    return check_code(code, what) if code else make_code()


@dataclass(frozen=True)
class Codes:
    """Role by code: ``{"student": ..., "teacher": ...}`` or ``{"user": ...}``."""

    by_role: dict[str, str]

    def role_of(self, code: str | None) -> str | None:
        if not code:
            return None
        for role, c in self.by_role.items():
            if hmac.compare_digest(code.encode(), c.encode()):
                return role
        return None


def _cookie(headers: Any, name: str) -> str | None:
    raw = headers.get("Cookie", "") if headers is not None else ""
    cookie: SimpleCookie = SimpleCookie()
    try:
        cookie.load(raw)
    except Exception:
        return None
    morsel = cookie.get(name)
    return morsel.value if morsel is not None else None


def request_code(path: str, headers: Any) -> tuple[str | None, bool]:
    """(code, from_query) of a request: ``?code=`` wins over the cookie."""
    query = parse_qs(urlsplit(path).query)
    if query.get("code"):
        return query["code"][0], True
    return _cookie(headers, COOKIE), False


def request_seat(headers: Any) -> str | None:
    """The browser's seat id (a cookie of 16-64 URL-safe characters), or None."""
    seat = _cookie(headers, SEAT_COOKIE)
    try:
        return check_code(seat, "seat") if seat and len(seat) >= 16 else None
    except CodeError:
        return None


def _page(status: http.HTTPStatus, title: str, text: str) -> Response:
    from websockets.datastructures import Headers
    from websockets.http11 import Response

    body = REFUSED_PAGE.format(title=title, text=text).encode()
    headers = Headers()
    headers["Content-Type"] = "text/html; charset=utf-8"
    headers["Content-Length"] = str(len(body))
    headers["Cache-Control"] = "no-store"
    return Response(status.value, status.phrase, headers, body)


class Gate:
    """The ``process_request`` check; ``log`` gets one line per refused request."""

    def __init__(self, codes: Codes, log: Callable[[str], None] | None = None) -> None:
        self.codes = codes
        self.log = log or (lambda line: print(line, file=sys.stderr, flush=True))
        self.refused = 0  # requests refused since start

    def role_of_request(self, request: Any) -> str | None:
        code, _ = request_code(request.path, request.headers)
        return self.codes.role_of(code)

    def check(self, connection: Any, request: Any) -> Response | None:
        """None lets the request through (to Viser); a Response refuses it."""
        code, _ = request_code(request.path, request.headers)
        role = self.codes.role_of(code)
        upgrade = request.headers.get("Upgrade", "").lower() == "websocket"
        if role is None:
            self.refused += 1
            peer = getattr(connection, "remote_address", None)
            what = "websocket" if upgrade else "page"
            why = "no join code" if not code else "a wrong join code"
            self.log(f"guidesim: refused {what} request from {peer}: {why}")
            return _page(http.HTTPStatus.FORBIDDEN, *(WRONG_CODE if code else NEEDS_CODE))
        return None

    def set_cookie(self, request: Any, response: Response) -> Response:
        """A page opened with a valid ``?code=`` keeps it in a cookie for its websocket, and
        a browser without a seat gets one."""
        code, from_query = request_code(request.path, request.headers)
        if from_query and self.codes.role_of(code) is not None:
            response.headers["Set-Cookie"] = f"{COOKIE}={code}; Path=/; SameSite=Strict; HttpOnly"
        if request_seat(request.headers) is None:
            seat = secrets.token_urlsafe(18)
            response.headers["Set-Cookie"] = f"{SEAT_COOKIE}={seat}; Path=/; SameSite=Strict"
        return response


_patch_lock = threading.Lock()


@contextlib.contextmanager
def gated_server(gate: Gate) -> Iterator[None]:
    """While a ``viser.ViserServer`` is built inside this block, its websocket server runs
    every request through ``gate`` first (Viser's own page handler comes after)."""
    import websockets.asyncio.server as ws_server

    with _patch_lock:
        original = ws_server.serve

        def serve(*args: Any, **kwargs: Any) -> Any:
            inner = kwargs.get("process_request")

            def process_request(connection: Any, request: Any) -> Any:
                refused = gate.check(connection, request)
                if refused is not None:
                    return refused
                response = inner(connection, request) if inner is not None else None
                if response is not None:
                    response = gate.set_cookie(request, response)
                return response

            kwargs["process_request"] = process_request
            return original(*args, **kwargs)

        ws_server.serve = serve  # type: ignore[misc,assignment]
        try:
            yield
        finally:
            ws_server.serve = original  # type: ignore[misc]


def connection_info(server: Any, gate: Gate, client_id: int) -> tuple[str | None, str | None]:
    """(role, seat) of a connected client, from its websocket handshake request."""
    conn = server._websock_server._live_connections.get(client_id)
    request = getattr(conn, "request", None)
    if request is None:
        return None, None
    return gate.role_of_request(request), request_seat(request.headers)
