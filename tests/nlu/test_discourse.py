"""Talk around the orders: remarks and circumstances dropped, reports as context, take-backs
refused (the rules alone and through the parser with its learned classes)."""

from __future__ import annotations

import pytest

from multibot.domain.errors import RefusalError
from multibot.nlu.discourse import is_group_call, is_report, is_talk, takes_back
from multibot.nlu.parser import SemanticParser

LEXICON = frozenset({"take", "off", "fly", "go", "land", "there", "it", "the", "drone", "car"})
ROBOTS = frozenset({"drone", "car"})


@pytest.fixture(scope="module")
def parser(library) -> SemanticParser:
    return SemanticParser(library)


def codes(parser: SemanticParser, command: str) -> list[tuple]:
    return [(t.robot, t.task, t.params) for t in parser.parse(command)]


def test_remarks_are_talk_unless_a_domain_word_makes_them_orders() -> None:
    assert is_talk("we need eyes up there".split(), "REF", LEXICON, ROBOTS, named=False)
    assert is_talk("now that the batteries are swapped".split(), "UNKNOWN", LEXICON, ROBOTS,
                   named=False)
    assert not is_talk("we need to take off now".split(), "TAKEOFF", LEXICON, ROBOTS, False)
    assert not is_talk("it lands".split(), "LAND", LEXICON | {"lands"}, ROBOTS, named=False)
    assert not is_talk("pick up the box".split(), "UNKNOWN", LEXICON, ROBOTS, named=False)
    # a robot's name: talk only as a remark with "is"
    assert is_talk("that is where the car is".split(), "REF", LEXICON, ROBOTS, named=True)
    assert not is_talk("now that the car goes there".split(), "REF", LEXICON, ROBOTS, True)


def test_reports_take_backs_and_group_calls() -> None:
    assert is_report("the drone already found number 5".split())
    assert not is_report("take off already".split())
    assert takes_back("never mind".split()) and takes_back("let not do that for now".split())
    assert takes_back("do not do that".split()) and not takes_back("do not land".split())
    assert is_group_call("both of you move !".split()) and not is_group_call("move".split())


def test_talk_around_an_order_is_dropped(parser: SemanticParser) -> None:
    assert codes(parser, "Now that the batteries have been swapped, I'd like the drone to take "
                         "off") == [("uav", "takeoff", {})]
    assert codes(parser, "Ground unit, go to number nine, that's where the survivor is!") == [
        ("ugv", "goToNum", {"number": 9})]
    assert codes(parser, "fly to 3 3, that is where the car is") == [
        ("uav", "goToPoint", {"x": 3.0, "y": 3.0})]  # the car named in a remark does not move
    assert codes(parser, "Both of you move! Drone to (3, 7), rover to (3, 6).") == [
        ("uav", "goToPoint", {"x": 3.0, "y": 7.0}), ("ugv", "goPosition", {"x": 3.0, "y": 6.0})]


def test_a_report_is_no_step_but_a_reference(parser: SemanticParser) -> None:
    assert codes(parser, "The drone already found number 5 earlier, so please drive the rover "
                         "to number 5 now.") == [("ugv", "goToNum", {"number": 5})]
    assert codes(parser, "the drone already found 5, car go to it") == [
        ("ugv", "goToNum", {"number": 5})]
    with pytest.raises(RefusalError):
        parser.parse("the drone already took off")


@pytest.mark.parametrize("command", [
    "fly to 3 3, never mind", "take off. cancel that",
    "I was thinking about having the drone search for number 3 later, but let's not do that "
    "for now."])
def test_a_take_back_refuses_the_whole_command(parser: SemanticParser, command: str) -> None:
    with pytest.raises(RefusalError, match="takes the command back"):
        parser.parse(command)


@pytest.mark.parametrize("command", ["the car flies above the drone", "car, fly there",
                                     "无人机找数字3，然后小车飞到无人机上方"])
def test_a_ground_robot_that_flies_to_the_uav_is_refused(parser, command: str) -> None:
    with pytest.raises(RefusalError, match="cannot fly"):
        parser.parse(command)


def test_the_uav_sent_to_the_same_point_flies_there(parser: SemanticParser) -> None:
    assert codes(parser, "First, I'd like the car to drive to (-3, 4), and after that, the UAV "
                         "should fly to the same point.") == [
        ("ugv", "goPosition", {"x": -3.0, "y": 4.0}), ("uav", "goToPoint", {"x": -3.0, "y": 4.0})]
    assert codes(parser, "car drive under the flying drone") == [("ugv", "goToUavLoc", {})]


def test_self_corrections_and_thanks(parser: SemanticParser) -> None:
    with pytest.raises(RefusalError, match="takes the command back"):
        parser.parse("drone, take off. actually no.")
    assert codes(parser, "drone, take off. actually no, land.") == [("uav", "land", {})]
    assert codes(parser, "Hello! Could the drone please take off? Thank you very much.") == [
        ("uav", "takeoff", {})]
    assert codes(parser, "uav waypoint 3 4") == [("uav", "goToPoint", {"x": 3.0, "y": 4.0})]


@pytest.mark.parametrize(("command", "expected"), [
    ("little car, drive under the drone! like right under it!", [("ugv", "goToUavLoc", {})]),
    ("drone come down and land please, it's time for lunch!", [("uav", "land", {})]),
    ("Hi robot! Make the drone take off now, pleeease!! I want to see it fly!!",
     [("uav", "takeoff", {})]),
    ("UAV waypoint: x=2, y=5, z=6. Execute.", [("uav", "goToPoint", {"x": 2.0, "y": 5.0,
                                                                      "z": 6.0})]),
    ("Rover: goal pose x = -9, y = -1, plan around the boxes.",
     [("ugv", "goPosition", {"x": -9.0, "y": -1.0})]),
    ("drone find the number six and then the car goes to the number the drone found!",
     [("uav", "searchNum", {"number": 6}), ("ugv", "goToNum", {"number": 6})]),
    ("让无人车移动到x等于负4，y等于2的地方。", [("ugv", "goPosition", {"x": -4.0, "y": 2.0})]),
    ("无人机飞往x=-2，y=6的位置，飞行高度3米", [("uav", "goToPoint", {"x": -2.0, "y": 6.0,
                                                                 "z": 3.0})]),
])
def test_operators_words_around_the_order(parser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


def test_a_compound_number_word_is_read_whole(parser: SemanticParser) -> None:
    with pytest.raises(RefusalError):  # 25 m: above the ceiling (was a takeoff without one)
        from multibot.core.validate import validate_tasks
        validate_tasks(parser.parse("take off to an altitude of twenty-five metres"),
                       parser.library)


@pytest.mark.parametrize("command", [
    "did the car reach number 4?", "How long does the drone take to fly to (5, 5)?",
    "what would happen if the drone flew to 3,3?", "小车到数字3了吗？",
    "Yesterday he told the drone to fly to (2, 2).",
    "Under no circumstances should the drone land.",
    "the second car goes to number 4", "二号无人机起飞"])
def test_questions_narration_and_robots_not_ours_move_nothing(parser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


@pytest.mark.parametrize(("command", "expected"), [
    ("where is number 4? send the drone to look", [("uav", "searchNum", {"number": 4})]),
    ("When you get a chance, could the drone fly to (0, 8)?",
     [("uav", "goToPoint", {"x": 0.0, "y": 8.0})]),
    ("Hi there, lovely weather today. Anyway, could the quadcopter lift off to 4 m?",
     [("uav", "takeoff", {"altitude": 4.0})]),
    ("Drone, never mind the weather, search for the number 1.", [("uav", "searchNum",
                                                                  {"number": 1})]),
    ("It's 8 am; car, go to the number 4.", [("ugv", "goToNum", {"number": 4})]),
    ("the 2 of us need the drone to find 4", [("uav", "searchNum", {"number": 4})]),
    ("take off, and don't forget to search for 7 afterwards",
     [("uav", "takeoff", {}), ("uav", "searchNum", {"number": 7})]),
    ("Search for the 1, and once that's done land.", [("uav", "searchNum", {"number": 1}),
                                                      ("uav", "land", {})]),
    ("drone to 3 3. car too.", [("uav", "goToPoint", {"x": 3.0, "y": 3.0}),
                                ("ugv", "goPosition", {"x": 3.0, "y": 3.0})]),
    ("To 7 m with the copter - lift off please.", [("uav", "takeoff", {"altitude": 7.0})]),
    ("To the 5 with the car, please.", [("ugv", "goToNum", {"number": 5})]),
    ("Car: point minus four comma minus four, go.", [("ugv", "goPosition",
                                                      {"x": -4.0, "y": -4.0})]),
    ("truck, drive to the point 350 cm east and 1 m south of the centre",
     [("ugv", "goPosition", {"x": 3.5, "y": -1.0})]),
    ("UAV go to x = -0, y = +3", [("uav", "goToPoint", {"x": 0.0, "y": 3.0})]),
])
def test_orders_among_other_words(parser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


def test_in_command_also_is_refused_where_the_robot_cannot(parser: SemanticParser) -> None:
    with pytest.raises(RefusalError, match="cannot do what the uav did"):
        parser.parse("drone find 3, car too")


@pytest.mark.parametrize(("command", "expected"), [
    ("Mission: inspect the north-east corner. Drone, fly to (8, 8) at 6 m.",
     [("uav", "goToPoint", {"x": 8.0, "y": 8.0, "z": 6.0})]),
    ("We need to verify landmark 4. Drone, search for number 4, then send the rover to the "
     "same number.", [("uav", "searchNum", {"number": 4}), ("ugv", "goToNum", {"number": 4})]),
    ("Let's check sign 5. Quadrotor, look for it; once found, the UGV drives there.",
     [("uav", "searchNum", {"number": 5}), ("ugv", "goToNum", {"number": 5})]),
    ("Mission: take off and search for 3.", [("uav", "takeoff", {}),
                                              ("uav", "searchNum", {"number": 3})]),
    ("Let's take off. Then search for 3.", [("uav", "takeoff", {}),
                                             ("uav", "searchNum", {"number": 3})]),
    ("Send the UGV to the south-west, to (-8, -8).", [("ugv", "goPosition",
                                                       {"x": -8.0, "y": -8.0})]),
    ("Flying at 4 m the whole time, the drone visits (2, 3) and then (-3, -5).",
     [("uav", "goToPoint", {"x": 2.0, "y": 3.0, "z": 4.0}),
      ("uav", "goToPoint", {"x": -3.0, "y": -5.0, "z": 4.0})]),
    ("take off to 5 m, then fly to 3 3", [("uav", "takeoff", {"altitude": 5.0}),
                                          ("uav", "goToPoint", {"x": 3.0, "y": 3.0})]),
    ("Aircraft takes off to 8 m then flies to x=0, y=-9 at the same altitude",
     [("uav", "takeoff", {"altitude": 8.0}), ("uav", "goToPoint", {"x": 0.0, "y": -9.0,
                                                                  "z": 8.0})]),
    ("Car go to (-1.5, 6.5) and then drone fly to the same point at 2 m",
     [("ugv", "goPosition", {"x": -1.5, "y": 6.5}), ("uav", "goToPoint", {"x": -1.5, "y": 6.5,
                                                                         "z": 2.0})]),
    ("Search for digits 1, 2 and 3 with the drone, then land it.",
     [("uav", "searchNum", {"number": 1}), ("uav", "searchNum", {"number": 2}),
      ("uav", "searchNum", {"number": 3}), ("uav", "land", {})]),
    ("Once it has taken off, the drone should fly to point (7, -7).",
     [("uav", "takeoff", {}), ("uav", "goToPoint", {"x": 7.0, "y": -7.0})]),
    ("无人机飞到场地中心以东3米、以北2米的点", [("uav", "goToPoint", {"x": 3.0, "y": 2.0})]),
    ("帮我把四旋翼起飞到两米五吧", [("uav", "takeoff", {"altitude": 2.5})]),
    ("飞行器寻找数字4，找到后让地面机器人开到那里", [("uav", "searchNum", {"number": 4}),
                                                  ("ugv", "goToNum", {"number": 4})]),
])
def test_mission_briefs(parser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize("command", ["Rover, climb to 3 metres.", "go north"])
def test_no_climbing_car_and_no_relative_move(parser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


@pytest.mark.parametrize(("command", "expected"), [
    ("quad takeoff w/ alt 3.5m", [("uav", "takeoff", {"altitude": 3.5})]),
    ("drone sreach for nr 7", [("uav", "searchNum", {"number": 7})]),
    ("truck head to num1", [("ugv", "goToNum", {"number": 1})]),
    ("car wait 10s b4 going home", [("ugv", "hold", {"seconds": 10.0}),
                                    ("ugv", "returnToStart", {})]),
    ("um take off uh search for number eight", [("uav", "takeoff", {}),
                                                ("uav", "searchNum", {"number": 8})]),
    ("drone: up 5 m, find 4", [("uav", "takeoff", {"altitude": 5.0}),
                               ("uav", "searchNum", {"number": 4})]),
    ("ugv: home", [("ugv", "returnToStart", {})]),
    ("Number 3 — the car should head there.", [("ugv", "goToNum", {"number": 3})]),
    ("The ground vehicle's next job: a drive to x 2, y -3.",
     [("ugv", "goPosition", {"x": 2.0, "y": -3.0})]),
    ("(-7.5, 4) — that's where the wheeled robot has to end up.",
     [("ugv", "goPosition", {"x": -7.5, "y": 4.0})]),
    ("For 15 s the quadrotor is to remain stationary in the air.",
     [("uav", "hold", {"seconds": 15.0})]),
    ("A 5-second hover followed by a landing is what the UAV should do.",
     [("uav", "hold", {"seconds": 5.0}), ("uav", "land", {})]),
    ("The battery is getting low, so please bring the quadcopter back home to where it took "
     "off from.", [("uav", "returnToStart", {})]),
    ("无人机，找一找数字6在哪里", [("uav", "searchNum", {"number": 6})]),
    ("Drone, come back to where you took off from.", [("uav", "returnToStart", {})]),
])
def test_paraphrases_and_fast_typing(parser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize("command", ["wheres the car??", "go up 5 m"])
def test_no_motion_for_questions_about_robots_or_relative_climbs(parser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


@pytest.mark.parametrize("command", ["goToPoint x=3", "goToNum", "ugv goPosition y=4"])
def test_a_task_code_without_its_parameters_is_refused(parser, command: str) -> None:
    with pytest.raises(RefusalError, match="needs its parameters|one coordinate only"):
        parser.parse(command)


@pytest.mark.parametrize(("command", "expected"), [
    ('{"robot": "uav", "task": "takeoff", "params": {"altitude": 3}}',
     [("uav", "takeoff", {"altitude": 3})]),
    ("uav hold seconds=5", [("uav", "hold", {"seconds": 5.0})]),
    ("1) uav takeoff altitude=4 2) uav goToPoint x=2 y=3 3) uav land",
     [("uav", "takeoff", {"altitude": 4.0}), ("uav", "goToPoint", {"x": 2.0, "y": 3.0}),
      ("uav", "land", {})]),
    ("Kindly do the needful and take off the drone.", [("uav", "takeoff", {})]),
    ("Car go where drone is lah.", [("ugv", "goToUavLoc", {})]),
    ("Please revert the car to the start position.", [("ugv", "returnToStart", {})]),
    ("Rover, stand by for thirty seconds.", [("ugv", "hold", {"seconds": 30.0})]),
    ("Drone go number 3 can?", [("uav", "searchNum", {"number": 3})]),
    ("Drone, head three metres east and five metres north of the centre.",
     [("uav", "goToPoint", {"x": 3.0, "y": 5.0})]),
    ("Gonnae send the rover doon tae number 7?", [("ugv", "goToNum", {"number": 7})]),
])
def test_task_codes_and_other_englishes(parser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize(("command", "expected"), [
    ("wher is number 2? drone go look", [("uav", "searchNum", {"number": 2})]),
    ("I want to get copetr in the air, after that UAV go the spot x=6.5 y=negative eight now",
     [("uav", "takeoff", {}), ("uav", "goToPoint", {"x": 6.5, "y": -8.0})]),
    ("ugv stop and wait for half a minute", [("ugv", "hold", {"seconds": 30.0})]),
    ("让小车去(8, -1)这个位置", [("ugv", "goPosition", {"x": 8.0, "y": -1.0})]),
])
def test_demo_day_visitors(parser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


def test_no_flight_to_a_place_outside_the_arena(parser: SemanticParser) -> None:
    with pytest.raises(RefusalError):
        parser.parse("fly to the moon")


@pytest.mark.parametrize(("command", "expected"), [
    ("Drone to 3, 4. No, 4, 3.", [("uav", "goToPoint", {"x": 4.0, "y": 3.0})]),
    ("Take off to five metres. No, three. Three metres.", [("uav", "takeoff", {"altitude": 3.0})]),
    ("Car, go to number 5. No wait, number 2.", [("ugv", "goToNum", {"number": 2})]),
    ("Fly to 1, 1, no, 1, -1, then land.", [("uav", "goToPoint", {"x": 1.0, "y": -1.0}),
                                            ("uav", "land", {})]),
    ("Drone go to 3, 3... cancel that, just land.", [("uav", "land", {})]),
])
def test_a_correction_replaces_what_it_corrects(parser: SemanticParser, command: str,
                                                expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize("command", [
    "fly the drone to (4, 5)... no wait, cancel that",
    "Rover to plate 6. Wait, cancel that, don't send it.",
    "Drone take off and search for number 4. Actually, cancel that, do nothing.",
])
def test_a_take_back_with_nothing_to_do_after_it_refuses(parser: SemanticParser,
                                                         command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


@pytest.mark.parametrize(("command", "expected"), [
    ("Range is hot, quadcopter launch to 6 meters.", [("uav", "takeoff", {"altitude": 6.0})]),
    ("Rover, back off to -5, 0, someone is walking near you.",
     [("ugv", "goPosition", {"x": -5.0, "y": 0.0})]),
    ("Battery alarm! Bring it down right where it is, land.", [("uav", "land", {})]),
    ("Surveyor here, I need the drone over control point (-7.5, 4).",
     [("uav", "goToPoint", {"x": -7.5, "y": 4.0})]),
])
def test_how_things_stand_is_no_order(parser: SemanticParser, command: str,
                                      expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize("command", ["drone fly to 3 3, wrap it up",
                                     "Fly the drone to 5, -5, keep it low."])
def test_an_unknown_imperative_is_no_remark(parser: SemanticParser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


@pytest.mark.parametrize(("command", "expected"), [
    ("Person in the arena! Drone, land immediately.", [("uav", "land", {})]),
    ("Drone stays put. Rover, drive to landmark 8.", [("ugv", "goToNum", {"number": 8})]),
    ("Ground robot, move to (-8, 3). The drone stays on the ground.",
     [("ugv", "goPosition", {"x": -8.0, "y": 3.0})]),
    ("Abort the search and bring the drone back home.", [("uav", "returnToStart", {})]),
    ("Rover, pause for 8 seconds, let the marshal walk past.", [("ugv", "hold", {"seconds": 8.0})]),
    ("Victim reported near marker 3. Have the drone locate it, then send the rover there.",
     [("uav", "searchNum", {"number": 3}), ("ugv", "goToNum", {"number": 3})]),
])
def test_circumstances_stays_and_sightings(parser: SemanticParser, command: str,
                                           expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize("command", [
    "There's a person standing near 3, 3.",  # flew there once people were no agents
    "Imagine the drone had taken off to 5 m: would it have seen the number 2?",  # took off
    "the person walks to 3 3",
    "drone stays put",  # for how long?
])
def test_people_suppositions_and_stays_alone_refuse(parser: SemanticParser,
                                                    command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)
