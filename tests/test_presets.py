"""The presets a user picks (conf/experiment/) and the studies' (conf/experiment/ablations/): what
they compose, and that every shipped run's command names one that composes what it trained with."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import forkcli
import pytest
from conftest import load_tool
from omegaconf import OmegaConf

from fishrl.cli import load_config

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "conf" / "experiment"


def _composed(*overrides: str) -> dict:
    cfg, _ = load_config("train", list(overrides))
    return OmegaConf.to_container(cfg, resolve=False)


def test_an_earlier_preset_name_is_rewritten_to_todays_in_a_command_once():
    """tools/upgrade_runs.py's names: each renamed preset exists under its new name and not its
    old, a sweep's comma list is rewritten name by name, and nothing else that says `experiment`."""
    upgrade = load_tool("upgrade_runs")
    for old, new in upgrade.RENAMED.items():
        assert (EXPERIMENTS / f"{new}.yaml").is_file(), (old, new)
        assert not (EXPERIMENTS / f"{old}.yaml").exists(), f"{old} is both renamed and a preset"
    line = "fishrl-train -m experiment=yaw_hold_l1_stronger,fast_yaw,yaw_hold name=yaw_hold +experiment=paper_yaw"
    assert upgrade.renamed(line) == (
        "fishrl-train -m experiment=hold,fast_yaw,ablations/yaw_hold name=yaw_hold +experiment=paper"
    )
    assert upgrade.renamed("experiment=ablations/yaw_hold distill.experiment=yaw_hold") == (
        "experiment=ablations/yaw_hold distill.experiment=yaw_hold"
    )


def test_every_shipped_run_names_todays_presets(tmp_path):
    """The shipped commands and cards were rewritten once (`upgrade_runs.py docs/runs`); a run
    folder with an earlier name is found, and rewritten in place keeping the rest of its card."""
    upgrade = load_tool("upgrade_runs")
    assert upgrade.upgrade_names(ROOT / "docs" / "runs", check=True) == []
    run = tmp_path / "run"
    run.mkdir()
    card = {"experiment": "yaw_hold_l1_stronger", "overrides": ["experiment=yaw_hold_l1_stronger", "seed=3"]}
    (run / "card.json").write_text(json.dumps(card, indent=2))
    (run / "command.txt").write_text("fishrl-train experiment=yaw_hold_l1_stronger seed=3\n")
    assert upgrade.upgrade_names(run, check=True) == [run / "card.json", run / "command.txt"]
    assert upgrade.upgrade_names(run) == [run / "card.json", run / "command.txt"]
    assert json.loads((run / "card.json").read_text()) == {**card, "overrides": ["experiment=hold", "seed=3"]}
    assert (run / "command.txt").read_text() == "fishrl-train experiment=hold seed=3\n"
    assert upgrade.upgrade_names(run) == []


def test_the_recommended_preset_is_the_hold_study_with_the_weight_8_term():
    """`hold` composes as it did as yaw_hold_l1_stronger: ablations/yaw_hold_l1 with
    reward.heading_abs=8 and the hold validation (the shipped runs' config)."""
    hold = _composed("experiment=hold")
    study = _composed("experiment=ablations/yaw_hold_l1", "reward.heading_abs=8", "validation.score=hold")
    assert hold.pop("name") == "hold" and study.pop("name") == "yaw_hold_l1"
    assert hold == study


def test_the_long_pixel_study_is_the_command_its_shipped_seeds_ran():
    """`ablations/hold_pixels_1m` is hold_pixels with the keys the seeds in docs/runs/pixels_ddpg/
    had on the command line (their cards' overrides), so its header's "the same config" holds."""
    study = _composed("experiment=ablations/hold_pixels_1m")
    card = json.loads((ROOT / "docs/runs/pixels_ddpg/hold_pixels_val72_seed1/card.json").read_text())
    keys = [
        o for o in card["overrides"] if o.split("=")[0] not in ("experiment", "seed", "torch_threads", "progress_bar")
    ]
    ran = _composed("experiment=hold_pixels", *keys, "collector.total_frames=1000000")
    assert study.pop("name") == "hold_pixels_1m" and ran.pop("name") == "hold_pixels"
    assert study == ran


def test_the_fast_pixel_route_is_the_wide_head_over_twenty_rounds():
    """`hold_pixels_distilled` is ablations/hold_pixels_fast_wide over 20 rounds, kept by the
    72-target validation ranked by hold and swing (the earlier seeds in docs/runs/pixels_fast/
    ran without the last three overrides)."""
    route = _composed("experiment=hold_pixels_distilled")
    grid = ("validation.step_deg=5", "validation.offset_deg=2.5", "validation.score=hold_swing")
    ran = _composed("experiment=ablations/hold_pixels_fast_wide", "distill.iterations=20", *grid)
    assert route.pop("name") == "hold_pixels_distilled" and ran.pop("name") == "hold_pixels_fast_wide"
    assert route == ran
    assert route["agent"]["actor"]["hidden"] == [256, 256] and route["obs"]["mode"] == "pixels"


def test_the_image_agent_with_fast_hold_teachers_is_the_command_its_shipped_seeds_ran():
    """`agent_pixels_hold_fast` is agent_pixels with the keys its five shipped seeds had on the
    command line; each seed's hold teacher is hold_fast's of that seed, or where that one is over
    sweeps/hold_margin.py's ceilings a retrain at seed + 100, + 200, ..., given on the command line."""
    cards = sorted((ROOT / "docs" / "runs" / "agent").glob("agent_pixels_hold_fast_seed*/card.json"))
    assert len(cards) == 5
    for card_path in cards:
        card = json.loads(card_path.read_text())
        seed, keys = card["seed"], [o for o in card["overrides"] if not o.startswith(("experiment=", *RUN_ONLY))]
        ran = _composed("experiment=agent_pixels", f"seed={seed}", *keys)
        retrains = {
            f"distill.hold_teacher=docs/runs/hold_fast/hold_fast_seed{seed + k}/checkpoints/policy_best.pt"
            for k in range(100, 1000, 100)
        }
        preset = _composed("experiment=agent_pixels_hold_fast", f"seed={seed}", *[k for k in keys if k in retrains])
        preset["distill"]["hold_teacher"] = preset["distill"]["hold_teacher"].replace("${seed}", str(seed))
        assert ran.pop("name") == "agent_pixels" and preset.pop("name") == "agent_pixels_hold_fast"
        assert preset == ran, card_path


def _differences(saved, now, path: str = "") -> list[str]:
    """Where `now` differs from `saved` on `saved`'s keys (keys added since are not differences)."""
    if isinstance(saved, dict) and isinstance(now, dict):
        return [d for k in saved for d in _differences(saved[k], now.get(k, "<missing>"), f"{path}.{k}")]
    return [] if saved == now else [f"{path}: {saved!r} then, {now!r} now"]


RUN_ONLY = ("seed=", "hydra.", "progress_bar=", "resume=", "torch_threads=", "logger.", "validation.interval")


@pytest.mark.slow
def test_every_shipped_cards_experiment_composes_the_config_it_was_trained_with():
    """The preset each shipped card's command names (its `experiment=` override) composes, and a
    run trained from the preset alone (its overrides only seed, folders, logging) saved the config
    it composes now, on the keys the preset sets (reward, obs, task, env, agent, collector)."""
    composed: dict[str, dict] = {}
    checked = 0
    for card_path in sorted((ROOT / "docs" / "runs").rglob("card.json")):
        card = json.loads(card_path.read_text())
        names = [o.split("=", 1)[1] for o in card.get("overrides", []) if o.startswith("experiment=")]
        if not names:
            continue
        (name,) = names
        if name not in composed:
            composed[name] = _composed(f"experiment={name}")
        overrides = [o for o in card.get("overrides", []) if not o.startswith(("experiment=", *RUN_ONLY))]
        if overrides or not (card_path.parent / "config.yaml").exists():
            continue  # a sweep's job: its own settings on top of the preset's
        saved = OmegaConf.to_container(OmegaConf.load(card_path.parent / "config.yaml"), resolve=False)
        for group in ("reward", "obs", "task", "env", "agent", "collector"):
            assert not _differences(saved[group], composed[name][group], group), (card_path, group)
        checked += 1
    assert {"hold", "paper", "ablations/yaw_hold"} <= composed.keys()
    assert checked >= 10, checked


def test_fishrl_train_refuses_a_preset_it_does_not_have_naming_the_presets():
    result = forkcli.run(
        [str(Path(sys.executable).parent / "fishrl-train"), "experiment=paper_yaw"],
        capture_output=True,
        text=True,
        timeout=360,
    )
    assert result.returncode == 2 and "paper_yaw" in result.stderr, result.stderr
    assert "hold_fast" in result.stderr  # the presets it has, to pick from
