"""The layer rules of pyproject.toml's ``[tool.importlinter]``, checked by import-linter."""

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).parent / "lint-imports"


def _lint(root: Path) -> subprocess.CompletedProcess[str]:
    command = [str(LINT_IMPORTS), "--no-cache", "--config", str(ROOT / "pyproject.toml")]
    return subprocess.run(command, cwd=root, env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=120)


def test_the_package_keeps_its_layer_contracts():
    done = _lint(ROOT)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "broken" not in done.stdout.replace("0 broken", "")


def _copy_sources(tmp_path: Path) -> Path:
    shutil.copytree(ROOT / "multibot", tmp_path / "multibot",
                    ignore=shutil.ignore_patterns("data", "static", "__pycache__"))
    return tmp_path


def test_a_file_cycle_breaks_the_contracts(tmp_path):
    root = _copy_sources(tmp_path)
    world = root / "multibot" / "sim" / "world.py"
    world.write_text(world.read_text() + "\nfrom multibot.sim import worldgen  # noqa\n")
    done = _lint(root)
    assert done.returncode != 0
    assert "No cycles" in done.stdout and "BROKEN" in done.stdout


def test_the_robot_layer_may_not_import_the_simulator(tmp_path):
    root = _copy_sources(tmp_path)
    layer = root / "multibot" / "robots" / "layer.py"
    layer.write_text(layer.read_text() + "\nfrom multibot.sim import simulator  # noqa\n")
    done = _lint(root)
    assert done.returncode != 0
    assert "The robot layer imports nothing" in done.stdout
