import pytest

SHORT_RULES = (
    "You turn robot commands into JSON task codes. Robots: uav (tasks takeoff, goToPoint x y, "
    "searchNum number) and ugv (tasks goPosition x y, goToUavLoc, goToNum number). Reply "
    'like {"tasks": [{"robot": "uav", "task": "searchNum", "params": {"number": 3}}]}.'
)


@pytest.fixture(scope="session", autouse=True)
def _cache_dir(tmp_path_factory):
    """Keep the local backend's prefix-cache files out of the home directory."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("MULTIBOT_CACHE_DIR", str(tmp_path_factory.mktemp("multibot-cache")))
        yield


@pytest.fixture(scope="session")
def short_rules():
    """A short system text: the tests check the plumbing, not the model's accuracy, and a
    short prompt keeps a CPU-only run fast."""
    return SHORT_RULES
