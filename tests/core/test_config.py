import pytest

from multibot.core.config import DEFAULT_BACKEND, load_config
from multibot.domain.errors import ConfigError


def test_defaults_without_file_or_environment(tmp_path):
    cfg = load_config(env={"HOME": str(tmp_path)})
    assert cfg.backend == DEFAULT_BACKEND == "tuned"
    assert cfg.openai.timeout == 15.0 and cfg.local.n_threads is None


def test_the_local_backend_keeps_its_own_defaults(tmp_path):
    """Settings not given stay out of the options, so the fine-tuned local model runs with its
    own defaults (one thread, no closing prior), not those of the rule-text prompt."""
    opts = load_config(env={"HOME": str(tmp_path)}).backend_options("local")
    assert not {"n_threads", "n_ctx", "max_tokens", "close_bias"} & set(opts)


def test_environment_over_file_over_defaults(tmp_path):
    home = tmp_path / "home"
    (home / ".config" / "multibot").mkdir(parents=True)
    (home / ".config" / "multibot" / "config.yaml").write_text(
        "backend: similarity\nopenai: {model: from-file, timeout: 3}\n")
    env = {"HOME": str(home)}
    cfg = load_config(env=env)
    assert cfg.backend == "similarity" and cfg.openai.model == "from-file"
    env |= {"MULTIBOT_BACKEND": "openai", "MULTIBOT_OPENAI_MODEL": "m",
            "MULTIBOT_OPENAI_BASE_URL": "http://127.0.0.1:1/v1", "OPENAI_API_KEY": "k"}
    cfg = load_config(env=env)
    assert (cfg.backend, cfg.openai.model, cfg.openai.base_url, cfg.openai.api_key) == (
        "openai", "m", "http://127.0.0.1:1/v1", "k")
    assert cfg.openai.timeout == 3  # kept from the file
    assert load_config(env=env, backend="local").backend == "local"  # the command line wins
    opts = cfg.backend_options("openai")
    assert opts["model"] == "m" and opts["timeout"] == 3 and "base_url" in opts


def test_explicit_file_and_env_file(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_text("local: {model_path: /m.gguf}\nbackends: {tuned: {k: 1}}\n")
    assert load_config(f, env={}).backend_options("local")["model_path"] == "/m.gguf"
    assert load_config(env={"MULTIBOT_CONFIG": str(f)}).backend_options("tuned") == {"k": 1}


@pytest.mark.parametrize(("text", "match"), [
    ("backend: [1]", "backend"),
    ("openai: {timeout: -1}", "openai.timeout"),
    ("opneai: {}", "opneai"),
    ("- a list", "mapping"),
    ("a: [unclosed", "cannot read"),
])
def test_bad_files_name_the_field(tmp_path, text, match):
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    with pytest.raises(ConfigError, match=match):
        load_config(f, env={})
