"""Clause classifier: multinomial logistic regression over MiniLM sentence embeddings.

Method: a linear softmax classifier (maximum entropy model; Berger et al., Computational
Linguistics 1996) on frozen all-MiniLM-L6-v2 embeddings (Reimers & Gurevych 2019) of one
clause with its values replaced by canonical ones, next to hashed unigram and bigram indicators
(the hashing trick, Weinberger et al., ICML 2009) that keep verbs such as "pick up" apart.
Trained here with L-BFGS (scipy) on generated clauses
(``multibot.nlu.compose.training_clauses``); the artefact is a small ``.npz`` (weights, biases,
labels) read with ``allow_pickle=False``. No torch at any point.
"""

from __future__ import annotations

import json
import re
import zlib
from importlib import resources
from pathlib import Path

import numpy as np

from multibot.domain.errors import ConfigError
from multibot.nlu.encoder import SentenceEncoder, shared_encoder

BOW_DIM = 2048  # hashed unigram + bigram indicator features
BOW_SCALE = 0.25  # their weight next to the unit-length embedding
_WORD = re.compile(r"[a-z]+|\d+|[()]")
LABELS = ("TAKEOFF", "POINT", "SEARCH", "NUMGO", "UNDER", "REF", "NONE", "UNKNOWN", "LAND", "HOME",
          "HOLD")
DEFAULT_PATH = Path(str(resources.files("multibot") / "data" / "nlu" / "clause_classifier.npz"))


def bag_of_words(texts: list[str], dim: int = BOW_DIM) -> np.ndarray:
    """Hashed (CRC-32) unigram and bigram indicators of each text, scaled by ``BOW_SCALE``."""
    out = np.zeros((len(texts), dim), dtype=np.float32)
    for i, text in enumerate(texts):
        words = _WORD.findall(text.lower())
        grams = words + [f"{a} {b}" for a, b in zip(words, words[1:], strict=False)]
        for g in grams:
            out[i, zlib.crc32(g.encode()) % dim] = BOW_SCALE
    return out


def _softmax(z: np.ndarray) -> np.ndarray:
    z = z - z.max(axis=1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=1, keepdims=True)


class ClauseClassifier:
    """``predict(texts) -> [(label, probability)]``."""

    def __init__(self, weights: np.ndarray, bias: np.ndarray, labels: tuple[str, ...],
                 encoder: SentenceEncoder | None = None, meta: dict | None = None) -> None:
        self.weights = weights.astype(np.float32)
        self.bias = bias.astype(np.float32)
        self.labels = tuple(labels)
        self._encoder = encoder
        self.meta = meta or {}

    @property
    def encoder(self) -> SentenceEncoder:
        if self._encoder is None:
            self._encoder = shared_encoder()
        return self._encoder

    def features(self, texts: list[str]) -> np.ndarray:
        """MiniLM embedding (384) followed by the hashed bag of words, if the model has one."""
        emb = self.encoder.encode(texts)
        extra = self.weights.shape[0] - emb.shape[1]
        return np.concatenate([emb, bag_of_words(texts, extra)], axis=1) if extra else emb

    def probabilities(self, texts: list[str]) -> np.ndarray:
        return self.probabilities_of(self.features(texts))

    def probabilities_of(self, features: np.ndarray) -> np.ndarray:
        return _softmax(features @ self.weights + self.bias)

    def predict(self, texts: list[str]) -> list[tuple[str, float]]:
        if not texts:
            return []
        probs = self.probabilities(texts)
        best = probs.argmax(axis=1)
        return [(self.labels[int(k)], float(probs[i, k])) for i, k in enumerate(best)]

    def save(self, path: str | Path) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(path, weights=self.weights, bias=self.bias,
                            labels=np.array(self.labels), meta=np.array(json.dumps(self.meta)))

    @classmethod
    def load(cls, path: str | Path | None = None,
             encoder: SentenceEncoder | None = None) -> ClauseClassifier:
        path = Path(path) if path else DEFAULT_PATH
        try:
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"])) if "meta" in data else {}
                return cls(data["weights"], data["bias"], tuple(str(s) for s in data["labels"]),
                           encoder, meta)
        except (OSError, KeyError, ValueError) as exc:
            raise ConfigError(f"{path}: cannot load the clause classifier: {exc} "
                              "(run `multibot train nlu`)") from None


def fit(features: np.ndarray, targets: np.ndarray, n_labels: int, *, l2: float = 1e-3,
        max_iter: int = 500) -> tuple[np.ndarray, np.ndarray]:
    """Softmax regression: minimise mean cross-entropy + ``l2`` * |W|^2 with L-BFGS.

    Deterministic (zero start, no sampling). Returns (weights (d, k), bias (k,)).
    """
    from scipy.optimize import minimize  # training only: keeps scipy off the load path

    n, d = features.shape
    x = features.astype(np.float64)
    onehot = np.zeros((n, n_labels))
    onehot[np.arange(n), targets] = 1.0
    # class weights: each label counts the same in the loss, whatever its count
    counts = onehot.sum(axis=0)
    sample_w = (n / (n_labels * np.maximum(counts, 1)))[targets]

    def loss(theta: np.ndarray) -> tuple[float, np.ndarray]:
        w = theta[:d * n_labels].reshape(d, n_labels)
        b = theta[d * n_labels:]
        p = _softmax(x @ w + b)
        ll = -(sample_w * np.log(np.clip(p[np.arange(n), targets], 1e-12, None))).sum() / n
        g = (p - onehot) * sample_w[:, None] / n
        gw = x.T @ g + 2 * l2 * w
        gb = g.sum(axis=0)
        return ll + l2 * float((w * w).sum()), np.concatenate([gw.ravel(), gb])

    theta0 = np.zeros(d * n_labels + n_labels)
    res = minimize(loss, theta0, jac=True, method="L-BFGS-B",
                   options={"maxiter": max_iter})
    w = res.x[:d * n_labels].reshape(d, n_labels)
    return w.astype(np.float32), res.x[d * n_labels:].astype(np.float32)
