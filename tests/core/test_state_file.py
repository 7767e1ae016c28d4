from __future__ import annotations

import pytest

from hindsched.core.domain import Domain
from hindsched.core.errors import InputError, ProblemError
from hindsched.core.state import AgentStatus, Phase
from hindsched.core.state_file import parse_state
from searches.toy import Stall, prevention_problem


def test_a_state_with_a_failure_replays_its_contingency():
    data = {
        "time": 7,
        "done": [{"task": "X", "agent": "R1", "start": 0, "end": 5, "outcome": "failure"}],
        "running": [
            {"task": "Z", "agent": "R2", "start": 0},
            {"task": "X/recover", "agent": "H1", "start": 5},
        ],
    }
    state = parse_state(data, prevention_problem(), Stall())
    assert state.time == 7
    assert state.of("X").phase is Phase.DONE and state.of("X").outcome == "failure"
    assert state.agent_status("R1") is AgentStatus.UNAVAILABLE  # down until X/recover ends
    assert state.of("X/recover").phase is Phase.RUNNING
    assert state.ready == ()


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"time": 3, "running": [{"task": "nope", "agent": "R1", "start": 0}]}, "unknown task"),
        ({"time": 3, "running": [{"task": "X", "agent": "H1", "start": 0}]}, "H1 cannot do it"),
        (
            {
                "time": 3,
                "running": [
                    {"task": "X", "agent": "R1", "start": 0},
                    {"task": "Z", "agent": "R1", "start": 1},
                ],
            },
            "already runs X",
        ),
        (
            {"time": 3, "done": [{"task": "X", "agent": "R1", "start": 0, "end": 9}]},
            "start <= end <= time",
        ),
        ({"time": 3, "running": [{"task": "X", "agent": "R1", "start": 5}]}, "after time"),
        ({"time": -1}, "greater than or equal to 0"),
        ({"time": 1, "paused": []}, "unknown key"),
    ],
)
def test_inconsistent_states_name_the_entry(data, message):
    with pytest.raises((InputError, ProblemError), match=message):
        parse_state(data, prevention_problem(), Domain(), "cell-state.yaml")
