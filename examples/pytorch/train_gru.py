#!/usr/bin/python3
"""Trains a small GRU estimator in PyTorch on a dataset that `set-inspector collect` wrote, and
exports it for the torch kind: OUT.pt (TorchScript) and OUT.contract.json.

  train_gru.py DATASET_DIR OUT.pt [--steps N] [--hidden N] [--context N] [--seed N]

The dataset's arrays are read with numpy as they are (obs.npy N x 47, priv.npy N x 4,
episode_start.npy). The GRU reads a window of normalized o and predicts normalized o' at every
tick; the contract carries the normalization. Then, beside SET and the MLP:
  set-inspector eval --scenario walk --estimators truth,set,mlp,torch:OUT.pt
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import torch
from torch import nn

sys.path.insert(0, str(Path(__file__).resolve().parent))
from contract import observation_names, write_contract  # noqa: E402


class GruEstimator(nn.Module):
    def __init__(self, inputs: int, hidden: int):
        super().__init__()
        self.gru = nn.GRU(inputs, hidden, batch_first=True)
        self.head = nn.Linear(hidden, 4)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # (B, T, 47) -> (B, T, 4)
        h, _ = self.gru(x)
        return self.head(h)


def load_dataset(folder):
    folder = Path(folder)
    obs = np.load(folder / "obs.npy", mmap_mode="r")
    priv = np.load(folder / "priv.npy", mmap_mode="r")
    starts = np.load(folder / "episode_start.npy")
    ends = np.append(starts[1:], len(obs))
    return np.asarray(obs, dtype=np.float32), np.asarray(priv, dtype=np.float32), starts, ends


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset")
    parser.add_argument("out")
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--hidden", type=int, default=48)
    parser.add_argument("--context", type=int, default=20)
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    torch.set_num_threads(1)

    obs, priv, starts, ends = load_dataset(args.dataset)
    obs_mean, obs_std = obs.mean(0), obs.std(0)
    obs_std[obs_std < 1e-6] = 1.0  # a constant input (e.g. a command never given) stays 0
    priv_mean, priv_std = priv.mean(0), np.maximum(priv.std(0), 1e-6)
    x_all = torch.from_numpy((obs - obs_mean) / obs_std)
    y_all = torch.from_numpy((priv - priv_mean) / priv_std)
    # Windows of `context` ticks inside one episode (the loop's window grows from 1 at the start).
    valid = np.concatenate([np.arange(s, e - args.context + 1) for s, e in zip(starts, ends) if e - s >= args.context])
    if len(valid) == 0:
        sys.exit(f"{args.dataset}: no episode has {args.context} ticks")
    offsets = torch.arange(args.context)
    model = GruEstimator(obs.shape[1], args.hidden)
    optimizer = torch.optim.Adam(model.parameters(), lr=3e-3)
    for step in range(1, args.steps + 1):
        index = torch.from_numpy(rng.choice(valid, args.batch)).unsqueeze(1) + offsets
        loss = ((model(x_all[index]) - y_all[index]) ** 2).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        if step % max(1, args.steps // 10) == 0 or step == args.steps:
            print(f"step {step}/{args.steps}: loss {loss.item():.4f} (normalized MSE)", flush=True)

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    torch.jit.script(model.eval()).save(str(out))
    contract = write_contract(out, observation_names(), args.context, False, obs_mean, obs_std, priv_mean, priv_std)
    print(f"wrote {out} and {contract}")


if __name__ == "__main__":
    main()
