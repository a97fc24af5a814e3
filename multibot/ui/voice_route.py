"""``POST /api/voice``: the dashboard's push-to-talk recording in, what was heard out.

The body is the recording itself (a WAV file, ``Content-Type: audio/wav``), at most
``VOICE_BODY_MAX`` bytes: the server's ``ROUTE_BODY_LIMITS`` gives this route that cap, which
``TokenGuard`` enforces (413 beyond) before the route reads anything.
The answer: ``{"status": "heard", "transcript", "confidence", "confident", "override": null}``
for the operator to accept or edit in the command box (nothing moves yet), or, for a spoken
stop / hold / land, ``{"status": "stopped", ...}`` after the robots were halted at once,
without the language model, like the typed word. A bad recording: 400 with the reason; no
recogniser (``multibot[voice]`` not installed): 503. The token / Origin rule of
``multibot/ui/auth.py`` guards this route as every other.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse
from starlette.concurrency import run_in_threadpool

VOICE_BODY_MAX = 2 * 1024 * 1024  # [bytes] ~60 s of 16 kHz 16-bit mono, ~20 s at 48 kHz


def _refusal(reason: str, code: int) -> JSONResponse:
    return JSONResponse({"status": "refused", "reason": reason}, status_code=code)


def add_voice_route(app: FastAPI, session: Any) -> None:
    @app.post("/api/voice")
    async def voice(request: Request) -> JSONResponse:
        return await run_in_threadpool(_hear, session, await request.body())


def _hear(session: Any, body: bytes) -> JSONResponse:
    from multibot.voice.audio import AudioError, read_wav
    from multibot.voice.listen import hear
    from multibot.voice.recognizer import RecognizerError

    try:
        heard = hear(read_wav(body))
    except AudioError as exc:
        return _refusal(f"recording not usable: {exc}", 400)
    except (RecognizerError, ImportError) as exc:
        return _refusal(f"no speech recogniser here: {exc}", 503)
    if heard.override is not None:
        session.stop(source="voice", action=heard.override)
        return JSONResponse({"status": "stopped", **heard.to_dict()})
    return JSONResponse({"status": "heard", **heard.to_dict()})
