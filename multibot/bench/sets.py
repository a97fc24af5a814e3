"""The named command sets of ``multibot bench nlu`` (light: the command line reads it at start)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

# generated (dev) and written by hand (heldout*, zh); probe is measured on request only
SETS = ("dev", "heldout", "heldout2", "heldout3", "heldout4", "heldout5", "heldout6", "heldout7",
        "heldout8", "heldout9", "heldout10", "heldout11", "heldout12", "heldout13", "heldout14",
        "heldout15", "heldout16", "heldout17", "heldout18", "heldout19", "heldout20", "heldout21",
        "heldout22", "heldout23", "heldout24", "heldout25", "heldout26", "heldout27", "heldout28",
        "heldout29", "heldout30", "heldout31", "zh")
OPTIONAL_SETS = ("probe",)


def set_path(name: str) -> Path:
    return Path(str(resources.files("multibot") / "data" / "nlu" / f"{name}.jsonl"))
