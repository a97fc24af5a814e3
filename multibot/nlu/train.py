"""``multibot train nlu``: reproduce the clause classifier (seeded, minutes on 2 cores).

Generated clauses (``compose.training_clauses``, seed 0) go through the parser's own
preparation (normalise, slots, segment; clauses that split into several pieces are skipped),
are embedded with MiniLM (numpy), and a softmax regression is fitted (``intent.fit``). The
dev and held-out sets are never used here.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from multibot.domain.competency import CompetencyLibrary, default_library
from multibot.nlu.compose import training_clauses
from multibot.nlu.intent import BOW_DIM, DEFAULT_PATH, LABELS, ClauseClassifier, bag_of_words, fit
from multibot.nlu.parser import SemanticParser


def training_texts(library: CompetencyLibrary, seed: int, per_label: int) -> tuple[list[str],
                                                                                   list[str]]:
    """(piece texts, labels), deduplicated, as the parser prepares them."""
    parser = SemanticParser(library, classifier=None)
    seen: dict[str, str] = {}
    for text, label in training_clauses(library, seed, per_label):
        pieces = parser.pieces(text)
        if len(pieces) == 1:
            seen.setdefault(pieces[0].text, label)
        elif label == "NONE":  # "hey drone, please": every piece is without an action
            for p in pieces:
                seen.setdefault(p.text, "NONE")
    texts = sorted(seen)
    return texts, [seen[t] for t in texts]


def _encode(clf: ClauseClassifier, texts: list[str], cache: str | Path | None) -> np.ndarray:
    """Embeddings of ``texts``; with ``cache`` (an .npz), texts seen before are not re-encoded."""
    known: dict[str, np.ndarray] = {}
    if cache and Path(cache).exists():
        with np.load(cache, allow_pickle=False) as data:
            known = dict(zip((str(t) for t in data["texts"]), data["emb"], strict=True))
    todo = [t for t in texts if t not in known]
    if todo:
        known.update(zip(todo, clf.encoder.encode(todo), strict=True))
    if cache:
        keys = sorted(known)
        np.savez(cache, texts=np.array(keys), emb=np.stack([known[k] for k in keys]))
    return np.stack([known[t] for t in texts])


def train(out: str | Path = DEFAULT_PATH, *, seed: int = 0, per_label: int = 600,
          l2: float = 1e-4, bow_dim: int = BOW_DIM,
          library: CompetencyLibrary | None = None, cache: str | Path | None = None) -> dict:
    """Train and save the classifier; returns a summary (sizes, seconds, training accuracy)."""
    library = library or default_library()
    t0 = time.perf_counter()
    texts, labels = training_texts(library, seed, per_label)
    clf = ClauseClassifier(np.zeros((384, len(LABELS))), np.zeros(len(LABELS)), LABELS)
    features = _encode(clf, texts, cache)
    if bow_dim:
        features = np.concatenate([features, bag_of_words(texts, bow_dim)], axis=1)
    t1 = time.perf_counter()
    targets = np.array([LABELS.index(lab) for lab in labels])
    w, b = fit(features, targets, len(LABELS), l2=l2)
    clf = ClauseClassifier(w, b, LABELS, clf.encoder)
    pred = clf.probabilities_of(features).argmax(axis=1)
    counts = {lab: int((targets == i).sum()) for i, lab in enumerate(LABELS)}
    clf.meta = {"seed": seed, "per_label": per_label, "l2": l2, "bow_dim": bow_dim,
                "examples": len(texts),
                "counts": counts, "train_accuracy": float((pred == targets).mean()),
                "encode_s": round(t1 - t0, 1), "fit_s": round(time.perf_counter() - t1, 1)}
    clf.save(out)
    summary = dict(clf.meta)
    summary["path"] = str(out)
    summary["bytes"] = Path(out).stat().st_size
    summary["seconds"] = round(time.perf_counter() - t0, 1)
    return summary
