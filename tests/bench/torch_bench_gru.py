#!/usr/bin/python3
"""Writes the example's GRU (examples/pytorch/train_gru.py's GruEstimator, 47 -> 48 -> 4, its
weights as initialized from seed 1) and its contract for bench_torch_kind: the tick time does not
depend on what the weights learned.

  torch_bench_gru.py OUT.pt
"""
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "pytorch"))
from contract import observation_names, write_contract  # noqa: E402
from train_gru import GruEstimator  # noqa: E402

torch.manual_seed(1)
torch.jit.script(GruEstimator(47, 48).eval()).save(sys.argv[1])
write_contract(sys.argv[1], observation_names(), 20, False)
