import pytest

from multibot.core.parse import MAX_TASKS, ModelRefusal, parse_reply, top_level_starts
from multibot.domain.errors import ParseError, RefusalError
from multibot.domain.tasks import Task

TAKEOFF = '{"robot": "uav", "task": "takeoff", "params": {}}'
SEARCH = '{"robot": "uav", "task": "searchNum", "params": {"number": 3}}'


def test_the_reply_format():
    assert parse_reply(f'{{"tasks": [{TAKEOFF}, {SEARCH}]}}') == [
        Task("uav", "takeoff", {}), Task("uav", "searchNum", {"number": 3})]


@pytest.mark.parametrize("reply", [
    f"[{SEARCH}]",  # a bare list
    SEARCH,  # a single task
    f'The plan is:\n```json\n{{"tasks": [{SEARCH}]}}\n```',
    "{'tasks': [{'robot': 'uav', 'task': 'searchNum', 'params': {'number': 3}}]}",  # Python
    '{"tasks": [{"robot": "uav", "task": "searchNum", "params": {"number": 3},},],}',  # commas
    '{"tasks": [{"robot": "uav", "task": "searchNum", "parameters": {"number": 3}}]}',
    f'Note [1]: see below. {{"tasks": [{SEARCH}]}}',  # a bracket in the prose first
])
def test_formats_models_write(reply):
    assert parse_reply(reply) == [Task("uav", "searchNum", {"number": 3})]


def test_a_refusal_reply_is_a_model_refusal_with_its_reason():
    with pytest.raises(ModelRefusal, match="no such robot"):
        parse_reply('{"tasks": [], "error": "no such robot"}')
    with pytest.raises(ModelRefusal, match="no task"):
        parse_reply('{"tasks": []}')
    assert issubclass(ModelRefusal, RefusalError) and not issubclass(ModelRefusal, ParseError)


def test_a_truncated_reply_is_not_read_as_its_first_task():
    truncated = f'{{"tasks": [{SEARCH}, {{"robot": "ugv", "task": "goTo'
    with pytest.raises(ParseError):
        parse_reply(truncated)
    assert top_level_starts(truncated) == [0]


@pytest.mark.parametrize(("reply", "match"), [
    ("I cannot help with that.", "no task list"),
    ("", "no task list"),
    ('{"tasks": "takeoff"}', "must be a list"),
    (f'{{"tasks": [{SEARCH}], "error": "why"}}', "both tasks"),
    ('{"tasks": [42]}', "not an object"),
    ('{"tasks": [{"task": "takeoff"}]}', "no robot"),
    ('{"tasks": [{"robot": "uav"}]}', "no task name"),
    ('{"tasks": [{"robot": "uav", "task": "takeoff", "params": [1]}]}', "params must be"),
    ('{"tasks": [{"robot": "uav", "task": "takeoff", "speed": 3}]}', "unexpected field"),
])
def test_unreadable_replies(reply, match):
    with pytest.raises(ParseError, match=match):
        parse_reply(reply)


def test_too_many_tasks():
    with pytest.raises(ParseError, match="more than"):
        parse_reply('{"tasks": [' + ", ".join([TAKEOFF] * (MAX_TASKS + 1)) + "]}")


def test_values_pass_unconverted_to_validation():
    (task,) = parse_reply('{"tasks": [{"robot": "uav", "task": "searchNum", '
                          '"params": {"number": "3"}}]}')
    assert task.params == {"number": "3"}


def test_not_text():
    with pytest.raises(ParseError):
        parse_reply(None)  # type: ignore[arg-type]
