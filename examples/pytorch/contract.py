"""The contract file of a TorchScript estimator for set-inspector's torch kind (docs/python.md).

observation_names() lists o's 47 values in o's order; write_contract() writes MODULE.contract.json
beside MODULE.pt.
"""
import json
from pathlib import Path

LEGS = ("FR", "FL", "RR", "RL")
JOINTS = ("abad", "hip", "knee")


def observation_names():
    names = [f"omega_{a}" for a in "xyz"] + [f"gravity_{a}" for a in "xyz"]
    for quantity in ("q", "qd"):
        names += [f"{quantity}_{leg}_{joint}" for leg in LEGS for joint in JOINTS]
    names += [f"foot_{leg}_{a}" for leg in LEGS for a in "xyz"]
    names += [f"cmd_{c}" for c in ("vx", "vy", "yaw_rate", "jump_height", "jump")]
    assert len(names) == 47
    return names


def write_contract(module_path, inputs, context, feedback, input_mean=None, input_std=None, output_mean=None,
                   output_std=None, outputs=("h", "vx", "vy", "vz")):
    contract = {"format": "set-inspector torch contract 1", "inputs": list(inputs), "context": int(context),
                "feedback": bool(feedback), "outputs": list(outputs),
                "units": {"h": "m", "vx": "m/s", "vy": "m/s", "vz": "m/s"}, "frame": "trunk"}
    for key, values in (("input_mean", input_mean), ("input_std", input_std), ("output_mean", output_mean),
                        ("output_std", output_std)):
        if values is not None:
            contract[key] = [float(v) for v in values]
    path = Path(module_path).with_suffix(".contract.json")
    path.write_text(json.dumps(contract, indent=1) + "\n")
    return path
