"""Chinese (Simplified) and mixed Chinese-English commands to English words (deterministic).

The sentence encoder is English (all-MiniLM-L6-v2), so Chinese is read by a lexicon instead of
the model: the command is scanned left to right, each run of Han characters is cut into the
longest lexicon words (maximum matching, the classic baseline of Chinese word segmentation),
each word is replaced by its English counterpart, Chinese numerals become digits (``十二`` ->
``12``, ``三点五`` -> ``3.5``, ``两`` -> ``2``), and three orders that differ from English are
rewritten: ``数字6的位置`` -> ``the position of number 6``, ``无人机下方`` -> ``under the drone``,
``8号`` -> ``number 8``. Spoken Chinese is rewritten first (``_colloquial``): the goal before
the verb (``往(2,-1)飞``), the object before a search (``把数字八找出来``, ``数字5，你去找一下``),
``A和B都…`` (the verb phrase on each robot), ``停一分钟`` (a hold), ``…，搜到了车子就…`` (once
found); verb phrases strung without a connective (``飞到(1,1)悬停十秒``) become steps. Latin
text passes through unchanged, so mixed commands
(``让UAV搜索数字7``, ``drone 去找 number 6``) come out as English. A Han character the lexicon
does not know is kept as it is; the parser refuses a command that still holds one (it cannot
read it), so an unknown Chinese verb never becomes a guess.
"""

from __future__ import annotations

import re
import unicodedata

_HAN = re.compile(r"[\u3400-\u9fff\uf900-\ufaff]")

# English for Chinese words; "" = a particle with no meaning for the task (dropped).
# Markers: ``@POS`` (position of what precedes), ``@UNDER`` (under what precedes).
LEXICON: dict[str, str] = {
    # robots (ours)
    "无人机": "drone", "无人飞机": "drone", "飞机": "drone", "飞行器": "drone",
    "飞行高度": "altitude",
    "四旋翼": "drone", "四轴": "drone", "多旋翼": "drone", "旋翼机": "drone", "航拍机": "drone",
    "小飞机": "drone", "空中机器人": "drone",
    "小车": "car", "无人车": "car", "车": "car", "车辆": "car", "地面机器人": "ground robot",
    "机器人小车": "car", "地面车": "car", "地面车辆": "car", "小汽车": "car", "汽车": "car",
    "机器车": "car", "地面无人车": "car", "机器人": "robot",
    # robots (not ours: the parser refuses them)
    "潜水艇": "submarine", "潜艇": "submarine", "机器狗": "robot dog", "狗": "dog",
    "火车": "train", "船": "boat", "轮船": "boat", "坦克": "tank", "直升机": "helicopter",
    "卡车": "lorry", "自行车": "bicycle", "摩托车": "motorcycle", "飞艇": "airship",
    "机械臂": "robot arm", "人": "person",
    # actions
    "起飞": "take off", "升空": "take off", "飞起来": "take off", "飞上天": "take off",
    "上升到": "climb to", "升到": "climb to", "升高到": "climb to", "爬升到": "climb to",
    "上升": "climb", "升高": "climb", "爬升": "climb",
    "飞到": "fly to", "飞往": "fly to", "飞去": "fly to", "飞向": "fly to", "飞至": "fly to",
    "飞": "fly", "前往": "go to", "去往": "go to", "去": "go to", "到达": "reach", "抵达": "reach",
    "到": "to", "至": "to", "移动到": "move to", "移到": "move to", "移动": "move",
    "移至": "move to",
    "开到": "drive to", "开往": "drive to", "开去": "drive to", "驶向": "drive to",
    "行驶到": "drive to", "驶往": "drive to", "驾驶到": "drive to", "开": "drive",
    "走到": "walk to", "走": "go", "跑到": "run to", "过去": "go there",
    "开过去": "drive there", "飞过去": "fly there",
    "走过去": "go there", "过来": "here",
    "前进到": "go to", "来到": "come to", "导航到": "navigate to",
    "寻找": "search for", "搜索": "search for", "查找": "search for", "搜寻": "search for",
    "找": "search for", "搜": "search for", "寻": "search for", "找到": "find",
    "找出": "find", "识别": "identify", "定位": "locate", "探测": "detect",
    "降落": "land", "着陆": "land", "落地": "land", "降下": "land",
    "返回": "return to", "回到": "return to", "回": "return to", "返航": "return home",
    "回家": "return home", "返回起点": "return to the start",
    "起点": "the start", "出发点": "the start", "起始点": "the start", "起始位置": "the start",
    "初始位置": "the start", "出发位置": "the start", "起飞点": "the start", "家": "home",
    "基地": "base",
    "悬停": "hover", "盘旋": "hover", "等待": "wait", "等": "wait", "停留": "stay",
    "当前位置": "in place", "当前": "current", "待命": "hold", "归位": "return to the start",
    "这个位置": "", "这个地方": "", "这个点": "",
    "就地": "in place", "在空中": "in the air", "空中": "in the air",
    "横坐标": "x", "纵坐标": "y", "厘米": " cm", "公分": " cm",
    "半分钟": "30 seconds", "一分半钟": "90 seconds", "一分半": "90 seconds",
    "半小时": "30 minutes",
    "在什么位置": "", "什么位置": "", "在什么地方": "", "什么地方": "", "就行": "", "就好": "",
    "找到后": ", then", "找到以后": ", then", "找到之后": ", then", "也": "also",
    "辛苦了": "thanks", "好的": "ok", "风": "wind", "有点": "a bit", "大": "strong",
    "保持": "hold", "原地": "in place", "停": "stop", "停止": "stop", "停下": "stop",
    "拍照": "take a photo", "照相": "take a photo", "拍": "shoot", "照片": "photo",
    "唱歌": "sing a song", "跳舞": "dance", "抓": "grab", "送": "deliver",
    # objects and slots
    "数字": "number", "号码": "number", "数字标志": "number", "数字牌": "number",
    "数字标识": "number", "标志": "landmark", "地标": "landmark", "标记": "marker",
    "位置": "position", "坐标": "coordinates", "点": "point", "地方": "place",
    "高度": "altitude", "高": "high", "米": " m", "公尺": " m", "秒": " seconds",
    "秒钟": " seconds", "分钟": " minutes", "分": " minutes",
    "的位置": "@POS", "所在的位置": "@POS", "所在位置": "@POS", "的地方": "@POS",
    "那里": "@POS", "那儿": "@POS", "那边": "@POS", "所在地": "@POS", "的坐标": "@POS",
    "所在处": "@POS", "处": "@POS", "旁边": "@POS", "附近": "@POS",
    "下方": "@UNDER", "下面": "@UNDER", "正下方": "@UNDER", "底下": "@UNDER", "下边": "@UNDER",
    "的下方": "@UNDER", "的下面": "@UNDER", "的正下方": "@UNDER", "正下面": "@UNDER",
    "这里": "here", "那": "that", "它": "it", "它的": "its",
    # sequence, connectives, politeness
    "然后": "then", "之后": "then", "以后": "then", "随后": "then", "接着": "then",
    "再": "then", "后": "then", "最后": "finally", "然后再": "then", "再让": "then",
    "先": "first", "首先": "first", "和": "and", "与": "and", "跟": "and", "并且": "and",
    "并": "and", "同时": "and", "而且": "and",
    "请": "please", "麻烦": "please", "让": "", "叫": "", "命令": "", "把": "", "给": "",
    "将": "", "使": "", "用": "", "使用": "", "利用": "", "不用": "do not", "帮我": "",
    "帮": "", "一下": "", "了": "", "吧": "", "呢": "",
    "啊": "", "呀": "", "嘛": "", "的": "", "地": "", "得": "", "个": "", "一个": "a",
    "一张": "a", "吗": "?", "在哪里": "", "在哪儿": "", "在哪": "", "哪里": "", "在": "at",
    "为": "=", "等于": "=", "是": "is", "到达了": "reach", "好": "ok", "现在": "now",
    "立刻": "now", "马上": "now", "你好": "hello", "谢谢": "thanks", "不要": "do not",
    "别": "do not", "不": "not", "向": "toward", "北": "north", "南": "south", "东": "east",
    "西": "west", "左": "left", "右": "right", "天气": "weather", "今天": "today",
    "怎么样": "how", "上方": "above", "上空": "above",
    # colloquial speech: how an operator talks to the robots
    "车子": "car", "小车子": "car", "那个": "the", "那辆": "the", "那架": "the", "这辆": "the",
    "这架": "the", "你": "you", "您": "you", "你们": "you",
    "给我": "", "呗": "", "直接": "", "一下子": "", "赶紧": "now", "快": "now",
    "就": "then", "能不能": "can you", "能否": "can you", "可不可以": "can you", "可以": "can",
    "我希望": "please", "我想让": "please", "我想": "please", "我要": "please", "希望": "please",
    "紧急": "emergency",
    # the arena's centre is the point (0, 0)
    "场地": "the arena", "中心": "centre", "中心点": "centre", "中央": "centre", "中间": "centre",
    "正中间": "centre", "正中心": "centre", "正中央": "centre", "原点": "the origin",
    # search: 找出来, 找下, 找找, 看看 (have a look for), 写着4的牌子 (the sign showing 4)
    "找出来": "find", "搜出来": "find", "找下": "search for", "搜下": "search for",
    "找找": "search for", "搜搜": "search for", "找找看": "search for",
    "找完": "search for", "搜完": "search for",
    "写着": "number", "标着": "number", "印着": "number", "牌子": "landmark", "牌": "landmark",
    "标志牌": "landmark", "标牌": "landmark", "指示牌": "landmark", "数字牌子": "number",
    # motion and places
    "挪到": "move to", "挪去": "move to", "挪": "move", "待着": "stay", "呆着": "stay",
    "等着": "wait",
    "待在": "stay at", "呆在": "stay at", "那个位置": "@POS", "那个地方": "@POS",
    "那个点": "@POS", "现在的位置": "@POS", "现在的地方": "@POS", "当前的位置": "@POS",
    "现在所在的位置": "@POS",
    # land: 落下来, (飞机)下来, 可以落了
    "落下来": "land", "落下": "land", "落": "land", "下来": "land", "降下来": "land",
    "降到地面": "land", "落到地面": "land", "落到地上": "land", "降落到地面": "land",
    "升起来": "take off", "快点": "now", "赶快": "now", "尽快": "now",
    # return to the start: 开回, 出发的地方, 回原位
    "开回": "return to", "飞回": "return to", "开回去": "return to the start",
    "飞回去": "return to the start", "回去": "return to the start",
    "回来": "return to the start", "飞回来": "return to the start", "开回来": "return to the start",
    "原位": "the start",
    "出发的地方": "the start", "出发的位置": "the start", "起飞的地方": "the start",
    "起飞的位置": "the start", "原来的位置": "the start", "原来的地方": "the start",
    "原处": "the start",
    # taking the order back
    "哎": "", "唉": "", "嗯": "", "哦": "", "诶": "", "什么都别做": "do nothing",
    "什么也别做": "do nothing", "不对": "no wait", "算了": "never mind",
    "不用了": "never mind", "取消": "cancel",
}
_MAX_WORD = max(len(w) for w in LEXICON)

_DIGITS = {"零": 0, "〇": 0, "一": 1, "二": 2, "两": 2, "三": 3, "四": 4, "五": 5, "六": 6,
           "七": 7, "八": 8, "九": 9}
_NUMERAL_CHARS = set(_DIGITS) | {"十", "百", "点"}


def read_numeral(text: str, i: int) -> tuple[str, int] | None:
    """A Chinese numeral starting at ``text[i]``: (its value as digits, index after it)."""
    j = i
    while j < len(text) and text[j] in _NUMERAL_CHARS:
        j += 1
    run = text[i:j]
    while run.endswith("点"):  # "点" after a numeral is "point" only with digits after it
        run = run[:-1]
    if not run or run[0] == "点":
        return None
    whole, _, frac = run.partition("点")
    value = _integer(whole)
    if value is None or any(c not in _DIGITS for c in frac):
        return None
    text_value = str(value) + ("." + "".join(str(_DIGITS[c]) for c in frac) if frac else "")
    return text_value, i + len(run)


def _integer(run: str) -> int | None:
    if not run:
        return None
    if all(c in _DIGITS for c in run):  # digit by digit: "一二" -> 12
        return int("".join(str(_DIGITS[c]) for c in run))
    total, current = 0, 0
    for c in run:
        if c in _DIGITS:
            current = _DIGITS[c]
        elif c == "十":
            total += (current or 1) * 10
            current = 0
        elif c == "百":
            total += (current or 1) * 100
            current = 0
        else:
            return None
    return total + current


def has_han(text: str) -> bool:
    return bool(_HAN.search(text))


def _words(text: str) -> list[str]:
    """Han runs cut into lexicon words (English), numerals as digits; other text as it is."""
    out: list[str] = []
    i = 0
    while i < len(text):
        ch = text[i]
        if not _HAN.match(ch):
            j = i
            while j < len(text) and not _HAN.match(text[j]):
                j += 1
            out.append(text[i:j])
            i = j
            continue
        for n in range(min(_MAX_WORD, len(text) - i), 0, -1):
            word = text[i:i + n]
            if word in LEXICON:
                out.append(f" {LEXICON[word]} ")
                i += n
                break
        else:
            num = read_numeral(text, i) if ch in _NUMERAL_CHARS else None
            if num:
                out.append(f" {num[0]} ")
                i = num[1]
            else:
                out.append(ch)  # unknown: kept, and refused by the parser
                i += 1
    return out


_N = r"[\d一二两三四五六七八九十零〇]+"
_CUT = r",，。;；!！?？"
_ROBOT_ZH = (r"(?:无人机|小飞机|飞机|飞行器|无人车|小车|车子|车|UAV|UGV|uav|ugv|drone|Drone|"
             r"car|Car|机器狗|机器人)")  # robots we do not have too: refused by name, not by 都
_STEP_VERBS = ("hover|land|take off|search for|fly to|drive to|return to|return home|hold|"
               "wait|go to|move to|climb to|find|stay")
_TOWARD_VERB = {"飞": "飞到", "开": "开到", "走": "走到", "去": "前往", "挪": "挪到",
                "移动": "移动到"}


def _colloquial(text: str) -> str:
    """Spoken Chinese orders rewritten into the orders the lexicon reads word by word."""
    # 飞机和小车都回起点: 都 / 一起 puts the verb phrase on each robot
    text = re.sub(rf"({_ROBOT_ZH})\s*(?:和|跟|与|、|,|，)\s*({_ROBOT_ZH})\s*(?:都|一起|两个都)"
                  rf"\s*([^{_CUT}]+)", r"\1\3, \2\3", text)
    # 往(2,-1)飞 / 朝数字3开: the goal before the verb
    goal = (rf"\([^()]*\)|(?:负|-)?[\d一二两三四五六七八九十零.]+\s*[,，]\s*(?:负|-)?"
            rf"[\d一二两三四五六七八九十零.]+|(?:数字|号码)\s*{_N}\s*号?|{_N}\s*号")
    text = re.sub(rf"(?:往|朝)\s*({goal})\s*(那边|那儿|那里)?\s*(飞|开|走|去|挪|移动)(?:过去|去)?",
                  lambda m: f"{_TOWARD_VERB[m.group(3)]}{m.group(1)}{m.group(2) or ''}", text)
    # 在(2,2)悬停十秒 / 在数字3那儿等着: go there, then hold
    text = re.sub(rf"在\s*({goal})\s*(那边|那儿|那里)?\s*(?:上空|上方|上面)?\s*"
                  r"(?=悬停|停|等|待|呆)",
                  lambda m: f"到{m.group(1)}{m.group(2) or ''}", text)
    # 无人机找到以后就降落: found what? (its object is "it", which the parser asks about)
    text = re.sub(rf"({_ROBOT_ZH})\s*(找到|搜到)\s*(?=了?(?:以后|之后|后))", r"\1\2它", text)
    # 等无人机找到数字2，小车再过去: "wait until" opens the first step, 再 the next
    text = re.sub(rf"(^|[{_CUT}])\s*等\s*((?:{_ROBOT_ZH}|它)[^{_CUT}]*?)"
                  rf"(?:(?:了|以后|之后|后)\s*[,，]?|[,，])\s*(?=[^{_CUT}]*?再)", r"\1\2, ", text)
    # 把数字八找出来: the object of a search before its verb
    search = r"找出来|找到|找出|找|搜出来|搜到|搜索|搜|寻找|查找"
    text = re.sub(rf"把\s*((?:数字|号码)?\s*{_N}\s*号?)\s*({search})", r"\2\1", text)
    # 数字５，你去找一下: the number named first, then the search
    text = re.sub(rf"(^|[{_CUT}])\s*((?:数字|号码)\s*{_N}\s*号?|{_N}\s*号)\s*[,，]\s*"
                  rf"([^{_CUT}\d]*?(?:找|搜|寻)[^{_CUT}\d]*?)(?=[{_CUT}]|$)", r"\1\3\2", text)
    # 看看九在哪儿: have a look for a number is a search (看看 alone is no task)
    text = re.sub(rf"(?:看看|看一看|看一下|看下|瞧瞧)(?=\s*(?:数字|号码)?\s*{_N})", "找", text)
    # 扫一圈，找数字6: the sweep is how it searches
    text = re.sub(r"(?:扫|转|绕|巡|飞)(?:一|两)?圈\s*[,，]?\s*(?=(?:去)?(?:找|搜|寻))", "", text)
    # ..., 搜到了车子就开过去: once it is found
    text = re.sub(rf"([,，]\s*)(?:找|搜)到了?(?=\s*(?:就|让|叫|{_ROBOT_ZH}))", r"\1 once found ",
                  text)
    # 停一分钟: hold for a time
    duration = r"[\d一二两三四五六七八九十]+(?:\.\d+)?\s*个?\s*(?:秒|分|小时)|半分钟"
    text = re.sub(rf"(?<![悬暂])停(?=\s*(?:{duration}))",
                  " hold for ", text)
    # 停一分钟别动, 原地待着别动: "do not move" says how it holds (elsewhere, 先别动……可以了,
    # it is a wait the lexicon does not read)
    text = re.sub(r"(秒钟?|分钟?|小时|原地|待着|呆着)\s*(?:别动|不要动)", r"\1, do not move", text)
    # 飞低一点，一米五: the altitude that follows says how low
    text = re.sub(r"飞?(?:低|高)一?点儿?\s*[,，]?\s*(?=[\d一二两三四五六七八九十点.]+\s*米)",
                  " at altitude ", text)
    return text


_NP = r"((?:the )?(?:number|digit|landmark|marker) )?(-?\d+(?:\.\d+)?)"
_ROBOT_NP = r"\b([A-Za-z]+)"


def to_english(text: str) -> str:
    """``text`` with its Chinese words in English (unchanged if it has no Han character)."""
    if not has_han(text):
        return text
    text = unicodedata.normalize("NFKC", text)  # full-width digits and marks: （２，－３）
    text = re.sub(r"(\d)\s*点\s*(\d)", r"\1.\2", text)  # 3点5米
    text = re.sub(r"负\s*(?=[\d零〇一二两三四五六七八九十])", " minus ", text)
    text = re.sub(r"([一二两三四五六七八九\d])米五", r"\1点五米", text)  # 两米五: 2.5 m
    text = re.sub(r"([\u4e00-\u9fff])一\1", r"\1", text)  # 找一找: "have a look", no digit
    # 场地中心以东3米、以北2米: a point of the arena frame (x east, y north)
    text = re.sub(r"(?:场地|场)?中心以?([东西])(\d+(?:\.\d+)?)米[、，,]?以?([南北])"
                  r"(\d+(?:\.\d+)?)米(?:的)?(?:点|位置|地方)?",
                  lambda m: f" ({'' if m.group(1) == '东' else '-'}{m.group(2)}, "
                            f"{'' if m.group(3) == '北' else '-'}{m.group(4)}) ", text)
    # 二号无人机: a robot's index (there is no drone 2 unless the fleet has one), not a digit
    text = re.sub(r"第?([\d一二两三四五六七八九])\s*号\s*(无人机|无人车|小车|车|飞机|机器人)",
                  lambda m: f"{m.group(2)} {_DIGITS.get(m.group(1), m.group(1))} ", text)
    # 小车到数字3了吗？: a question, not an order
    text = re.sub(r"([^，。！？；,.!?;]+?)了?吗\s*(?=[？?。！!，,]|$)", r" did \1 ?", text)
    text = _colloquial(text)
    text = re.sub(r"(\d+)\s*号", r" number \1 ", text)  # 8号
    text = re.sub(r"第?([一二三四五六七八九])号", lambda m: f" number {_DIGITS[m.group(1)]} ", text)
    out = " ".join("".join(_words(text)).split())
    out = re.sub(r"\bnumber (-?\d+(?:\.\d+)?) (?:number|landmark)\b", r"number \1", out)
    out = re.sub(r"\b(?:number|landmark) (?:number|landmark)\b", "number", out)
    # y等于2的地方, 坐标负六、负二那里: the point itself, not a digit's position
    out = re.sub(r"((?:=|,|\bx|\by|coordinates?)\s*(?:minus )?-?\d+(?:\.\d+)?) @POS", r"\1", out)
    out = re.sub(r"@POS (?=@UNDER)", "", out)  # 无人机现在的位置下面: under the drone
    out = re.sub(_NP + r" @POS", lambda m: f"the position of number {m.group(2)}", out)
    out = re.sub(_ROBOT_NP + r" @UNDER", r"under the \1", out)
    out = re.sub(r"\b(to|at|go|drive|fly|move|reach) @POS", r"\1 there", out)  # 开到那里
    out = re.sub(_ROBOT_NP + r" @POS", r"the position of the \1", out)
    out = out.replace("@POS", "there").replace("@UNDER", "under")
    out = re.sub(r"\bto (go to|fly to|drive to|move to)\b", r"\1", out)
    out = re.sub(r"\b(?:go|fly|drive|move) to (?=search for|find|land|take|hover|wait|return)",
                 "", out)  # 去找: go and search
    out = re.sub(r"\bto under\b", "under", out)
    out = re.sub(r"\s*\bgo to\s*(?=[,.!?;，。]|$)", " ", out)  # a final 去: no destination
    # 飞到(1,1)悬停十秒再降落: Chinese strings verb phrases without a connective; a step that
    # follows a point or a quantity directly is the next step
    out = re.sub(r"(\)|\d|\bm|\bseconds|\bminutes|\bcentre|\borigin|\bstart) "
                 r"(?=(?:" + _STEP_VERBS + r")\b)",
                 r"\1, then ", out)
    return " ".join(out.split())
