#!/usr/bin/python3
"""SET written again in PyTorch, loading our safetensors as they are: the reference check of
tests/estimator/test_torch_reference.cpp (outputs within 1e-4 of the largest output).

  torch_reference.py forward WEIGHTS OBS.npy PRIV.npy STEPS OUT.npy
      OBS (B n, obs_dim) and PRIV (B n, priv_dim), normalized, B windows of STEPS steps each;
      writes the predictions at the o_t tokens, (B n, priv_dim), float32; a SET without feedback
      reads no PRIV.
  torch_reference.py bench WEIGHTS [--repetitions R]
      one JSON line: the BLAS library loaded, the median ms of one inference tick (a full window,
      one sequence, no grad) at 1 and 2 threads, and training sequences/s (forward + backward +
      clipping + AdamW) at batch 64 and 256, 1 and 2 threads. OpenBLAS's own threads come from
      OPENBLAS_NUM_THREADS, read at start-up: bench_set_torch runs this once per value.

Run with Debian's /usr/bin/python3 and python3-torch. Nothing from our C++ is imported: the model
below follows the paper's description and the tensor names in the file.
"""
import json
import statistics
import struct
import sys
import time

import numpy as np
import torch
from torch import nn


def read_safetensors(path):
    with open(path, "rb") as f:
        (size,) = struct.unpack("<Q", f.read(8))
        header = json.loads(f.read(size))
        data = f.read()
    meta = header.pop("__metadata__", {})
    tensors = {}
    for name, t in header.items():
        if t["dtype"] != "F32":
            raise ValueError(f"{path}: {name} is {t['dtype']}, expected F32")
        begin, end = t["data_offsets"]
        tensors[name] = torch.from_numpy(np.frombuffer(data[begin:end], dtype="<f4").reshape(t["shape"]).copy())
    return tensors, meta


class Block(nn.Module):
    def __init__(self, d, heads):
        super().__init__()
        self.heads = heads
        self.ln_1 = nn.LayerNorm(d)
        self.attn = nn.Module()
        self.attn.c_attn = nn.Linear(d, 3 * d)
        self.attn.c_proj = nn.Linear(d, d)
        self.ln_2 = nn.LayerNorm(d)
        self.mlp = nn.Module()
        self.mlp.c_fc = nn.Linear(d, 4 * d)
        self.mlp.c_proj = nn.Linear(4 * d, d)

    def forward(self, x):
        b, t, d = x.shape
        q, k, v = self.attn.c_attn(self.ln_1(x)).split(d, dim=2)
        shape = (b, t, self.heads, d // self.heads)
        q, k, v = q.view(shape).transpose(1, 2), k.view(shape).transpose(1, 2), v.view(shape).transpose(1, 2)
        att = (q @ k.transpose(-2, -1)) / (d // self.heads) ** 0.5
        mask = torch.ones(t, t, dtype=torch.bool).tril()
        att = att.masked_fill(~mask, float("-inf")).softmax(dim=-1)
        y = (att @ v).transpose(1, 2).reshape(b, t, d)
        x = x + self.attn.c_proj(y)
        return x + self.mlp.c_proj(nn.functional.gelu(self.mlp.c_fc(self.ln_2(x)), approximate="tanh"))


def add_layers(model, config):
    """The layers every SET has, named as in the weight file: the o embedding, the step embedding,
    the embedding LayerNorm, the blocks, the final LayerNorm and the head."""
    d = config["d_model"]
    model.embed_obs = nn.Linear(config["obs_dim"], d)
    model.embed_step = nn.Embedding(config["context"], d)
    model.embed_ln = nn.LayerNorm(d)
    model.blocks = nn.ModuleList(Block(d, config["heads"]) for _ in range(config["blocks"]))
    model.ln_f = nn.LayerNorm(d)
    model.head = nn.Linear(d, config["priv_dim"])


class Set(nn.Module):
    """Tokens (o_1, o'_1, ..., o_n, o'_n), a step embedding on both tokens of a step, LayerNorm,
    GPT blocks under a causal mask, o'_t read at the o_t token."""

    def __init__(self, config):
        super().__init__()
        add_layers(self, config)
        self.embed_priv = nn.Linear(config["priv_dim"], config["d_model"])

    def forward(self, obs, priv):
        b, n, _ = obs.shape
        step = self.embed_step(torch.arange(n))
        tokens = torch.stack((self.embed_obs(obs) + step, self.embed_priv(priv) + step), dim=2)
        x = self.embed_ln(tokens.reshape(b, 2 * n, -1))
        for block in self.blocks:
            x = block(x)
        return self.head(self.ln_f(x[:, 0::2]))


class SetOnObservations(nn.Module):
    """SET without fed-back o' (the config's "feedback": false): tokens (o_1, ..., o_n), each with
    its step embedding, LayerNorm, the same GPT blocks, o'_t read at every o_t token."""

    def __init__(self, config):
        super().__init__()
        add_layers(self, config)

    def forward(self, obs):
        x = self.embed_ln(self.embed_obs(obs) + self.embed_step(torch.arange(obs.shape[1])))
        for block in self.blocks:
            x = block(x)
        return self.head(self.ln_f(x))


def feeds_back(config):
    return config.get("feedback", True)


def load_model(path):
    tensors, meta = read_safetensors(path)
    config = json.loads(meta["config"])
    model = Set(config) if feeds_back(config) else SetOnObservations(config)
    model.load_state_dict(tensors, strict=True)
    return model.eval()


def forward(weights, obs_file, priv_file, steps, out_file):
    torch.set_num_threads(1)
    model = load_model(weights)
    obs, priv = (torch.from_numpy(np.load(f).astype(np.float32)) for f in (obs_file, priv_file))
    n = int(steps)
    windows = (obs.reshape(-1, n, obs.shape[1]),)
    if isinstance(model, Set):
        windows += (priv.reshape(-1, n, priv.shape[1]),)  # PRIV is not read without feedback
    with torch.no_grad():
        out = model(*windows)
    np.save(out_file, out.reshape(-1, out.shape[2]).numpy().astype(np.float32))


def loaded_blas():
    """The BLAS library this process has mapped (torch resolves it through Debian's alternatives)."""
    with open("/proc/self/maps") as maps:
        paths = {line.split()[-1] for line in maps if "blas" in line.lower() and "/" in line}
    return sorted(paths)


def bench(weights, repetitions):
    model = load_model(weights)
    config = json.loads(read_safetensors(weights)[1]["config"])
    h, od, pd = config["context"], config["obs_dim"], config["priv_dim"]
    gen = torch.Generator().manual_seed(1)
    obs, priv = torch.randn(1, h, od, generator=gen), torch.randn(1, h, pd, generator=gen)
    inputs = (obs, priv) if feeds_back(config) else (obs,)
    result = {"torch": torch.__version__, "repetitions": repetitions, "tick_ms": {}, "train": []}
    for threads in (1, 2):
        torch.set_num_threads(threads)
        ticks = []
        with torch.no_grad():
            for _ in range(20):
                model(*inputs)
            for _ in range(repetitions):
                start = time.perf_counter()
                for _ in range(200):
                    model(*inputs)
                ticks.append((time.perf_counter() - start) / 200 * 1e3)
        result["tick_ms"][str(threads)] = statistics.median(ticks)
    model.train()
    optimizer = torch.optim.AdamW(model.parameters(), lr=6e-4, betas=(0.9, 0.95), weight_decay=0.1)
    for batch_size in (64, 256):
        batch = tuple(torch.randn(batch_size, h, d, generator=gen) for d in (od, pd, pd))
        batch_inputs = batch[:2] if feeds_back(config) else batch[:1]
        steps = max(2, 2560 // batch_size)
        for threads in (1, 2):
            torch.set_num_threads(threads)
            rates = []
            for r in range(repetitions + 1):
                start = time.perf_counter()
                for _ in range(steps):
                    optimizer.zero_grad()
                    loss = ((model(*batch_inputs) - batch[2]) ** 2).sum()
                    loss.backward()
                    nn.utils.clip_grad_norm_(model.parameters(), 1.0)
                    optimizer.step()
                if r > 0:  # the first round warms up
                    rates.append(batch_size * steps / (time.perf_counter() - start))
            result["train"].append({"batch": batch_size, "threads": threads, "sequences_per_s": statistics.median(rates)})
    result["blas"] = loaded_blas()  # after the products ran: the library they used is mapped
    print(json.dumps(result))


def main(argv):
    if len(argv) == 7 and argv[1] == "forward":
        forward(*argv[2:])
    elif len(argv) in (3, 5) and argv[1] == "bench":
        bench(argv[2], int(argv[4]) if len(argv) == 5 else 5)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
