"""Guided lessons: versioned JSON files of short steps that tick themselves off.

A lesson is a list of steps; each step says one or two sentences, sets what it needs
(a scenario, an assistance preset, a reset, the camera), states a task and names the
condition, from a small fixed vocabulary (:mod:`app.lessons.conditions`), that shows the
task done. The format is documented in ``docs/lessons.md``::

    {"format": "guidesim-lesson", "version": 1, "name": "fam", "title": "...",
     "steps": [{"text": "...", "task": "Push the tool back to the start.",
                "setup": {"scenario": "helix-fam", "preset": "FAM", "reset": true},
                "done": {"all": [{"quantity": "s", "below": 0.002}]}}]}

Built-in lessons are this package's ``*.json``; teachers' own are read from
``<data dir>/../lessons/*.json`` (next to the path library and the sessions). Every problem
in a file is one line naming the field (:class:`LessonError`).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path as FsPath
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from app.jsonfile import Finite, check_version, validate_document
from app.lessons.conditions import Condition
from app.scenario import BUILTIN_SCENARIOS
from app.text import UserError

FORMAT = "guidesim-lesson"
VERSIONS = (1,)
MAX_BYTES = 200_000
BUILTIN_LESSONS = ("fm", "fam", "cvf", "compare")
PRESET_NAMES = ("FM", "FAM", "CVF")  # app/web/gui.py PRESETS


class LessonError(UserError):
    """A lesson file is invalid; the message is one line naming the problem."""


class SetupModel(BaseModel):
    """What a step sets before its task starts (all optional, applied in this order)."""

    model_config = ConfigDict(extra="forbid")
    scenario: str | None = None  # a built-in scenario: its path and parameters, s = 0
    preset: Literal["FM", "FAM", "CVF"] | None = None  # the assistance level
    reset: bool = False  # the robot back at rest at the path start
    camera: Literal["frame", "follow", "keep"] = "keep"

    @model_validator(mode="after")
    def _known_scenario(self) -> SetupModel:
        if self.scenario is not None and self.scenario not in BUILTIN_SCENARIOS:
            raise ValueError(
                f"unknown scenario {self.scenario!r} (built-in: {', '.join(BUILTIN_SCENARIOS)})"
            )
        return self


class DoneModel(BaseModel):
    """The step is done when every ``all`` condition holds at once, continuously for
    ``for_s`` seconds of simulation, with none of ``never`` holding meanwhile (a ``never``
    condition restarts the watch, and the reference s of ``s_gain``)."""

    model_config = ConfigDict(extra="forbid")
    all: list[Condition] = Field(min_length=1, max_length=8)
    for_s: Finite = Field(default=0.0, ge=0, le=60)
    never: list[Condition] = Field(default_factory=list, max_length=8)


class StepModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    title: str = Field(min_length=1, max_length=80)
    text: str = Field(min_length=1, max_length=500)  # one or two sentences
    task: str = Field(min_length=1, max_length=200)  # what to do, in the imperative
    setup: SetupModel = Field(default_factory=SetupModel)
    done: DoneModel


class LessonModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    format: Literal["guidesim-lesson"]
    version: int
    name: str = Field(min_length=1, max_length=60, pattern=r"^[a-z0-9][a-z0-9._-]*$")
    title: str = Field(min_length=1, max_length=100)
    summary: str = Field(default="", max_length=1000)
    steps: list[StepModel] = Field(min_length=1, max_length=30)

    @field_validator("version")
    @classmethod
    def _version(cls, v: int) -> int:
        return check_version(v, VERSIONS)


Lesson = LessonModel
__all__ = [
    "BUILTIN_LESSONS",
    "Condition",
    "Lesson",
    "LessonError",
    "lessons_dir_for",
    "load_lesson_file",
    "load_lessons",
    "parse_lesson",
]


def parse_lesson(text: str | bytes, source: str = "<text>") -> Lesson:
    """A validated lesson, or :class:`LessonError` with one line starting with ``source``."""
    lesson: Lesson = validate_document(
        text,
        source,
        max_bytes=MAX_BYTES,
        error=LessonError,
        fmt=FORMAT,
        model=LessonModel,
        prefix=f"{source}: ",
    )
    return lesson


def builtin_lesson(name: str) -> Lesson:
    text = resources.files("app.lessons").joinpath(f"{name}.json").read_text("utf-8")
    return parse_lesson(text, f"builtin:{name}")


def load_lesson_file(file: FsPath) -> Lesson:
    try:
        raw = FsPath(file).read_bytes()
    except OSError as exc:
        raise LessonError(f"{file}: cannot read ({exc.strerror})") from None
    return parse_lesson(raw, str(file))


def lessons_dir_for(data_dir: FsPath) -> FsPath:
    """Teachers' lessons live next to the paths: ``<data dir>/../lessons``."""
    return FsPath(data_dir).parent / "lessons"


def load_lessons(folder: FsPath | None) -> tuple[dict[str, Lesson], list[str]]:
    """The built-in lessons and the valid ``*.json`` in ``folder``, by title (a teacher's
    lesson with a built-in's title gets its file name added), and one line per bad file."""
    lessons: dict[str, Lesson] = {}
    for name in BUILTIN_LESSONS:
        lesson = builtin_lesson(name)
        lessons[lesson.title] = lesson
    errors: list[str] = []
    if folder is not None and FsPath(folder).is_dir():
        for file in sorted(FsPath(folder).glob("*.json"))[:200]:
            try:
                lesson = load_lesson_file(file)
            except LessonError as exc:
                errors.append(str(exc))
                continue
            title = lesson.title if lesson.title not in lessons else f"{lesson.title} ({file.name})"
            lessons[title] = lesson
    return lessons, errors
