#!/usr/bin/python3
"""Exports one of the project's SET weight files as a TorchScript module for the torch kind.

  export_set.py WEIGHTS.safetensors OUT.pt

The model is tests/estimator/torch_reference.py's (SET written again in PyTorch), loaded from the
safetensors file as it is. The module reads the window of normalized o (x, (1, T, 47)) and SET's
own past outputs (y, (1, T, 4), normalized o'), builds the tokens (o_1, o'_1, ..., o_T) and returns
the prediction at the o_T token; a SET without feedback (its config's "feedback": false) reads x
alone, tokens (o_1, ..., o_T), and its contract says feedback false. The contract carries SET's
normalization. Run beside the C++ SET:
  set-inspector eval --scenario walk --estimators truth,set:all,torch:OUT.pt
"""
import json
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "estimator"))
from torch_reference import feeds_back, load_model, read_safetensors  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from contract import observation_names, write_contract  # noqa: E402


class SetForTheLoop(torch.nn.Module):
    def __init__(self, model):
        super().__init__()
        self.model = model

    def forward(self, x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        return self.model(x, y)[:, -1, :]


class SetOnObservationsForTheLoop(torch.nn.Module):
    def __init__(self, model):
        super().__init__()
        self.model = model

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.model(x)[:, -1, :]


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    weights, out = argv[1], Path(argv[2])
    _, meta = read_safetensors(weights)
    config, norm = json.loads(meta["config"]), json.loads(meta["normalization"])
    if norm.get("ignored_obs"):
        sys.exit(f"{weights}: a SET that ignores inputs {norm['ignored_obs']} has no contract of this form")
    feedback = feeds_back(config)
    loop = SetForTheLoop if feedback else SetOnObservationsForTheLoop
    module = torch.jit.script(loop(load_model(weights)))
    out.parent.mkdir(parents=True, exist_ok=True)
    module.save(str(out))
    contract = write_contract(out, observation_names(), config["context"], feedback, norm["obs_mean"],
                              norm["obs_std"], norm["priv_mean"], norm["priv_std"])
    print(f"wrote {out} and {contract}")


if __name__ == "__main__":
    main(sys.argv)
