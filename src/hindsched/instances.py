"""Reading an instance by its file type: ``.fjs`` benchmark files or problem files."""

from __future__ import annotations

from pathlib import Path

from hindsched.core.errors import InputError
from hindsched.core.model import Problem
from hindsched.core.problem_file import read_problem

__all__ = ["load_instance"]


def load_instance(path: str | Path) -> Problem:
    """A problem from a ``.fjs`` file or a problem file (``.yaml``, ``.yml``, ``.json``)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".fjs":
        from hindsched.domains.fjs import read_fjs

        return read_fjs(path)
    if suffix in (".yaml", ".yml", ".json"):
        return read_problem(path)
    raise InputError(f"{path}: unknown instance format (expected .fjs, .yaml, .yml or .json)")
