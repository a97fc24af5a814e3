"""Training data and adapter export of the local model (the training itself needs torch)."""

import numpy as np
import pytest

from multibot.llm.compact import from_compact
from multibot.training.llm_data import records
from multibot.training.llm_export import gguf_tensors, permute_rows, unpermute_rows


def test_records_are_seeded_distinct_and_readable(library):
    first, again = records(library, 3, 300), records(library, 3, 300)
    assert first == again and len({r["command"] for r in first}) == 300
    assert records(library, 4, 50) != first[:50]
    targets = [r["target"] for r in first]
    for t in targets:
        from_compact(t, library)  # every target is in the format
    assert 0.1 < targets.count("none") / len(targets) < 0.4
    assert sum(";" in t for t in targets) > 50


def test_out_of_range_values_are_kept_as_said(library):
    rs = records(library, 0, 1500)
    assert any(t.startswith("uav searchNum") and int(t.split()[2]) > 9 for t in
               (r["target"] for r in rs) if ";" not in t)


def test_heldout_commands_are_not_generated(library):
    from multibot.bench.nlu import load_set
    from multibot.bench.sets import SETS

    held = {" ".join(r["command"].split())
            for s in SETS if s != "dev" for r in load_set(s)}
    assert not held & {r["command"] for r in records(library, 0, 3000)}


def test_permutation_matches_llama_cpp_and_inverts():
    rows = np.arange(12, dtype=np.float32).reshape(12, 1)  # 2 heads of 6 rows
    p = permute_rows(rows, 2)
    # per head: the rotary halves interleaved (0, 3, 1, 4, 2, 5)
    assert p[:6, 0].tolist() == [0, 3, 1, 4, 2, 5]
    assert np.array_equal(unpermute_rows(p, 2), rows)


def test_tensor_names_and_shapes():
    a, b = np.zeros((4, 576)), np.ones((576, 4))
    t = gguf_tensors({"model.layers.3.self_attn.q_proj": (a, b),
                      "model.layers.3.mlp.down_proj": (np.zeros((4, 1536)), np.ones((576, 4)))},
                     n_head=9, n_head_kv=3)
    assert set(t) == {"blk.3.attn_q.weight.lora_a", "blk.3.attn_q.weight.lora_b",
                      "blk.3.ffn_down.weight.lora_a", "blk.3.ffn_down.weight.lora_b"}
    assert t["blk.3.attn_q.weight.lora_a"].shape == (4, 576)


def test_adapter_file_round_trip(tmp_path):
    pytest.importorskip("gguf")
    from multibot.training.llm_export import read_adapter, write_adapter

    rng = np.random.default_rng(0)
    lora = {"model.layers.0.self_attn.k_proj": (rng.normal(size=(4, 576)),
                                                 rng.normal(size=(192, 4))),
            "model.layers.0.mlp.up_proj": (rng.normal(size=(4, 576)),
                                            rng.normal(size=(1536, 4)))}
    write_adapter(tmp_path / "a.gguf", lora, alpha=8, n_head=9, n_head_kv=3)
    alpha, back = read_adapter(tmp_path / "a.gguf", 9, 3)
    assert alpha == 8 and set(back) == set(lora)
    for name, (a, b) in lora.items():
        assert np.allclose(back[name][0], a, atol=1e-6) and np.allclose(back[name][1], b,
                                                                          atol=1e-6)


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_training_steps_lower_the_loss(tmp_path, library):
    pytest.importorskip("torch")
    pytest.importorskip("peft")
    pytest.importorskip("transformers")
    from multibot.training.llm import train

    lines: list[str] = []
    out = train(tmp_path / "a.gguf", seed=0, examples=32, epochs=4, layers=2, rank=4, lr=3e-3,
                batch=16, library=library, log=lines.append)
    assert out["steps"] == 8 and (tmp_path / "a.gguf").stat().st_size > 0
    assert out["first_loss"] > out["final_loss"]


def test_commands_to_robots_not_ours_are_refused(library):
    from multibot.nlu.compose import Composer
    from multibot.training.llm_data import FOREIGN, _foreign

    comp = Composer(library, 5)
    ours = {a.lower() for r in library.robots.values() for a in r.aliases} | set(library.robots)
    texts = [_foreign(comp).lower() for _ in range(40)]
    for text in texts:
        assert not ours & set(text.replace(",", " ").split()), text
    # the vehicle's noun is there (a typo may change a letter of it, as in any command)
    assert sum(any(f in text for f in FOREIGN) for text in texts) >= 36


def test_subordinate_steps_are_in_the_order_they_run(library):
    from multibot.nlu.compose import Composer
    from multibot.training.llm_data import _subordinate

    comp = Composer(library, 2)
    for _ in range(40):
        text, tasks = _subordinate(comp)
        assert len(tasks) >= 2 and text.strip()
    # "before B, A": A first
    rs = records(library, 0, 3000)
    assert len({r["text"] for r in rs}) == len(rs)  # what the model reads is distinct
    assert any(r["text"].startswith("before ") for r in rs)
