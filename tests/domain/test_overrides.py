"""The one list of operator overrides."""

import pytest

from multibot.domain.overrides import override_action


@pytest.mark.parametrize("text,action", [("stop", "stop"), ("STOP!", "stop"), ("halt.", "stop"),
                                         ("please stop", "stop"), ("all robots hold", "hold"),
                                         ("land now", "land"), ("stop at the wall", None),
                                         ("UAV take off", None), ("", None)])
def test_override_words(text, action):
    assert override_action(text) == action
