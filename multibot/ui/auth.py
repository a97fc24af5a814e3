"""Who may talk to the dashboard: the token rule, as an ASGI middleware.

On a loopback address (127.0.0.1, ::1, localhost) the dashboard needs no token, but a request
must name a loopback host and come from a loopback page (``Host`` and ``Origin`` checks), so a web
page elsewhere cannot reach it through the browser (DNS rebinding, cross-site POST). On any other
address it runs only with a token, and every request carries it: the ``X-Multibot-Token`` or
``Authorization: Bearer`` header, the ``token`` query parameter, or, for reads and the WebSocket,
the cookie the page sets on its first load. A state-changing request needs the header or the
query parameter (a cookie alone is not enough: it would let a foreign page's form through).
"""

from __future__ import annotations

import hmac
import ipaddress
import json
import secrets
from collections.abc import Awaitable, Callable
from http.cookies import SimpleCookie
from typing import Any
from urllib.parse import parse_qs, urlsplit

COOKIE = "multibot_token"
HEADER = "x-multibot-token"
LOOPBACK_NAMES = ("localhost",)
SAFE_METHODS = ("GET", "HEAD", "OPTIONS")

Scope = dict[str, Any]
ASGIApp = Callable[[Scope, Callable[[], Awaitable[Any]], Callable[[Any], Awaitable[None]]],
                   Awaitable[None]]


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and localhost (with or without brackets)."""
    host = host.strip("[]").lower()
    if host in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def new_token() -> str:
    return secrets.token_urlsafe(24)


def _hostname(value: str) -> str:
    """The host part of a ``Host`` header or an ``Origin`` URL."""
    if "//" in value:
        return urlsplit(value).hostname or ""
    return urlsplit("//" + value).hostname or ""


class TokenGuard:
    """Refuses (HTTP 403, WebSocket close 1008) any request that breaks the token rule."""

    def __init__(self, app: ASGIApp, token: str | None) -> None:
        self.app = app
        self.token = token

    def presented(self, scope: Scope) -> tuple[str | None, str | None]:
        """(token from header or query, token from cookie)."""
        headers = {k.decode("latin-1").lower(): v.decode("latin-1")
                   for k, v in scope.get("headers", [])}
        explicit = headers.get(HEADER)
        auth = headers.get("authorization", "")
        if explicit is None and auth.lower().startswith("bearer "):
            explicit = auth[7:].strip()
        if explicit is None:
            query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
            explicit = (query.get("token") or [None])[0]
        cookie = None
        if "cookie" in headers:
            jar = SimpleCookie()
            jar.load(headers["cookie"])
            cookie = jar[COOKIE].value if COOKIE in jar else None
        return explicit, cookie

    def check(self, scope: Scope) -> str | None:
        """The reason to refuse this request, or None to let it through."""
        headers = {k.decode("latin-1").lower(): v.decode("latin-1")
                   for k, v in scope.get("headers", [])}
        host = _hostname(headers.get("host", ""))
        origin = headers.get("origin")
        if self.token is None:
            if not is_loopback(host):
                return f"host {host!r} is not a loopback name: this dashboard is local only"
            if origin is not None and origin != "null" and not is_loopback(_hostname(origin)):
                return "requests from other sites are refused"
            return None
        explicit, cookie = self.presented(scope)
        if explicit is not None and hmac.compare_digest(explicit.encode(), self.token.encode()):
            return None
        safe = scope["type"] == "websocket" or scope.get("method", "GET") in SAFE_METHODS
        if safe and cookie is not None and hmac.compare_digest(cookie.encode(),
                                                               self.token.encode()):
            if origin is not None and _hostname(origin) != host:
                return "requests from other sites are refused"
            return None
        return "a valid token is required (X-Multibot-Token header or ?token=)"

    async def __call__(self, scope: Scope, receive: Any, send: Any) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        reason = self.check(scope)
        if reason is None:
            await self.app(scope, receive, send)
            return
        if scope["type"] == "websocket":
            await receive()  # websocket.connect; closing before accept answers HTTP 403
            await send({"type": "websocket.close", "code": 1008, "reason": reason[:120]})
            return
        body = json.dumps({"status": "forbidden", "reason": reason}).encode()
        await send({"type": "http.response.start", "status": 403,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})
