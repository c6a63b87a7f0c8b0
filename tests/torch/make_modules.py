#!/usr/bin/python3
"""Writes the TorchScript modules and contracts that tests/torch/torch_estimator_test.cpp loads.

  make_modules.py DIR

Each module is tiny and does something the test can predict exactly; the broken ones each break
one field of the contract. Run with Debian's /usr/bin/python3 and python3-torch.
"""
import json
import sys
from pathlib import Path

import torch
from torch import nn

INPUTS = ["omega_x", "omega_y", "omega_z", "gravity_z"]


class Echo(nn.Module):
    """The last tick's inputs as the four outputs."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x[:, -1, :]


class WindowSum(nn.Module):
    """The window's inputs summed over its ticks, at every tick: (1, T, 4)."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x.cumsum(dim=1)


class Feedback(nn.Module):
    """One more than the sum of its own outputs fed back over the window."""

    def forward(self, x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        return y.sum(dim=1) + 1.0 + 0.0 * x[:, -1, :]


class Linear5(nn.Module):
    """Reads five input columns."""

    def __init__(self):
        super().__init__()
        self.linear = nn.Linear(5, 4)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.linear(x[:, -1, :])


class ThreeOutputs(nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x[:, -1, :3]


class NotFinite(nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x[:, -1, :] / 0.0


def contract(**changes):
    c = {"format": "set-inspector torch contract 1", "inputs": INPUTS, "context": 3, "feedback": False,
         "outputs": ["h", "vx", "vy", "vz"], "units": {"h": "m", "vx": "m/s", "vy": "m/s", "vz": "m/s"},
         "frame": "trunk"}
    c.update(changes)
    return c


def write(out, name, module, **changes):
    torch.jit.script(module).save(str(out / f"{name}.pt"))
    (out / f"{name}.contract.json").write_text(json.dumps(contract(**changes), indent=2))


def main():
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    write(out, "echo", Echo())
    write(out, "echo_normalized", Echo(), outputs=["vx", "h", "vy", "vz"], input_mean=[1, 2, 3, 4],
          input_std=[2, 2, 2, 2], output_mean=[0.5, 0, 0, 0], output_std=[10, 1, 1, 1])
    write(out, "window_sum", WindowSum())
    write(out, "feedback", Feedback(), feedback=True)
    write(out, "feedback_arity", Echo(), feedback=True)
    write(out, "wrong_width", Linear5())
    write(out, "three_outputs", ThreeOutputs())
    write(out, "not_finite", NotFinite())
    write(out, "unknown_input", Echo(), inputs=["omega_x", "omega_y", "omega_z", "gravity_w"])
    write(out, "missing_output", Echo(), outputs=["h", "vx", "vy"])
    write(out, "wrong_unit", Echo(), units={"h": "cm", "vx": "m/s", "vy": "m/s", "vz": "m/s"})
    write(out, "unknown_key", Echo(), colour="blue")
    torch.jit.script(Echo()).save(str(out / "no_contract.pt"))
    (out / "not_a_module.pt").write_bytes(b"this is not a TorchScript archive")
    (out / "not_a_module.contract.json").write_text(json.dumps(contract()))


if __name__ == "__main__":
    main()
