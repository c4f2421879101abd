"""tools/wheelhouse.py picks the wheels a machine with its own torch lacks (benchmarks/cuda.sh)."""

from __future__ import annotations

from pathlib import Path

from conftest import load_tool

ROOT = Path(__file__).resolve().parents[1]
wheelhouse = load_tool("wheelhouse")

IMAGE = wheelhouse.read_have(ROOT / "tools" / "cuda_image_packages.txt")


def test_the_gpu_image_lacks_the_rl_and_config_stack_and_has_the_rest():
    wanted = wheelhouse.needed("fishrl", IMAGE, "3.12")
    assert {"torchrl", "tensordict", "hydra-core", "omegaconf", "antlr4-python3-runtime", "gymnasium"} <= set(wanted)
    # the image's own builds serve: torch (CUDA) and everything it pulls in are never fetched
    assert not {"torch", "numpy", "numba", "pandas", "opencv-python-headless", "filelock", "sympy"} & set(wanted)
    assert "fishrl" not in wanted
    assert wanted["torchrl"] == "0.14.1" and wanted["tensordict"] == "0.14.3"  # the versions installed here


def test_markers_are_read_for_the_target_python():
    # tensordict needs orjson only below Python 3.13
    assert "orjson" in wheelhouse.needed("fishrl", IMAGE, "3.12")
    assert "orjson" not in wheelhouse.needed("fishrl", IMAGE, "3.13")


def test_without_torch_on_the_target_its_requirements_are_walked_too():
    wanted = wheelhouse.needed("fishrl", IMAGE - {"torch", "sympy"}, "3.12")
    assert {"torch", "sympy"} <= set(wanted)


def test_have_reads_pip_freeze_and_bare_names(tmp_path):
    have = tmp_path / "have.txt"
    lines = ["# a comment", "NumPy==2.5.2", "torch @ file:///opt/torch.whl", "opencv_python_headless", ""]
    lines.append("hydra-core>=1.3  # pinned")
    have.write_text("\n".join(lines) + "\n")
    assert wheelhouse.read_have(have) == {"numpy", "torch", "opencv-python-headless", "hydra-core"}
