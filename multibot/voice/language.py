"""The recogniser's language model, generated from the competency library.

As the GBNF grammar of ``multibot/llm/constraints.py`` is made from the library, so is this:
the command generator of ``multibot/nlu/datagen.py`` (robot aliases from the library, its six
tasks, digits, coordinates inside the arena, altitudes under the ceiling, sequences, and the
capabilities the robots lack, so that a refusal is heard as what was said) writes a few thousand
commands, each is turned into the words a person would say (``(3, -4.5)`` -> ``three minus four
point five``), the override words (stop / hold / land) are added, and a Kneser-Ney trigram in
ARPA form is estimated from them with ``kaldingram`` (the Next-gen Kaldi team's SRILM-compatible
trainer). The pronunciation dictionary holds only the words of that corpus, taken from the
CMU dictionary that pocketsphinx ships, plus the letter names of ``uav`` and ``ugv``.

The files are written once per library into a cache folder (``$MULTIBOT_CACHE`` or
``~/.cache/multibot``) under a hash of what they were made from.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import os
import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from multibot.domain.competency import CompetencyLibrary
from multibot.voice.overrides import override_phrases

CORPUS_SEED = 7
CORPUS_SIZE = 20000  # generated commands (dev WER clean/10 dB: 6000 18.4/32.0 %, 20000 16.6/32.6)
NGRAM_ORDER = 3
OVERRIDE_WEIGHT = 40  # stop / hold / land said alone: heard first ("hold" was heard "cold")
VERSION = "5"  # bump when the corpus recipe changes
EXTRA_PRONUNCIATIONS = {  # words the CMU dictionary lacks, as ARPAbet
    "uav": "Y UW EY V IY",
    "ugv": "Y UW JH IY V IY",
    "quadcopter": "K W AA D K AA P T ER",
    "quadrotor": "K W AA D R OW T ER",
    "multicopter": "M AH L T IY K AA P T ER",
}
BRITISH_VARIANTS = True
VOWELS = frozenset({"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY",
                    "UH", "UW"})
ONES = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
        "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
        "eighteen", "nineteen"]
TENS = ["", "", "twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"]
_NUMBER = re.compile(r"[-−]?\d+(?:\.\d+)?")
_TOKEN = re.compile(r"[a-z]+(?:'[a-z]+)?|[-−]?\d+(?:\.\d+)?")


def integer_words(n: int) -> list[str]:
    """``42`` -> ``forty two``; up to 999, digit by digit above."""
    if n < 20:
        return [ONES[n]]
    if n < 100:
        return [TENS[n // 10]] + ([ONES[n % 10]] if n % 10 else [])
    if n < 1000:
        rest = integer_words(n % 100) if n % 100 else []
        return [ONES[n // 100], "hundred"] + rest
    return [ONES[int(d)] for d in str(n)]


def number_words(text: str) -> list[str]:
    """A numeral as spoken: ``-3.25`` -> ``minus three point two five``."""
    text = text.replace("−", "-")
    sign = ["minus"] if text.startswith("-") else []
    whole, _, frac = text.lstrip("-").partition(".")
    words = sign + integer_words(int(whole))
    if frac:
        words += ["point"] + [ONES[int(d)] for d in frac]
    return words


def spoken_words(text: str) -> list[str]:
    """The words a person says for a typed command: lower case, numerals as words, no marks."""
    text = text.lower().replace("’", "'")
    text = re.sub(r"(?<=[a-z])-(?=[a-z])", " ", text)  # take-off -> take off
    text = re.sub(r"(?<=\d)(?=[a-z])", " ", text)  # 5m -> 5 m
    words: list[str] = []
    for tok in _TOKEN.findall(text):
        if _NUMBER.fullmatch(tok):
            words += number_words(tok)
        else:
            words.append(tok[:-2] if tok.endswith("'s") else tok)
    return ["meters" if w == "m" and i and words[i - 1] in ONES + TENS else w
            for i, w in enumerate(words)]


def generated_commands(library: CompetencyLibrary, n: int = CORPUS_SIZE,
                       seed: int = CORPUS_SEED) -> list[str]:
    """``n`` commands from the NLU data generator: bare clauses of the six tasks (4 in 10),
    whole single commands as an operator says them (2 in 10: wrapped in "please", "drone,
    ...", and land / return / hold among them), sequences (3 in 10) and refusals (1 in 10).
    Dev: the wrapped singles raised plan accuracy 71.9 -> 75.6 % clean (``docs/voice.md``)."""
    from multibot.nlu.compose import EXTRA, SIX, Composer

    comp = Composer(library, seed)
    every = [*SIX, *EXTRA]
    out: list[str] = []
    for i in range(n):
        r = i % 10
        if r < 4:
            out.append(comp.g.clause(SIX[i % len(SIX)]).text)
        elif r < 6:
            out.append(comp.single(every[(i // 10 * 2 + r - 4) % len(every)])["command"])
        elif r < 9:
            out.append(comp.sequence(2 if r < 8 else 3)["command"])
        else:
            out.append(comp.refusal()["command"])
    out += [ex.command for ex in library.examples()]
    return out


@cache
def cmu_pronunciations() -> dict[str, tuple[str, ...]]:
    """The CMU pronouncing dictionary that pocketsphinx ships: word -> its pronunciations."""
    from pocketsphinx import get_model_path

    out: dict[str, list[str]] = {}
    path = Path(get_model_path()) / "en-us" / "cmudict-en-us.dict"
    for line in path.read_text(encoding="utf-8").splitlines():
        word, _, phones = line.partition(" ")
        if word:
            out.setdefault(word.split("(")[0], []).append(phones.strip())
    return {w: tuple(p) for w, p in out.items()}


@cache
def cmu_dictionary() -> dict[str, str]:
    """word -> its first pronunciation in the CMU dictionary."""
    return {w: p[0] for w, p in cmu_pronunciations().items()}


def british_variant(phones: str) -> str:
    """A non-rhotic, trap-bath reading of a US-English pronunciation (ARPAbet, no stress):
    an ``R`` not before a vowel is not said (``car K AA R`` -> ``K AA``; after ``EH IH UH`` a
    schwa is left: ``where W EH R`` -> ``W EH AH``), ``ER`` not before a vowel becomes ``AH``
    (``meters ... T ER Z`` -> ``... T AH Z``), and ``AE`` before ``F S TH`` becomes ``AA``
    (``after``). The en-US acoustic model then hears British speakers' words as words."""
    p = phones.split()
    out: list[str] = []
    for i, ph in enumerate(p):
        before_vowel = i + 1 < len(p) and p[i + 1] in VOWELS
        if ph == "R" and out and out[-1] in VOWELS and not before_vowel:
            if out[-1] in ("EH", "IH", "UH"):
                out.append("AH")
        elif ph == "ER" and not before_vowel:
            out.append("AH")
        elif ph == "AE" and i + 1 < len(p) and p[i + 1] in ("F", "S", "TH"):
            out.append("AA")
        else:
            out.append(ph)
    return " ".join(out)


def pronunciations(word: str) -> list[str]:
    """Every pronunciation the recogniser accepts for ``word``: the CMU dictionary's (or the
    extra ones), then their British variants, without repeats."""
    base = [EXTRA_PRONUNCIATIONS[word]] if word in EXTRA_PRONUNCIATIONS \
        else list(cmu_pronunciations()[word])
    if BRITISH_VARIANTS:
        base += [british_variant(p) for p in base]
    return list(dict.fromkeys(base))


def corpus_sentences(library: CompetencyLibrary) -> list[str]:
    """The spoken corpus: each generated command as words, only those every word of which
    the dictionary can pronounce (a typo in a generated command drops the command)."""
    known = cmu_dictionary().keys() | EXTRA_PRONUNCIATIONS.keys()
    sentences = []
    for command in generated_commands(library) + override_phrases() * OVERRIDE_WEIGHT:
        words = spoken_words(command)
        if words and all(w in known for w in words):
            sentences.append(" ".join(words))
    return sentences


def arpa_text(sentences: list[str], order: int = NGRAM_ORDER) -> str:
    """A Kneser-Ney back-off n-gram of ``sentences`` in ARPA format (kaldingram)."""
    from kaldingram.train import NgramCounts

    counts = NgramCounts(order)
    out = io.StringIO()
    with contextlib.redirect_stderr(io.StringIO()):  # its progress bars
        for line in sentences:
            counts.add_raw_counts_from_line(line)
        counts.cal_discounting_constants()
        counts.cal_f()
        counts.cal_bow()
        counts.print_as_arpa(fout=out)
    return out.getvalue()


def dictionary_text(sentences: list[str]) -> str:
    """Pronunciations of every word of ``sentences``, one ``word PHONES`` a line, variants
    as ``word(2) PHONES``."""
    lines = []
    for w in sorted({w for s in sentences for w in s.split()}):
        for i, phones in enumerate(pronunciations(w)):
            lines.append(f"{w}{f'({i + 1})' if i else ''} {phones}\n")
    return "".join(lines)


@dataclass(frozen=True)
class LanguageFiles:
    """The generated model: an ARPA language model and its pronunciation dictionary."""

    lm: Path
    dictionary: Path
    words: int


def cache_dir() -> Path:
    return Path(os.environ.get("MULTIBOT_CACHE") or Path.home() / ".cache" / "multibot")


def library_language(library: CompetencyLibrary) -> LanguageFiles:
    """The library's language model and dictionary, generated on first use and cached."""
    key = hashlib.sha256((VERSION + library.model_dump_json()).encode()).hexdigest()[:16]
    folder = cache_dir() / "voice" / key
    lm, dic = folder / "commands.arpa", folder / "commands.dict"
    if not (lm.is_file() and dic.is_file()):
        sentences = corpus_sentences(library)
        folder.mkdir(parents=True, exist_ok=True)
        for path, text in ((dic, dictionary_text(sentences)), (lm, arpa_text(sentences))):
            tmp = path.with_suffix(f".tmp{os.getpid()}")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(path)  # atomic: a second process never reads half a file
    words = sum(1 for _ in dic.open(encoding="utf-8"))
    return LanguageFiles(lm, dic, words)
