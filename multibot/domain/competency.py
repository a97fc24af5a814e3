"""The robotics competency library: typed models of ``data/competency.yaml``.

Loaded through the one YAML path (multibot/domain/yamlfile.py): unknown keys are rejected with
a "did you mean" hint and every error names the field path, e.g.
``robots.uav.tasks.takeoff.params``.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from multibot.domain.fleet import robot_type as type_of
from multibot.domain.yamlfile import load_yaml, validate

if TYPE_CHECKING:
    from multibot.domain.site import Site

DEFAULT_PATH = Path(str(resources.files("multibot") / "data" / "competency.yaml"))


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ParamSpec(_Strict):
    type: Literal["int", "float"]
    unit: str | None = None
    min: float | None = None
    max: float | None = None
    bounds: Literal["arena"] | None = None  # the arena's extent, less its margin
    required: bool = True
    description: str = ""

    @model_validator(mode="after")
    def _range_is_ordered(self) -> ParamSpec:
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min {self.min} is above max {self.max}")
        return self


class ExampleTask(_Strict):
    robot: str
    task: str
    params: dict[str, float | int] = Field(default_factory=dict)


class Example(_Strict):
    command: str
    tasks: list[ExampleTask]


class TaskSpec(_Strict):
    description: str
    params: dict[str, ParamSpec] = Field(default_factory=dict)
    examples: list[Example] = Field(default_factory=list)


class RobotLimits(_Strict):
    altitude_min: float | None = None  # [m]
    altitude_max: float | None = None  # [m]
    speed_max: float  # [m/s]
    yaw_rate_max: float | None = None  # [rad/s]


class RobotSpec(_Strict):
    kind: Literal["aerial", "ground"]
    description: str
    aliases: list[str] = Field(default_factory=list)
    limits: RobotLimits
    tasks: dict[str, TaskSpec]


class ArenaSpec(_Strict):
    """The arena that coordinates are checked and described against. The library's own is the
    default site's; a real one comes from the site (``CompetencyLibrary.for_site``)."""

    size: float = Field(gt=0)  # [m] side of the square, origin at the centre
    margin: float = Field(default=0.0, ge=0)  # [m]

    @property
    def half_extent(self) -> float:
        """Largest |x| or |y| a goal point may have [m]."""
        return self.size / 2 - self.margin

    def contains(self, x: float, y: float) -> bool:
        h = self.half_extent
        return -h <= x <= h and -h <= y <= h


class SystemText(_Strict):
    name: str
    description: str
    concluding: str


class CompetencyLibrary(_Strict):
    version: int
    system: SystemText
    arena: ArenaSpec
    robots: dict[str, RobotSpec]
    # the named robots of the site (``uav1``, ``uav2``, ...); empty: one of each type, named
    # as the type. Set by the site (``for_fleet``), not the library file.
    fleet: tuple[str, ...] = ()

    @model_validator(mode="after")
    def _examples_use_known_tasks(self) -> CompetencyLibrary:
        for rname, robot in self.robots.items():
            for tname, task in robot.tasks.items():
                for ex in task.examples:
                    for code in ex.tasks:
                        where = f"robots.{rname}.tasks.{tname}.examples"
                        if code.robot not in self.robots:
                            raise ValueError(f"{where}: unknown robot {code.robot!r}")
                        if code.task not in self.robots[code.robot].tasks:
                            raise ValueError(f"{where}: unknown task {code.task!r}")
        return self

    def for_site(self, site: Site) -> CompetencyLibrary:
        """This library with the arena of ``site``: the site, not the library, decides where
        coordinates may lie (the robots' capabilities stay the library's)."""
        arena = ArenaSpec(size=site.size, margin=site.margin)
        return self if arena == self.arena else self.model_copy(update={"arena": arena})

    def for_fleet(self, names: Iterable[str]) -> CompetencyLibrary:
        """This library for a site whose robots are ``names`` (``uav1``, ``uav2``, ``ugv``):
        task codes may then name them; one robot per type named as the type is the default."""
        fleet = tuple(names)
        if all(n in self.robots for n in fleet) and len(fleet) == len(set(fleet)) and \
                set(fleet) == set(self.robots):
            fleet = ()
        return self if fleet == self.fleet else self.model_copy(update={"fleet": fleet})

    def instances(self, robot_type: str) -> list[str]:
        """The robots of type ``robot_type`` at the site (``[robot_type]`` by default)."""
        if not self.fleet:
            return [robot_type] if robot_type in self.robots else []
        return [n for n in self.fleet if type_of(n) == robot_type]

    def task_spec(self, robot: str, task: str) -> TaskSpec | None:
        spec = self.robots.get(robot)
        return spec.tasks.get(task) if spec else None

    def examples(self) -> list[Example]:
        """Every example of the library, in file order."""
        return [ex for r in self.robots.values() for t in r.tasks.values() for ex in t.examples]

    def to_dict(self) -> dict[str, Any]:
        return self.model_dump(mode="json", exclude_none=True,
                               exclude={"fleet"} if not self.fleet else None)


def parse_library(data: Any, source: str = "<data>") -> CompetencyLibrary:
    return validate(CompetencyLibrary, data, source, "competency library")


def load_library(path: str | Path | None = None) -> CompetencyLibrary:
    """Load and validate a competency library file (the packaged one by default)."""
    return load_yaml(CompetencyLibrary, Path(path) if path else DEFAULT_PATH, "competency library")


@cache
def default_library() -> CompetencyLibrary:
    return load_library()
