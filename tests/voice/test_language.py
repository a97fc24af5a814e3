"""The recogniser's language model comes from the competency library, as the GBNF grammar."""

import pytest

from multibot.domain.competency import parse_library
from multibot.voice.language import (
    british_variant,
    corpus_sentences,
    dictionary_text,
    library_language,
    number_words,
    spoken_words,
)


@pytest.mark.parametrize("typed,said", [
    ("UAV fly to (3, -4.5)", "uav fly to three minus four point five"),
    ("the drone takes off to 10m", "the drone takes off to ten meters"),
    ("Car, go to x=−7, y=12.25!", "car go to x minus seven y twelve point two five"),
    ("take-off to 42 metres", "take off to forty two metres"),
    ("drone's position", "drone position"),
])
def test_spoken_words_are_what_a_person_says(typed, said):
    assert " ".join(spoken_words(typed)) == said


def test_number_words():
    assert number_words("-0.5") == ["minus", "zero", "point", "five"]
    assert number_words("105") == ["one", "hundred", "five"]


def test_the_corpus_names_the_library_robots_tasks_digits_and_overrides(library):
    sentences = corpus_sentences(library)
    words = {w for s in sentences for w in s.split()}
    for alias in ("uav", "ugv", "drone", "rover", "quadcopter"):
        assert alias in words
    assert {"one", "nine", "minus", "point", "take", "off", "search", "number"} <= words
    assert "stop" in sentences and "hold" in sentences and "land" in sentences
    assert len(sentences) > 3000


def test_a_new_alias_in_the_library_is_in_the_model(library, tmp_path, monkeypatch):
    monkeypatch.setenv("MULTIBOT_CACHE", str(tmp_path))
    data = library.to_dict()
    data["robots"]["ugv"]["aliases"] = [*data["robots"]["ugv"]["aliases"], "tractor"]
    files = library_language(parse_library(data))
    assert files.lm.parent.parent == tmp_path / "voice"
    assert "\ntractor " in "\n" + files.dictionary.read_text()
    arpa = files.lm.read_text()
    assert arpa.startswith("\n\\data\\") or arpa.lstrip().startswith("\\data\\")
    assert "\ttractor" in arpa
    assert library_language(parse_library(data)).lm == files.lm  # cached, same key


def test_dictionary_pronounces_uav_as_letters():
    text = dictionary_text(["the uav", "ugv"])
    assert "uav Y UW EY V IY\n" in text and "ugv Y UW JH IY V IY\n" in text


@pytest.mark.parametrize("us,british", [
    ("K AA R", "K AA"),  # car
    ("M IY T ER Z", "M IY T AH Z"),  # meters
    ("W EH R", "W EH AH"),  # where
    ("AE F T ER", "AA F T AH"),  # after
    ("Z IH R OW", "Z IH R OW"),  # zero: the R is before a vowel
    ("R OW V ER", "R OW V AH"),  # rover
    ("S ER CH", "S AH CH"),  # search
])
def test_british_variants_drop_the_r_and_lengthen_the_bath_vowel(us, british):
    assert british_variant(us) == british


def test_the_dictionary_holds_every_variant_once():
    text = dictionary_text(["car zero", "uav"])
    assert "car K AA R\ncar(2) K AA\n" in text
    assert "zero Z IH R OW\nzero(2) Z IY R OW\n" in text and "zero(3)" not in text
    assert text.count("uav") == 1  # nothing British to change


def test_the_corpus_holds_whole_commands_for_every_task(library):
    sentences = corpus_sentences(library)
    singles = [s for s in sentences if not any(j in s for j in (" then ", " and ", " after "))]
    assert any(s.startswith(("please ", "could you ", "can you ")) for s in singles)
    assert any("seconds" in s for s in singles)  # hold for N seconds, said alone
    assert any(s.split()[-1] in ("land", "lands") or s.startswith("land ") for s in singles)
    assert any("home" in s or "base" in s for s in singles)  # return
