import re

from multibot.llm.constraints import MAX_TASKS, plan_grammar, plan_json_schema


def rules(grammar: str) -> dict[str, str]:
    return dict(line.split(" ::= ", 1) for line in grammar.strip().splitlines())


def test_grammar_names_exactly_the_library(library):
    g = rules(plan_grammar(library))
    assert {"root", "plan", "refusal", "reason", "task", "ws"} <= set(g)
    robots = re.findall(r"r-[a-z0-9-]+", g["task"])
    assert sorted(robots) == sorted(f"r-{r}" for r in library.robots)
    for rname, robot in library.robots.items():
        body = g[f"r-{rname}"]
        assert f'"\\"{rname}\\""' in body
        assert sorted(re.findall(r"t-[a-z0-9-]+", body)) == sorted(
            f"t-{rname}-{t.lower()}" for t in robot.tasks)
        for tname, task in robot.tasks.items():
            params = g[f"p-{rname}-{tname.lower()}"]
            quoted = set(re.findall(r'\\"(\w+)\\"', params))
            assert quoted == set(task.params)
            optional = [n for n, p in task.params.items() if not p.required]
            assert params.count("|") == 2 ** len(optional) - 1  # every optional subset


def test_every_rule_used_is_defined(library):
    g = rules(plan_grammar(library))
    used = set(re.findall(r"(?<![\"\w\\-])([a-z][a-z0-9-]*)(?![\"\w-])",
                          " ".join(re.sub(r'"(\\.|[^"\\])*"|\[[^\]]*\]', " ", b)
                                   for b in g.values())))
    assert used <= set(g)


def test_number_literals_leave_ranges_to_validation(library):
    g = rules(plan_grammar(library))
    assert g["v-uav-searchnum-number"] == '"-"? [0-9]{1,2}'  # 12 can be written, then refused
    assert f"{{0,{MAX_TASKS - 1}}}" in g["plan"]
    assert g["ws"] == '" "?'


def test_json_schema(library):
    schema = plan_json_schema(library)
    variants = schema["properties"]["tasks"]["items"]["anyOf"]
    pairs = {(v["properties"]["robot"]["const"], v["properties"]["task"]["const"])
             for v in variants}
    assert pairs == {(r, t) for r, spec in library.robots.items() for t in spec.tasks}
    goto = next(v for v in variants if v["properties"]["task"]["const"] == "goToPoint")
    params = goto["properties"]["params"]
    assert params["required"] == ["x", "y"] and params["additionalProperties"] is False
    assert params["properties"]["x"]["maximum"] == library.arena.half_extent


def test_command_numbers_narrow_the_values(library):
    g = rules(plan_grammar(library, numbers=[3, -4.5]))
    assert g["v-uav-searchnum-number"] == '"3"'  # int: whole numbers only
    assert g["v-ugv-goposition-x"] == '"3" | "3.0" | "-4.5"'
    none = rules(plan_grammar(library, numbers=[]))
    # tasks that need a value are gone; takeoff (altitude optional) and goToUavLoc stay
    assert "t-uav-searchnum" not in none and "t-ugv-goposition" not in none
    assert none["p-uav-takeoff"] == '"{" ws "}"' and "t-ugv-gotouavloc" in none
    assert "plan | refusal" in none["root"]


def test_nothing_fits_leaves_only_the_refusal(library):
    data = library.to_dict()
    for robot in data["robots"].values():  # every task needs a number
        for task in robot["tasks"].values():
            task["params"]["n"] = {"type": "int", "min": 1, "max": 9}
            task["examples"] = []
    from multibot.domain.competency import parse_library

    g = rules(plan_grammar(parse_library(data), numbers=[2.5]))
    assert g["root"].count("refusal") == 1 and "plan" not in g and "task" not in g


def test_robots_narrow_the_grammar(library):
    g = rules(plan_grammar(library, robots={"ugv"}))
    assert "r-uav" not in g and g["task"].count("r-ugv") == 1
