"""Checkpoints: the policy alone (evaluation, no Hydra needed) and the full training state.

Both are written atomically (to a temporary file, then renamed) and read with
`torch.load(weights_only=True)`, which cannot execute code.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch
from tensordict.nn import TensorDictModule

from fishrl.agents.networks import PolicySpec, fish_core, make_actor, render_settings
from fishrl.errors import CheckpointError
from fishrl.run.files import atomic_write

POLICY_FORMAT = "fishrl-policy-v2"
STATE_FORMAT = "fishrl-training-state-v2"
EARLIER = {  # the formats an earlier fishrl wrote, and what to do with a file of one
    "fishrl-policy-v1": "rewrite it in today's format with `python tools/upgrade_runs.py <its folder>`",
    "fishrl-training-state-v1": "resume it with fishrl 0.1.0, or start the run again (its policies can be upgraded)",
    "fishrl-distill-state-v1": "resume it with fishrl 0.1.0, or start the run again (its policies can be upgraded)",
}


def atomic_save(obj: Any, path: str | Path) -> Path:
    """`torch.save(obj)` to `path`, whole or not at all (`fishrl.run.files.atomic_write`)."""
    return atomic_write(path, lambda f: torch.save(obj, f))


def safe_load(path: str | Path, expected_format: str, mmap: bool = False) -> dict:
    """The checkpoint at `path`, checked to be a tensors-only `expected_format` file. `mmap`: its
    tensors stay pages of the file (what a replay buffer's restore copies from, so a resume does
    not hold the buffer twice in RAM)."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist; give the path of a {expected_format} file.")
    try:
        data = torch.load(path, map_location="cpu", weights_only=True, mmap=mmap)
    except Exception as err:  # noqa: BLE001 - any unpickling failure means a bad file
        # torch's message ends in advice to retry with weights_only=False, i.e. to run the file's code
        reason = next((line for line in str(err).splitlines() if line.strip()), type(err).__name__)
        if "weights_only" in reason:
            reason = "not a torch file of tensors and plain data; anything else is never unpickled"
        raise CheckpointError(  # no advice to delete: the path may be any file (a run's metrics.csv)
            f"checkpoint {path} is corrupt or partial, or not a checkpoint ({type(err).__name__}: {reason}); it "
            f"was not loaded. Give the path of a {expected_format} file."
        ) from err
    if not isinstance(data, dict) or data.get("format") != expected_format:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        if found in EARLIER:
            raise CheckpointError(
                f"{path} was written by an earlier fishrl ({found}, not {expected_format}): {EARLIER[found]}."
            )
        raise CheckpointError(f"{path} is not a {expected_format} checkpoint (found {found!r}).")
    return data


def save_policy(path: str | Path, actor: TensorDictModule, spec: PolicySpec, meta: dict | None = None) -> Path:
    return atomic_save(
        {"format": POLICY_FORMAT, "spec": spec.to_dict(), "state_dict": actor.module.state_dict(), "meta": meta or {}},
        path,
    )


def validated_path(ckpt_dir: str | Path, frames: int) -> Path:
    """Where validation.keep_each keeps the actor validated at `frames` (zero-padded: listed in order)."""
    return Path(ckpt_dir) / "validated" / f"policy_{frames:09d}.pt"


def load_policy(path: str | Path) -> tuple[TensorDictModule, PolicySpec, dict]:
    """Rebuild the actor from a policy checkpoint: `(actor, spec, meta)`."""
    data = safe_load(path, POLICY_FORMAT)
    try:
        spec = PolicySpec.from_dict(data["spec"])
        weights = dict(data["state_dict"])
        widest = max((max(v.shape, default=1) for v in weights.values() if isinstance(v, torch.Tensor)), default=0)
        declared = max([*spec.actor.hidden, spec.actor.conv_channels])
    except (KeyError, TypeError, AttributeError, ValueError, IndexError) as err:
        raise CheckpointError(
            f"{path} has the policy format tag but not a policy's contents ({type(err).__name__}: {err})."
        ) from err
    if declared > widest:  # a layer of width h has an (h, .) weight: e.g. a 9.5 KB file declaring
        raise CheckpointError(  # hidden=[70000, 70000] is refused before it allocates 19.6 GB
            f"{path}: its spec declares a layer of width {declared:,} but its widest weight has {widest:,} "
            "rows; the spec does not describe these weights."
        )
    actor = make_actor(spec)
    try:
        actor.module.load_state_dict(weights)
    except RuntimeError as err:
        raise CheckpointError(f"{path}: weights do not fit the saved architecture ({err}).") from err
    actor.eval()
    return actor, spec, data.get("meta", {})


def check_policy_fits(spec: PolicySpec, env, path: str | Path = "") -> None:
    """Refuse a policy trained for another observation than `env` gives (obs mode, image size,
    vector length), read from the env's observation spec."""
    obs = env.observation_spec
    vector_dim = obs["observation"].shape[-1]
    image_size = obs["pixels"].shape[-1] if "pixels" in obs.keys() else None
    if spec.vector_dim != vector_dim or spec.image_size != image_size:
        same_kind = (spec.image_size is None) == (image_size is None) and spec.vector_dim == vector_dim
        fix = f"obs.size={spec.image_size}" if same_kind else f"obs={spec.obs_mode}"
        raise CheckpointError(
            f"policy {path} was trained with obs={spec.obs_mode} (vector {spec.vector_dim}, image "
            f"{spec.image_size}) but this env gives vector {vector_dim}, image {image_size}; "
            f"evaluate it with {fix}."
        )
    core = fish_core(env)
    if spec.render is None or core is None:  # obs=state, or an env that is not a fish's
        return
    drawn = render_settings(core.obs_cfg)
    for key in ("rho", "shape", "camera"):  # the filler may differ: both fill the same outline
        trained, given = spec.render.get(key), drawn.get(key)  # "camera": obs=camera's only
        if trained != given:
            raise CheckpointError(
                f"policy {path} was trained on images with obs.{key}={trained} but this env draws "
                f"obs.{key}={given}; evaluate it with the checkpoint's obs.{key} (fishrl-eval does so by itself)."
            )
