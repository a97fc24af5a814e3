"""The shared landmark library."""

import threading

import pytest

from multibot.domain.landmarks import LandmarkLibrary


def test_add_get_and_merge_weighted():
    lib = LandmarkLibrary()
    assert lib.get(4) is None and 4 not in lib
    lib.add(4, 1.0, 2.0, "uav", weight=1.0)
    m = lib.add(4, 2.0, 4.0, "uav", weight=3.0)
    assert m.sightings == 2
    assert m.x == pytest.approx(1.75) and m.y == pytest.approx(3.5)
    assert lib.get(4) == m and 4 in lib
    r = lib.add(4, 0.0, 0.0, "operator", replace=True)
    assert (r.x, r.y, r.sightings, r.source) == (0.0, 0.0, 1, "operator")


@pytest.mark.parametrize("number", [0, 10, 2.5, -1])
def test_only_digits_are_stored(number):
    with pytest.raises(ValueError, match="digit"):
        LandmarkLibrary().add(number, 0.0, 0.0, "uav")


def test_all_is_sorted_and_callback_sees_changes():
    seen = []
    lib = LandmarkLibrary(on_change=seen.append)
    lib.add(7, 1, 1, "uav")
    lib.add(2, 3, 3, "uav")
    assert [m.number for m in lib.all()] == [2, 7]
    assert [m.number for m in seen] == [7, 2]
    assert set(lib.to_dict()) == {"2", "7"}


def test_concurrent_sightings_are_all_counted():
    lib = LandmarkLibrary()

    def worker():
        for _ in range(500):
            lib.add(5, 1.0, 1.0, "uav")

    threads = [threading.Thread(target=worker) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert lib.get(5).sightings == 2000


def test_remove_forgets_a_landmark():
    lib = LandmarkLibrary()
    lib.add(3, 1.0, 1.0, "uav")
    assert lib.remove(3).number == 3
    assert lib.get(3) is None and lib.remove(3) is None
