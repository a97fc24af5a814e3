"""Who may talk to the dashboard, and how much: the token rule and the hardening, as one ASGI
middleware in front of the app.

Binding: only ``127.0.0.1`` and ``::1`` count as loopback binds (:func:`is_loopback_bind`); on
any other address the dashboard runs only with a token (:func:`check_token`: at least
``TOKEN_MIN`` characters, never empty).

Without a token (loopback bind) a request must name a loopback host (``Host``, against DNS
rebinding), and a state-changing request (anything but GET/HEAD/OPTIONS) or a WebSocket must come
from the dashboard's own page: an ``Origin`` equal to the ``Host`` it was sent to. A missing
``Origin`` or ``Origin: null`` (a sandboxed frame, a ``file://`` page) is refused, and so is a page
of another origin, loopback or not. With a token, every request carries it: the
``X-Multibot-Token`` or ``Authorization: Bearer`` header, the ``token`` query parameter, or, for
reads and the WebSocket, the cookie the page sets on its first load (a cookie alone never writes,
and a WebSocket on the cookie needs the dashboard's own ``Origin``).

Every response carries ``X-Frame-Options: DENY`` and a CSP with ``frame-ancestors 'none'`` (no
clickjacking of STOP), ``nosniff`` and ``Referrer-Policy: no-referrer`` (the token may be in the
address). Request bodies are capped (:data:`BODY_LIMIT`, per route in ``route_limits``) with 413.
"""

from __future__ import annotations

import hmac
import json
import secrets
from collections.abc import Awaitable, Callable, Mapping
from http.cookies import CookieError, SimpleCookie
from typing import Any
from urllib.parse import parse_qs, urlsplit

COOKIE = "multibot_token"
HEADER = "x-multibot-token"
LOOPBACK_NAMES = ("localhost",)
LOOPBACK_BINDS = ("127.0.0.1", "::1")
SAFE_METHODS = ("GET", "HEAD", "OPTIONS")
TOKEN_MIN = 16  # characters of a token given by the operator
BODY_LIMIT = 64 * 1024  # [bytes] of a request body, unless its route says otherwise
SECURITY_HEADERS = (
    (b"x-frame-options", b"DENY"),
    (b"content-security-policy",
     b"frame-ancestors 'none'; base-uri 'none'; object-src 'none'; form-action 'self'"),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
)

Scope = dict[str, Any]
ASGIApp = Callable[[Scope, Callable[[], Awaitable[Any]], Callable[[Any], Awaitable[None]]],
                   Awaitable[None]]


class TokenError(ValueError):
    """A token that must not be used (empty, too short, or missing off loopback)."""


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and localhost (with or without brackets): a ``Host`` name
    that a request to a loopback dashboard may carry."""
    import ipaddress

    host = host.strip("[]").lower()
    if host in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def is_loopback_bind(host: str) -> bool:
    """Whether binding ``host`` keeps the dashboard on this machine's loopback: only
    127.0.0.1 and ::1 (any other address, 127.0.0.2 and names included, needs a token)."""
    return host.strip("[]").lower() in LOOPBACK_BINDS


def new_token() -> str:
    return secrets.token_urlsafe(24)


def check_token(token: str | None, host: str) -> str | None:
    """The token to serve ``host`` with: refuses an empty or short one (``TokenError``); off
    loopback, one is made up when none is given."""
    if token is not None:
        if not token.strip():
            raise TokenError("the token is empty: give one of at least "
                             f"{TOKEN_MIN} characters, or none on 127.0.0.1")
        if len(token) < TOKEN_MIN:
            raise TokenError(f"the token is {len(token)} characters long: it needs at least "
                             f"{TOKEN_MIN}")
        if not token.isascii() or not token.isprintable():
            raise TokenError("the token must be printable ASCII")
        return token
    return None if is_loopback_bind(host) else new_token()


def _split_host(value: str) -> tuple[str, int | None]:
    """(host name, port) of a ``Host`` header or an ``Origin`` URL; ("", None) if unreadable."""
    try:
        parts = urlsplit(value if "//" in value else "//" + value)
        port = parts.port
        if port is None and parts.scheme:
            port = {"http": 80, "https": 443, "ws": 80, "wss": 443}.get(parts.scheme)
        return (parts.hostname or "", port)
    except ValueError:  # "[::1", a port out of range, ...
        return "", None


def _same_origin(origin: str, host: str) -> bool:
    """Whether the page at ``origin`` is the dashboard reached as ``host`` (it serves plain
    http: an https page is another origin)."""
    o_host, o_port = _split_host(origin)
    h_host, h_port = _split_host(host)
    if h_port is None:
        h_port = 80
    return bool(o_host) and origin.lower().startswith("http://") and \
        o_host == h_host and o_port == h_port


def _headers(scope: Scope) -> dict[str, str]:
    return {k.decode("latin-1").lower(): v.decode("latin-1")
            for k, v in scope.get("headers", [])}


def _equal(a: str, b: str) -> bool:
    return hmac.compare_digest(a.encode("utf-8", "surrogatepass"),
                               b.encode("utf-8", "surrogatepass"))


class TokenGuard:
    """Refuses (HTTP 403, WebSocket close 1008) any request that breaks the token rule, answers
    413 to a body over its route's limit, and adds the security headers to every response."""

    def __init__(self, app: ASGIApp, token: str | None, *, body_limit: int = BODY_LIMIT,
                 route_limits: Mapping[str, int] | None = None) -> None:
        if token is not None and len(token) < TOKEN_MIN:
            raise TokenError(f"a token needs at least {TOKEN_MIN} characters")
        self.app = app
        self.token = token
        self.body_limit = body_limit
        self.route_limits = dict(route_limits or {})

    def limit(self, path: str) -> int:
        """The most bytes a request body to ``path`` may have."""
        return self.route_limits.get(path, self.body_limit)

    def presented(self, scope: Scope) -> tuple[str | None, str | None]:
        """(token from header or query, token from cookie)."""
        headers = _headers(scope)
        explicit = headers.get(HEADER)
        auth = headers.get("authorization", "")
        if explicit is None and auth.lower().startswith("bearer "):
            explicit = auth[7:].strip()
        if explicit is None:
            query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
            explicit = (query.get("token") or [None])[0]
        cookie = None
        if "cookie" in headers:
            jar: SimpleCookie = SimpleCookie()
            try:
                jar.load(headers["cookie"])
            except CookieError:
                jar = SimpleCookie()
            cookie = jar[COOKIE].value if COOKIE in jar else None
        return explicit, cookie

    def check(self, scope: Scope) -> str | None:
        """The reason to refuse this request, or None to let it through."""
        headers = _headers(scope)
        host = headers.get("host", "")
        origin = headers.get("origin")
        changing = scope["type"] == "websocket" or scope.get("method", "GET") not in SAFE_METHODS
        if self.token is None:
            if not is_loopback(_split_host(host)[0]):
                return f"host {host[:60]!r} is not a loopback name: this dashboard is local only"
            if origin is not None and not _same_origin(origin, host):
                return "requests from other sites are refused"
            if changing and origin is None:
                return "a request that changes something must come from the dashboard's page " \
                       "(no Origin header)"
            return None
        explicit, cookie = self.presented(scope)
        if explicit is not None and _equal(explicit, self.token):
            return None
        if not changing or scope["type"] == "websocket":
            if cookie is not None and _equal(cookie, self.token):
                if scope["type"] == "websocket" and (origin is None
                                                     or not _same_origin(origin, host)):
                    return "requests from other sites are refused"
                if origin is not None and not _same_origin(origin, host):
                    return "requests from other sites are refused"
                return None
        return "a valid token is required (X-Multibot-Token header or ?token=)"

    async def __call__(self, scope: Scope, receive: Any, send: Any) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        reason = self.check(scope)
        if reason is not None:
            if scope["type"] == "websocket":
                await receive()  # websocket.connect; closing before accept answers HTTP 403
                await send({"type": "websocket.close", "code": 1008, "reason": reason[:120]})
                return
            await _reply(send, 403, {"status": "forbidden", "reason": reason})
            return
        if scope["type"] == "websocket":
            await self.app(scope, receive, send)
            return
        await self._limited(scope, receive, _with_security_headers(send))

    async def _limited(self, scope: Scope, receive: Any, send: Any) -> None:
        """Run the app with the body capped: 413 when the declared or the received length is
        over the route's limit."""
        limit = self.limit(scope.get("path", ""))
        declared = _headers(scope).get("content-length")
        too_big = {"status": "too_large",
                   "reason": f"the request body is over {limit} bytes"}
        if declared is not None:
            try:
                if int(declared) > limit:
                    await _reply(send, 413, too_big)
                    return
            except ValueError:
                await _reply(send, 400, {"status": "bad_request",
                                         "reason": "Content-Length is not a number"})
                return
        chunks: list[bytes] = []
        received = 0
        more = True
        while more:  # read the whole body first (it is small): the app sees it only if allowed
            message = await receive()
            if message["type"] != "http.request":  # the client went away
                return
            chunk = message.get("body", b"")
            received += len(chunk)
            if received > limit:
                await _reply(send, 413, too_big)
                return
            chunks.append(chunk)
            more = bool(message.get("more_body", False))
        body = b"".join(chunks)
        replayed = False

        async def replay() -> Any:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)


def _with_security_headers(send: Any) -> Any:
    async def wrapped(message: dict[str, Any]) -> None:
        if message["type"] == "http.response.start":
            names = {k.lower() for k, _ in message.get("headers", [])}
            extra = [(k, v) for k, v in SECURITY_HEADERS if k not in names]
            message = {**message, "headers": [*message.get("headers", []), *extra]}
        await send(message)

    return wrapped


async def _reply(send: Any, status: int, content: dict[str, Any]) -> None:
    body = json.dumps(content).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(body)).encode()),
                            *SECURITY_HEADERS]})
    await send({"type": "http.response.body", "body": body})
