"""The ``openai`` backend: any OpenAI-compatible chat-completions server, through the official
``openai`` SDK (OpenAI, Ollama, vLLM, llama.cpp's server, LM Studio).

Algorithm 1 of the paper (send the command, wait up to ``timeout`` = 15 s, resend on a timeout)
without its unbounded goto: at most ``1 + retries`` tries, waiting ``backoff`` seconds before the
first resend and twice as long before each next one. Timeouts, connection errors, rate limits
and 5xx answers are retried; after the last try ``LLMTimeout`` (all tries timed out) or
``LLMError`` is raised. The SDK's own retries are off so that this loop is the only one.

Structured output, where the server has it: the first request asks for the library's JSON
Schema (``response_format`` ``json_schema``); a server that rejects that (400/422) is asked for
``json_object`` (with the schema, the llama.cpp server's dialect), then for plain text. The mode
that worked is kept for the next calls. Either way the Clue Core parses and validates the reply.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import LLMError, LLMTimeout
from multibot.domain.language import LLMBackend, Message
from multibot.llm.constraints import plan_json_schema

MODES = ("json_schema", "json_object", "text")


class OpenAIChatBackend(LLMBackend):
    """Chat completions over HTTP; options as in ``core/config.py``'s ``openai`` section."""

    name = "openai"

    def __init__(self, library: CompetencyLibrary, *, base_url: str | None = None,
                 model: str = "gpt-4o-mini", api_key: str | None = None, timeout: float = 15.0,
                 retries: int = 2, backoff: float = 0.5, structured: bool = True,
                 max_tokens: int = 400, temperature: float = 0.0, **options: Any) -> None:
        super().__init__(library)
        try:
            import openai
        except ImportError as exc:  # pragma: no cover - a pinned dependency
            raise LLMError(f"the openai package is not installed: {exc}") from None
        self._openai = openai
        self.model = model
        self.timeout = float(timeout)  # [s] per try
        self.retries = int(retries)
        self.backoff = float(backoff)  # [s]
        self.max_tokens = int(max_tokens)
        self.temperature = float(temperature)
        self.mode = MODES[0] if structured else "text"
        self._schema = plan_json_schema(library)
        self._client = openai.OpenAI(base_url=base_url, api_key=api_key or "not-needed",
                                     timeout=self.timeout, max_retries=0)
        self._lock = threading.Lock()
        self.attempts = 0  # tries made by the last ``complete`` (for tests and logs)

    def _response_format(self) -> dict[str, Any] | None:
        if self.mode == "json_schema":
            return {"type": "json_schema",
                    "json_schema": {"name": "plan", "schema": self._schema, "strict": False}}
        if self.mode == "json_object":
            return {"type": "json_object", "schema": self._schema}
        return None

    def _request(self, messages: list[Message]) -> str:
        kwargs: dict[str, Any] = {
            "model": self.model,
            "messages": [{"role": m.role, "content": m.content} for m in messages],
            "max_tokens": self.max_tokens,
            "temperature": self.temperature,
        }
        fmt = self._response_format()
        if fmt is not None:
            kwargs["response_format"] = fmt
        response = self._client.chat.completions.create(**kwargs)
        if not response.choices:
            raise LLMError("the server answered with no choices")
        content = response.choices[0].message.content
        if content is None:
            raise LLMError("the server answered with an empty message")
        return content

    def _format_rejected(self, exc: Exception) -> bool:
        """Whether the server rejected the structured-output request (400/422, or another
        status whose message names ``response_format``: llama.cpp's server answers 500)."""
        oa = self._openai
        if isinstance(exc, oa.BadRequestError | oa.UnprocessableEntityError):
            return True
        return "response_format" in str(exc)

    def _retryable(self, exc: Exception) -> bool:
        oa = self._openai
        if isinstance(exc, oa.APIConnectionError | oa.RateLimitError | oa.InternalServerError):
            return True
        return isinstance(exc, oa.APIStatusError) and exc.status_code >= 500

    def complete(self, messages: list[Message]) -> str:
        oa = self._openai
        with self._lock:
            self.attempts = 0
            timeouts = 0
            last: Exception | None = None
            tries = self.retries + 1
            while self.attempts < tries:
                self.attempts += 1
                try:
                    return self._request(messages)
                except oa.APIStatusError as exc:
                    if self.mode != "text" and self._format_rejected(exc):
                        self.mode = MODES[MODES.index(self.mode) + 1]  # a step down, not a retry
                        self.attempts -= 1
                        continue
                    if not self._retryable(exc):
                        raise LLMError(f"the server refused the request: {exc}") from None
                    last = exc
                except oa.APITimeoutError as exc:
                    timeouts += 1
                    last = exc
                except oa.OpenAIError as exc:
                    if not self._retryable(exc):
                        raise LLMError(f"the server failed: {exc}") from None
                    last = exc
                if self.attempts < tries:
                    time.sleep(self.backoff * 2 ** (self.attempts - 1))
            if timeouts == tries:
                raise LLMTimeout(f"no reply within {self.timeout:g} s, {tries} tries")
            raise LLMError(f"the server failed after {tries} tries: {last}")

    def close(self) -> None:
        self._client.close()
