"""Placeholder: filled in by the perception area."""

from __future__ import annotations

import argparse


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    return None
