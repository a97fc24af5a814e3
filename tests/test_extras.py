"""The core installs without the extras: the robot layer, the simulator and `multibot run
--plan-json` import none of the interface or language-backend packages."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXTRAS = ("fastapi", "uvicorn", "websockets", "prompt_toolkit", "openai", "httpx", "tokenizers",
          "safetensors", "llama_cpp")
BLOCK = f"""
import importlib.abc, sys
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {EXTRAS!r}:
            raise ImportError(f"{{name}} is an extra")
sys.meta_path.insert(0, Block())
from multibot.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _run(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", BLOCK, *argv], cwd=ROOT, capture_output=True,
                          text=True, timeout=120, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin"})


def test_run_with_task_codes_needs_no_extra():
    plan = {"tasks": [{"robot": "ugv", "task": "goPosition", "params": {"x": -6, "y": -5}}]}
    done = _run("run", "--plan-json", json.dumps(plan), "--seed", "1", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["success"]


def test_the_world_of_a_seed_needs_no_extra():
    done = _run("sim", "--seed", "2", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["arena"]["size"] > 0
