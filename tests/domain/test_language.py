import pytest

from multibot.domain.errors import ConfigError
from multibot.domain.language import BUILTIN_MODULES
from multibot.llm import LLMBackend, Message, backend_names, make_backend
from multibot.llm.scripted import ScriptedBackend


def test_builtin_backends_are_known():
    assert {"local", "openai", "similarity", "scripted"} <= set(backend_names())
    assert set(BUILTIN_MODULES) <= set(backend_names())


def test_make_backend_by_name(library):
    backend = make_backend("scripted", library, replies=["a", RuntimeError("b")])
    assert isinstance(backend, ScriptedBackend) and backend.library is library
    assert backend.complete([Message("user", "x")]) == "a"
    with pytest.raises(RuntimeError):
        backend.complete([])
    assert len(backend.calls) == 2


def test_unknown_name_suggests(library):
    with pytest.raises(ConfigError, match="did you mean 'similarity'"):
        make_backend("similarty", library)


def test_duplicate_names_are_rejected():
    with pytest.raises(TypeError, match="taken"):
        class Again(LLMBackend):  # noqa: F841
            name = "scripted"

            def complete(self, messages):
                return ""
