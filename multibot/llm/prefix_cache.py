"""A KV-cache file for the local model's fixed prompt prefix (rule text + few-shot turns).

In one process llama.cpp keeps the KV cache of the longest common token prefix between calls.
This module carries that cache across processes, so that a one-shot ``multibot plan`` does not
evaluate the ~1300-token prefix again: after the first call the context's state and its tokens
are written with ``llama_state_save_file``; a new process reads them back with
``llama_state_load_file``, and llama-cpp-python's prefix match then evaluates only the part of
the next prompt that differs. Correctness does not rest on the file name: the stored tokens are
compared with the new prompt token by token, and only the common prefix is reused.

The file name hashes the model file (path, size, mtime), the context size, the llama-cpp-python
version and the prefix text, so an edited competency library or another model gets a new file.
Files live in ``$MULTIBOT_CACHE_DIR``, else ``$XDG_CACHE_HOME/multibot``, else
``~/.cache/multibot``. Any failure here only means no cache: it never fails a plan.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any


def cache_dir(env: Mapping[str, str] | None = None) -> Path:
    env = os.environ if env is None else env
    if env.get("MULTIBOT_CACHE_DIR"):
        return Path(env["MULTIBOT_CACHE_DIR"])
    base = env.get("XDG_CACHE_HOME") or str(Path(env.get("HOME", "~")).expanduser() / ".cache")
    return Path(base) / "multibot"


def state_path(model_path: Path, n_ctx: int, prefix_text: str,
               env: Mapping[str, str] | None = None) -> Path:
    """The cache file for this model, context size and prompt prefix."""
    import llama_cpp

    st = model_path.stat()
    key = "|".join((str(model_path.resolve()), str(st.st_size), str(st.st_mtime_ns), str(n_ctx),
                    llama_cpp.__version__, prefix_text))
    return cache_dir(env) / f"local-{hashlib.sha256(key.encode()).hexdigest()[:20]}.kv"


def save_state(llm: Any, path: Path) -> bool:
    """Write the context's KV state and tokens to ``path`` (atomically); False on failure."""
    import llama_cpp

    try:
        tokens = [int(t) for t in llm._input_ids]
        if not tokens:
            return False
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        array = (llama_cpp.llama_token * len(tokens))(*tokens)
        if not llama_cpp.llama_state_save_file(llm._ctx.ctx, str(tmp).encode(), array,
                                               len(tokens)):
            tmp.unlink(missing_ok=True)
            return False
        os.replace(tmp, path)
        return True
    except Exception:  # noqa: BLE001 - a cache: never fail the caller
        return False


def load_state(llm: Any, path: Path) -> int:
    """Read ``path`` into the context; the number of tokens restored (0: none)."""
    import llama_cpp

    if not path.is_file():
        return 0
    try:
        capacity = int(llm.n_ctx())
        array = (llama_cpp.llama_token * capacity)()
        count = ctypes.c_size_t(0)
        if not llama_cpp.llama_state_load_file(llm._ctx.ctx, str(path).encode(), array, capacity,
                                               ctypes.byref(count)):
            path.unlink(missing_ok=True)
            return 0
        n = int(count.value)
        llm.input_ids[:n] = array[:n]
        llm.n_tokens = n
        llm._requires_eval = True  # restored logits are stale: decode before sampling
        return n
    except Exception:  # noqa: BLE001 - a cache: never fail the caller
        llm.n_tokens = 0  # nothing of a half-read state is trusted
        return 0
