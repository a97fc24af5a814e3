"""A trained LoRA adapter (peft, transformers names) as a llama.cpp GGUF adapter file.

The layout is that of llama.cpp's ``convert_lora_to_gguf.py``: ``general.type = adapter``,
``adapter.type = lora``, ``adapter.lora.alpha``, and for each adapted weight
``blk.N.<tensor>.weight.lora_a`` (rank x in) and ``.lora_b`` (out x rank); llama.cpp scales the
product by alpha / rank, as peft does. llama.cpp's HF -> GGUF converter permutes the rows of the
q and k projections (rotary halves interleaved per head; transformers' GGUF loader undoes it),
so ``lora_b`` of q and k gets the same permutation (``permute_rows``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

# transformers module names -> llama.cpp tensor names (Llama architecture)
TENSOR_NAMES = {
    "self_attn.q_proj": "attn_q", "self_attn.k_proj": "attn_k", "self_attn.v_proj": "attn_v",
    "self_attn.o_proj": "attn_output", "mlp.gate_proj": "ffn_gate", "mlp.up_proj": "ffn_up",
    "mlp.down_proj": "ffn_down",
}


def permute_rows(weights: np.ndarray, n_head: int) -> np.ndarray:
    """The row order llama.cpp's converter gives a q/k projection (``LlamaModel.permute``)."""
    rows = weights.shape[0]
    return (weights.reshape(n_head, 2, rows // n_head // 2, *weights.shape[1:])
            .swapaxes(1, 2).reshape(weights.shape))


def gguf_tensors(lora: dict[str, tuple[np.ndarray, np.ndarray]], n_head: int,
                 n_head_kv: int) -> dict[str, np.ndarray]:
    """``{"model.layers.N.self_attn.q_proj": (A, B), ...}`` -> GGUF tensor name -> array."""
    out: dict[str, np.ndarray] = {}
    for module, (a, b) in lora.items():
        parts = module.split(".")
        layer = int(parts[parts.index("layers") + 1])
        key = ".".join(parts[parts.index("layers") + 2:])
        name = f"blk.{layer}.{TENSOR_NAMES[key]}.weight"
        if key == "self_attn.q_proj":
            b = permute_rows(b, n_head)
        elif key == "self_attn.k_proj":
            b = permute_rows(b, n_head_kv)
        out[name + ".lora_a"] = np.ascontiguousarray(a, dtype=np.float32)
        out[name + ".lora_b"] = np.ascontiguousarray(b, dtype=np.float32)
    return out


def lora_matrices(model: Any) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The (A, B) of each LoRA module of a peft model, by transformers module name."""
    out = {}
    for name, module in model.named_modules():
        if hasattr(module, "lora_A") and "default" in getattr(module, "lora_A", {}):
            a = module.lora_A["default"].weight.detach().cpu().float().numpy()
            b = module.lora_B["default"].weight.detach().cpu().float().numpy()
            out[name.replace("base_model.model.", "")] = (a, b)
    return out


def write_adapter(path: str | Path, lora: dict[str, tuple[np.ndarray, np.ndarray]], *,
                  alpha: float, n_head: int, n_head_kv: int,
                  metadata: dict[str, str] | None = None) -> int:
    """Write the GGUF adapter; returns its size in bytes."""
    import gguf

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = gguf.GGUFWriter(str(path), arch="llama")
    writer.add_type(gguf.GGUFType.ADAPTER)
    writer.add_string(gguf.Keys.Adapter.TYPE, "lora")
    writer.add_float32(gguf.Keys.Adapter.LORA_ALPHA, float(alpha))
    for key, value in (metadata or {}).items():
        writer.add_string(f"multibot.{key}", value)
    for name, array in gguf_tensors(lora, n_head, n_head_kv).items():
        writer.add_tensor(name, array)
    writer.write_header_to_file()
    writer.write_kv_data_to_file()
    writer.write_tensors_to_file()
    writer.close()
    return path.stat().st_size


def unpermute_rows(weights: np.ndarray, n_head: int) -> np.ndarray:
    """The inverse of ``permute_rows``."""
    rows = weights.shape[0]
    return (weights.reshape(n_head, rows // n_head // 2, 2, *weights.shape[1:])
            .swapaxes(1, 2).reshape(weights.shape))


def read_adapter(path: str | Path, n_head: int, n_head_kv: int
                 ) -> tuple[float, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """(alpha, {transformers module name: (A, B)}) of a GGUF adapter written here."""
    import gguf

    reader = gguf.GGUFReader(str(path))
    field = reader.fields[gguf.Keys.Adapter.LORA_ALPHA]
    alpha = float(field.parts[field.data[0]][0])
    by_name = {t.name: np.array(t.data, dtype=np.float32) for t in reader.tensors}
    modules = {v: k for k, v in TENSOR_NAMES.items()}
    out = {}
    for name, a in by_name.items():
        if not name.endswith(".lora_a"):
            continue
        base = name[:-len(".lora_a")]
        _, layer, tensor, _ = base.split(".")
        b = by_name[base + ".lora_b"]
        if tensor == "attn_q":
            b = unpermute_rows(b, n_head)
        elif tensor == "attn_k":
            b = unpermute_rows(b, n_head_kv)
        out[f"model.layers.{layer}.{modules[tensor]}"] = (a, b)
    return alpha, out


def merge_adapter(model: Any, path: str | Path) -> None:
    """Add a GGUF adapter's alpha / rank * B @ A to a transformers Llama model's weights."""
    import torch

    alpha, lora = read_adapter(path, model.config.num_attention_heads,
                               model.config.num_key_value_heads)
    modules = dict(model.named_modules())
    with torch.no_grad():
        for name, (a, b) in lora.items():
            weight = modules[name].weight
            weight += torch.from_numpy(b @ a * (alpha / a.shape[0])).to(weight.dtype)
