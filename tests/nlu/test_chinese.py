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


def test_colloquial_word_order_is_rewritten():
    assert to_english("小飞机往（２，－１）飞") == "drone fly to (2,-1)"
    assert to_english("让 UAV 把数字八找出来") == "UAV find number 8"
    assert to_english("数字５，你去找一下") == "you search for number 5"
    assert to_english("飞机和小车都回起点") == "drone return to the start , car return to the start"
    assert to_english("飞机去找那个写着４的牌子") == "drone search for the number 4"
    assert to_english("小车，去无人机现在的位置下面待着") == "car , go under the drone stay"


@pytest.mark.parametrize("text,expected", [
    # particles and fillers of speech
    ("飞机给我飞起来", ["uav.takeoff()"]),
    ("那个无人机，起飞一下呗", ["uav.takeoff()"]),
    ("drone 直接 RTL 吧", ["uav.returnToStart()"]),
    # 车子 / 那个车, the addressee 你, requests
    ("车子开到（负四，五）", ["ugv.goPosition(x=-4.0, y=5.0)"]),
    ("那个车，开到写着９的地方", ["ugv.goToNum(number=9)"]),
    ("你能不能让无人机找一下数字8？", ["uav.searchNum(number=8)"]),
    # places: the arena's centre, 那个位置, under the drone, toward a point
    ("飞机去场地正中间", ["uav.goToPoint(x=0.0, y=0.0)"]),
    ("车子开到３号那个位置", ["ugv.goToNum(number=3)"]),
    ("车子开到无人机正下方", ["ugv.goToUavLoc()"]),
    ("小车挪到（－５，２）去", ["ugv.goPosition(x=-5.0, y=2.0)"]),
    ("小飞机往（２，－１）飞，飞低一点，一米五", ["uav.goToPoint(x=2.0, y=-1.0, z=1.5)"]),
    # search
    ("drone 帮我找下数字 2", ["uav.searchNum(number=2)"]),
    ("小飞机看看九在哪儿", ["uav.searchNum(number=9)"]),
    ("UAV 扫一圈，找数字６", ["uav.searchNum(number=6)"]),
    ("无人机搜索6号标志牌。", ["uav.searchNum(number=6)"]),
    # land, return, hold
    ("无人机原地落下来", ["uav.land()"]),
    ("飞机可以落了", ["uav.land()"]),
    ("小车开回出发的地方", ["ugv.returnToStart()"]),
    ("ugv 回原位", ["ugv.returnToStart()"]),
    ("car 停一分钟别动", ["ugv.hold(seconds=60.0)"]),
    # steps: serial verbs, 都, 找完…就…, once found
    ("无人机飞到（１，１）悬停十秒再降落",
     ["uav.goToPoint(x=1.0, y=1.0)", "uav.hold(seconds=10.0)", "uav.land()"]),
    ("小飞机飞到场地中央悬停5秒", ["uav.goToPoint(x=0.0, y=0.0)", "uav.hold(seconds=5.0)"]),
    ("无人机在（2，2）悬停10秒", ["uav.goToPoint(x=2.0, y=2.0)", "uav.hold(seconds=10.0)"]),
    ("小车在数字3那儿等十秒", ["ugv.goToNum(number=3)", "ugv.hold(seconds=10.0)"]),
    ("飞机和小车都回起点", ["uav.returnToStart()", "ugv.returnToStart()"]),
    ("等无人机找到数字2了小车再开过去", ["uav.searchNum(number=2)", "ugv.goToNum(number=2)"]),
    ("等飞机降落了，车再回起点", ["uav.land()", "ugv.returnToStart()"]),
    ("飞机找完数字二就降落", ["uav.searchNum(number=2)", "uav.land()"]),
    ("飞机搜一下数字四，搜到了车子就开过去",
     ["uav.searchNum(number=4)", "ugv.goToNum(number=4)"]),
])
def test_colloquial_chinese_commands_plan(parser, library, text, expected):
    assert codes(parser, library, text) == expected


@pytest.mark.parametrize("text", [
    "机器狗给我走到(1,1)",  # a robot we do not have
    "飞机和机器狗都回起点",
    "飞机起飞……算了算了，先别飞了",  # taken back
    "无人机飞到(3,3)，算了，取消",
    "车子到数字3那儿了吗？",  # a question
    "飞机往(15,1)飞",  # outside the arena
    "把数字十二找出来",  # no such digit
    "无人机飞到(3,4)看看",  # 看看 alone is no task
    "无人机找到以后就降落",  # found what?
    "去那边",  # no place named
    "小车先别动……好了，可以了，开到(0, 4)",  # a wait the lexicon does not read
])
def test_colloquial_chinese_that_must_stay_refused(parser, library, text):
    with pytest.raises(RefusalError):
        codes(parser, library, text)
