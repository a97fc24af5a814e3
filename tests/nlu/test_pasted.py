"""Task codes pasted as the command (JSON, as the contract writes them)."""

from __future__ import annotations

import pytest

from multibot.domain.errors import RefusalError
from multibot.domain.tasks import Task
from multibot.nlu.pasted import pasted_tasks


def test_one_task_a_list_and_a_whole_reply() -> None:
    assert pasted_tasks('{"robot": "uav", "task": "takeoff", "params": {"altitude": 3}}') == [
        Task("uav", "takeoff", {"altitude": 3})]
    two = '[{"robot": "uav", "task": "land"}, {"robot": "ugv", "task": "goToUavLoc"}]'
    assert [t.task for t in pasted_tasks(two) or []] == ["land", "goToUavLoc"]
    reply = '{"tasks": [{"robot": "ugv", "task": "goToNum", "params": {"number": 3}}]}'
    assert pasted_tasks(reply) == [Task("ugv", "goToNum", {"number": 3})]


def test_words_and_points_are_not_json() -> None:
    assert pasted_tasks("drone take off") is None
    assert pasted_tasks("[3, 4]") is None  # a point in brackets


@pytest.mark.parametrize("text", ['{"robot": "uav", "task": "takeoff"', '{"robot": 3}',
                                  '[{"robot": "uav", "task": "land", "speed": 9}]'])
def test_broken_task_codes_are_refused(text: str) -> None:
    with pytest.raises(RefusalError):
        pasted_tasks(text)


def test_after_is_kept_and_checked() -> None:
    two = ('[{"robot": "uav", "task": "takeoff"}, {"robot": "ugv", "task": "goToUavLoc", '
           '"after": []}]')
    assert [t.after for t in pasted_tasks(two) or []] == [None, ()]
    with pytest.raises(RefusalError):
        pasted_tasks('[{"robot": "uav", "task": "land", "after": "first"}]')
