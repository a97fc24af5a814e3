"""Layer of Large Language Model (paper §2.1): one backend interface, several backends."""

from multibot.domain.language import LLMBackend, Message, backend_names, make_backend

__all__ = ["LLMBackend", "Message", "backend_names", "make_backend"]
