"""The numpy all-MiniLM-L6-v2 encoder: shape, unit length, determinism, semantic order."""

from __future__ import annotations

import numpy as np
import pytest

from multibot.nlu.encoder import SentenceEncoder, shared_encoder


@pytest.fixture(scope="module")
def encoder() -> SentenceEncoder:
    return shared_encoder()


def test_shape_and_unit_length(encoder: SentenceEncoder) -> None:
    v = encoder.encode(["UAV take off", "the car moves to (-2, 3)", "drone"])
    assert v.shape == (3, 384)
    assert v.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-5)


def test_empty_input(encoder: SentenceEncoder) -> None:
    assert encoder.encode([]).shape == (0, 384)


def test_deterministic_and_batch_independent(encoder: SentenceEncoder) -> None:
    texts = ["the drone looks for the number 6", "rover, drive below the quadcopter please"]
    a = encoder.encode(texts)
    b = encoder.encode(texts)
    np.testing.assert_array_equal(a, b)
    # padding a short sentence next to a long one must not change its embedding
    alone = encoder.encode([texts[0]])
    np.testing.assert_allclose(alone[0], a[0], atol=1e-5)


def test_paraphrases_closer_than_unrelated(encoder: SentenceEncoder) -> None:
    v = encoder.encode([
        "A man is eating food.",
        "A man is eating a piece of bread.",
        "The drone flies to the point (3, 4).",
    ])
    sim = v @ v.T
    assert sim[0, 1] > 0.6  # sentence-transformers reports 0.755 for this pair
    assert sim[0, 1] > sim[0, 2] + 0.4


def test_known_reference_similarity(encoder: SentenceEncoder) -> None:
    """The published cosine of this pair with the reference (torch) model is 0.7553."""
    v = encoder.encode(["A man is eating food.", "A man is eating a piece of bread."])
    assert float(v[0] @ v[1]) == pytest.approx(0.7553, abs=2e-3)


def test_missing_model_dir_is_a_config_error(tmp_path) -> None:
    from multibot.domain.errors import ConfigError

    with pytest.raises(ConfigError):
        SentenceEncoder(tmp_path)


def test_missing_nlu_extra_is_a_one_line_hint(monkeypatch) -> None:
    import sys

    from multibot.domain.errors import ConfigError

    monkeypatch.setitem(sys.modules, "tokenizers", None)  # import tokenizers -> ImportError
    with pytest.raises(ConfigError, match=r"\[nlu\] extra"):
        SentenceEncoder()
