"""Chinese and mixed commands: the lexicon layer on its own and through the parser."""

import pytest

from multibot.core.validate import validate_tasks
from multibot.domain.errors import RefusalError
from multibot.nlu.chinese import read_numeral, to_english
from multibot.nlu.parser import SemanticParser


@pytest.mark.parametrize("text,value", [("三", "3"), ("十二", "12"), ("二十五", "25"),
                                        ("两", "2"), ("三点五", "3.5"), ("一百", "100"),
                                        ("十", "10")])
def test_chinese_numerals(text, value):
    assert read_numeral(text, 0) == (value, len(text))


def test_word_order_of_position_and_under_is_rewritten():
    assert to_english("小车前往数字6的位置") == "car go to the position of number 6"
    assert to_english("小车移动到无人机下方") == "car move under the drone"
    assert to_english("请无人机查找9号") == "please drone search for number 9"
    assert to_english("drone move to (1, 2)") == "drone move to (1, 2)"  # no Han: unchanged


@pytest.fixture(scope="module")
def parser(library):
    return SemanticParser(library)


def codes(parser, library, text):
    return [str(t) for t in validate_tasks(parser.parse(text), library)]


@pytest.mark.parametrize("text,expected", [
    ("无人机起飞到五米", ["uav.takeoff(altitude=5.0)"]),
    ("无人机寻找数字3，然后小车前往数字6的位置",
     ["uav.searchNum(number=3)", "ugv.goToNum(number=6)"]),
    ("小车移动到（２，３）", ["ugv.goPosition(x=2.0, y=3.0)"]),
    ("让UAV搜索数字7", ["uav.searchNum(number=7)"]),
    ("无人机悬停十秒", ["uav.hold(seconds=10.0)"]),
    ("小车回到起点", ["ugv.returnToStart()"]),
])
def test_chinese_commands_plan(parser, library, text, expected):
    assert codes(parser, library, text) == expected


@pytest.mark.parametrize("text", ["无人机拍照", "小车起飞", "机器狗走到(1,1)",
                                  "无人机寻找数字十二"])
def test_chinese_commands_the_robots_cannot_do_are_refused(parser, library, text):
    with pytest.raises(RefusalError):
        codes(parser, library, text)
