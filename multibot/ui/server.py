"""The web dashboard (``multibot serve``): REST for commands, WebSocket for live state.

One page (``static/``, plain HTML/JS/canvas, no build step) over one ``Session``
(multibot/ui/session.py), the same pipeline the console runs. The web framework stays here, at
the edge (STYLE.md §6): the session knows nothing of HTTP.

REST (JSON): ``GET /api/world``, ``GET /api/state``, ``GET /api/log?since=N``,
``POST /api/command {text}``, ``POST /api/stop``, ``POST /api/mode {mode}``,
``POST /api/manual {robot, vx, vy, vz, wz | action}``, ``POST /api/trial/start|finish|answer``,
``GET /api/trials``, ``GET /api/camera.jpg[?robot=NAME]`` (the first UAV's camera, or that
robot's), ``GET /api/grid.png[?robot=NAME]`` (the first UGV's map, or that UGV's),
``POST /api/voice`` (a WAV recording, at most ``VOICE_BODY_MAX`` bytes: the transcript, or a
spoken stop / hold / land carried out at once; multibot/ui/voice_route.py).
WebSocket ``/ws``: a ``hello`` (world + recent log), then ``state`` messages at ``rate`` Hz, each
with the log events that are new since the last.

Every route sits behind ``TokenGuard`` (multibot/ui/auth.py): token and Origin rule, security
headers, request bodies capped at 64 KiB (413), or at the route's own cap in ``ROUTE_BODY_LIMITS``.
A body that does not validate is answered 422 with the reasons, never with the input echoed.
"""

from __future__ import annotations

import asyncio
import threading
import time
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import uvicorn
from fastapi import FastAPI, Query, Request, WebSocket, WebSocketDisconnect
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, ConfigDict, Field, field_validator
from starlette.concurrency import run_in_threadpool

from multibot.domain.errors import RefusalError
from multibot.ui.auth import BODY_LIMIT, COOKIE, TokenGuard, check_token
from multibot.ui.voice_route import VOICE_BODY_MAX, add_voice_route

STATIC = Path(str(resources.files("multibot") / "ui" / "static"))
STATE_RATE = 10.0  # [Hz] WebSocket state messages
COMMAND_MAX = 500  # characters of one typed command
ROBOT_NAME_MAX = 32  # characters of a robot's name in a query (``?robot=uav2``)
VOICE_BODY_LIMIT = VOICE_BODY_MAX  # [bytes] an audio upload (``POST /api/voice``): 2 MiB
# [bytes] routes whose bodies may be larger than auth.BODY_LIMIT (64 KiB)
ROUTE_BODY_LIMITS: dict[str, int] = {"/api/voice": VOICE_BODY_LIMIT}
ERRORS_SHOWN = 5  # validation errors named in a 422 reply


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")

    @field_validator("*", mode="before")
    @classmethod
    def _text_is_unicode(cls, value: Any) -> Any:
        """A string that cannot be UTF-8 (a lone surrogate from JSON ``"\\ud800"``) is refused
        here, as a 422, not deep in the session as a 500."""
        if isinstance(value, str):
            try:
                value.encode("utf-8")
            except UnicodeEncodeError:
                raise ValueError("the text is not valid Unicode (a lone surrogate)") from None
        return value


class CommandBody(_Body):
    text: str = Field(min_length=1, max_length=COMMAND_MAX)


class ModeBody(_Body):
    mode: str


class ManualBody(_Body):
    robot: str = Field(min_length=1, max_length=32)  # uav, ugv; in a fleet uav2, ugv1 ...
    vx: float = 0.0
    vy: float = 0.0
    vz: float = 0.0
    wz: float = 0.0
    action: Literal["takeoff", "land"] | None = None


class TrialStartBody(_Body):
    condition: str
    participant: str = Field(default="", max_length=80)


class TrialFinishBody(_Body):
    success: bool
    reason: str = Field(default="", max_length=200)


class TrialAnswerBody(_Body):
    self_evaluation: int
    consumption: int


def _refused(exc: RefusalError) -> JSONResponse:
    return JSONResponse({"status": "refused", "reason": exc.reason}, status_code=409)


def create_app(session: Any, *, token: str | None = None,
               rate: float = STATE_RATE) -> TokenGuard:
    """The dashboard over ``session``, behind the token rule (``token`` None: loopback only).
    The FastAPI app itself is the returned guard's ``.app``; a route with a larger body cap
    than 64 KiB names it in ``ROUTE_BODY_LIMITS``."""
    app = FastAPI(title="MultiBotGPT dashboard", docs_url=None, redoc_url=None,
                  openapi_url=None)

    @app.exception_handler(RefusalError)
    async def refusal(_: Request, exc: RefusalError) -> JSONResponse:
        return _refused(exc)

    @app.exception_handler(RequestValidationError)
    async def invalid(_: Request, exc: RequestValidationError) -> JSONResponse:
        errors = [{"loc": [str(p)[:40] for p in e.get("loc", ())],
                   "msg": str(e.get("msg", ""))[:200]} for e in exc.errors()[:ERRORS_SHOWN]]
        return JSONResponse({"status": "invalid", "errors": errors}, status_code=422)

    @app.get("/")
    def index(request: Request) -> Response:
        response = FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})
        query_token = request.query_params.get("token")
        if token is not None and query_token == token:  # the guard checked it already
            response.set_cookie(COOKIE, token, samesite="strict", httponly=False)
        return response

    @app.get("/api/health")
    def health() -> dict[str, Any]:
        return {"ok": True, "time": time.time()}

    @app.get("/api/world")
    def world() -> dict[str, Any]:
        return session.world_dict()

    @app.get("/api/state")
    def state() -> dict[str, Any]:
        return session.state()

    @app.get("/api/log")
    def log(since: int = 0, limit: int = 500) -> dict[str, Any]:
        events = session.events.since(since, limit=max(1, min(limit, 2000)))
        return {"events": [e.to_dict() for e in events], "last": session.events.last_seq}

    @app.post("/api/command")
    def command(body: CommandBody) -> JSONResponse:
        result = session.submit(body.text, source="web")
        code = 409 if result.status == "refused" else 202
        return JSONResponse(result.to_dict(), status_code=code)

    @app.post("/api/stop")
    def stop() -> dict[str, Any]:
        session.stop(source="web")
        return {"status": "stopped"}

    @app.post("/api/mode")
    def mode(body: ModeBody) -> dict[str, Any]:
        session.set_mode(body.mode)
        return {"status": "ok", "mode": session.mode}

    @app.post("/api/manual")
    def manual(body: ManualBody) -> dict[str, Any]:
        if body.action == "takeoff":
            session.manual.takeoff(robot=body.robot)
            return {"status": "ok", "action": "takeoff"}
        if body.action == "land":
            session.manual.land(body.robot)
            return {"status": "ok", "action": "land"}
        cmd = session.manual.command(body.robot, vx=body.vx, vy=body.vy, vz=body.vz, wz=body.wz)
        return {"status": "ok", "command": cmd.to_dict()}

    @app.post("/api/trial/start")
    def trial_start(body: TrialStartBody) -> dict[str, Any]:
        return {"status": "ok", "trial": session.trial_start(body.condition, body.participant)}

    @app.post("/api/trial/finish")
    def trial_finish(body: TrialFinishBody) -> dict[str, Any]:
        return {"status": "ok", "trial": session.trial_finish(body.success, body.reason)}

    @app.post("/api/trial/answer")
    def trial_answer(body: TrialAnswerBody) -> dict[str, Any]:
        trial = session.trial_answer(body.self_evaluation, body.consumption)
        return {"status": "ok", "trial": trial, "results": str(session.trials.path)}

    @app.get("/api/trials")
    def trials() -> dict[str, Any]:
        return {"path": str(session.trials.path), "trials": session.trials.records()}

    @app.get("/api/camera.jpg")
    def camera(robot: str | None = Query(default=None, max_length=ROBOT_NAME_MAX)) -> Response:
        return _image_response(session.camera_jpeg(robot), "image/jpeg")

    @app.get("/api/grid.png")
    def grid(robot: str | None = Query(default=None, max_length=ROBOT_NAME_MAX)) -> Response:
        return _image_response(session.grid_png(robot), "image/png")

    add_voice_route(app, session)

    @app.websocket("/ws")
    async def live(ws: WebSocket) -> None:
        await ws.accept()
        seq = session.events.last_seq
        recent = session.events.since(max(0, seq - 200))
        failed = False
        try:
            await ws.send_json({"type": "hello", "world": session.world_dict(),
                                "log": [e.to_dict() for e in recent]})
            while True:
                try:  # off the event loop: the state takes the simulator's and the map's locks
                    message = await run_in_threadpool(session.state)
                except Exception as exc:  # say it once in the log; keep the connection
                    if not failed:
                        session.events.append("error", f"live state failed: {exc!r}",
                                              level="error")
                    failed = True
                    message = {}
                events = session.events.since(seq)
                if events:
                    seq = events[-1].seq
                message["type"] = "state" if message else "events"
                message["events"] = [e.to_dict() for e in events]
                await ws.send_json(message)
                await asyncio.sleep(1.0 / rate)
        except (WebSocketDisconnect, RuntimeError):
            return

    app.mount("/static", StaticFiles(directory=STATIC), name="static")
    return TokenGuard(app, token, body_limit=BODY_LIMIT, route_limits=ROUTE_BODY_LIMITS)


class WebServer:
    """The dashboard served from a background thread (the console runs it beside itself)."""

    def __init__(self, session: Any, host: str = "127.0.0.1", port: int = 8765, *,
                 token: str | None = None) -> None:
        # an empty or short token is refused (TokenError); off loopback one is made up
        token = check_token(token, host)
        self.host, self.port, self.token = host, port, token
        config = uvicorn.Config(create_app(session, token=token), host=host, port=port,
                                log_level="warning", access_log=False,
                                lifespan="off")
        self._server = uvicorn.Server(config)
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        shown = "127.0.0.1" if host in ("0.0.0.0", "[::]") else host
        base = f"http://{shown}:{self.port}/"
        return base + (f"?token={self.token}" if self.token else "")

    def start(self, timeout: float = 10.0) -> WebServer:
        self._thread = threading.Thread(target=self._server.run, name="multibot-web",
                                        daemon=True)
        self._thread.start()
        deadline = time.monotonic() + timeout
        while not self._server.started:
            if not self._thread.is_alive():
                raise OSError(f"the dashboard could not bind {self.host}:{self.port}")
            if time.monotonic() > deadline:
                raise TimeoutError("the dashboard did not start")
            time.sleep(0.02)
        return self

    def run(self) -> None:
        """Serve in the calling thread until Ctrl-C."""
        self._server.run()

    def stop(self) -> None:
        self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(timeout=5)


def _image_response(data: bytes | None, media_type: str) -> Response:
    """A live image, never cached; 204 while there is none yet."""
    if data is None:
        return Response(status_code=204)
    return Response(data, media_type=media_type, headers={"Cache-Control": "no-store"})
