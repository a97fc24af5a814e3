"""Offline voice commands: a recording in, a transcript out, then the usual planner.

``audio`` reads WAV files, ``language`` generates the recogniser's language model from the
competency library, ``recognizer`` wraps pocketsphinx, ``sources`` records from a microphone or
reads a WAV in its place, ``overrides`` hears spoken stop / hold / land.
"""
