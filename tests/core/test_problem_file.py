from __future__ import annotations

import pytest

from hindsched.core.errors import InputError, ProblemError
from hindsched.core.problem_file import read_problem, write_problem

GOOD = """\
name: example
agents:
  - {id: R1, kind: robot}
  - {id: H1, kind: human}
tasks:
  - {id: A1.S1.T1, durations: {R1: 12, H1: 18}, failure: {R1: 0.15}}
  - {id: A1.S1.T2, durations: {R1: 10}}
htn: {seq: [A1.S1.T1, A1.S1.T2]}
"""


def test_the_documented_example_reads(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(GOOD)
    p = read_problem(path)
    assert p.name == "example"
    assert p.task("A1.S1.T1").failure_prob("R1") == 0.15
    assert p.predecessors["A1.S1.T2"] == ("A1.S1.T1",)


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_write_then_read_is_the_same_problem(tmp_path, tiny, suffix):
    path = tmp_path / f"tiny{suffix}"
    write_problem(tiny, path)
    assert read_problem(path) == tiny


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("{seq: [A1.S1.T1, A1.S1.T2]}", "{seq: [A1.S1.T1, A1.S1.T9]}"),
            "htn: unknown task A1.S1.T9",
        ),
        (("{seq: [A1.S1.T1, A1.S1.T2]}", "{seq: [A1.S1.T1, A1.S1.T1]}"), "appears twice"),
        (("{R1: 10}", "{}"), "no capable agent"),
        (("{R1: 10}", "{R1: 0}"), "must be positive"),
        (("{R1: 10}", "{R1: 2.5}"), "valid integer"),
        (("{R1: 0.15}", "{R1: 1.5}"), r"in \[0, 1\]"),
        (("{R1: 10}", "{R9: 10}"), "unknown agent R9"),
        (("kind: robot}", "kind: robot, speed: 3}"), "unknown key"),
    ],
)
def test_bad_problems_name_the_file_and_what(tmp_path, change, message):
    path = tmp_path / "bad.yaml"
    path.write_text(GOOD.replace(*change, 1))
    with pytest.raises(ProblemError, match=message) as info:
        read_problem(path)
    assert str(info.value).startswith(str(path))


def test_malformed_json(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"agents": [')
    with pytest.raises(InputError, match=r"bad\.json:1: malformed JSON"):
        read_problem(path)
