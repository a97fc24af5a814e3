"""Chinese (Simplified) and mixed Chinese-English commands to English words (deterministic).

The sentence encoder is English (all-MiniLM-L6-v2), so Chinese is read by a lexicon instead of
the model: the command is scanned left to right, each run of Han characters is cut into the
longest lexicon words (maximum matching, the classic baseline of Chinese word segmentation),
each word is replaced by its English counterpart, Chinese numerals become digits (``十二`` ->
``12``, ``三点五`` -> ``3.5``, ``两`` -> ``2``), and three orders that differ from English are
rewritten: ``数字6的位置`` -> ``the position of number 6``, ``无人机下方`` -> ``under the drone``,
``8号`` -> ``number 8``. Latin text passes through unchanged, so mixed commands
(``让UAV搜索数字7``, ``drone 去找 number 6``) come out as English. A Han character the lexicon
does not know is kept as it is; the parser refuses a command that still holds one (it cannot
read it), so an unknown Chinese verb never becomes a guess.
"""

from __future__ import annotations

import re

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
    "走到": "walk to", "走": "go", "跑到": "run to", "过去": "there", "过来": "here",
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


_NP = r"((?:the )?(?:number|digit|landmark|marker) )?(-?\d+(?:\.\d+)?)"
_ROBOT_NP = r"\b([A-Za-z]+)"


def to_english(text: str) -> str:
    """``text`` with its Chinese words in English (unchanged if it has no Han character)."""
    if not has_han(text):
        return text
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
    text = re.sub(r"(\d+)\s*号", r" number \1 ", text)  # 8号
    text = re.sub(r"第?([一二三四五六七八九])号", lambda m: f" number {_DIGITS[m.group(1)]} ", text)
    out = " ".join("".join(_words(text)).split())
    out = re.sub(r"\bnumber (-?\d+(?:\.\d+)?) (?:number|landmark)\b", r"number \1", out)
    out = re.sub(r"\b(?:number|landmark) (?:number|landmark)\b", "number", out)
    # y等于2的地方, 坐标负六、负二那里: the point itself, not a digit's position
    out = re.sub(r"((?:=|,|\bx|\by|coordinates?)\s*(?:minus )?-?\d+(?:\.\d+)?) @POS", r"\1", out)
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
    return " ".join(out.split())
