"""The replay buffer that stores each image once (`fishrl/replay.py`)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import torch
from tensordict import TensorDict

from fishrl.replay import FrameOnceBuffer


def _batches(n: int, fish: int, steps: int, reset_prob: float, seed: int = 0):
    """[fish, time] batches as the collector gives them: step t's next image is step t + 1's
    image unless the fish's episode restarted (a fresh image); every image is random."""
    g = torch.Generator().manual_seed(seed)

    def image(k: int) -> torch.Tensor:
        return torch.randint(0, 255, (k, 1, 6, 6), dtype=torch.uint8, generator=g)

    current = image(fish)
    for _ in range(n):
        obs, nxt, act = [], [], []
        for _ in range(steps):
            new = image(fish)
            obs.append(current.clone())
            nxt.append(new)
            act.append(torch.randn(fish, 2, generator=g))
            reset = (torch.rand(fish, generator=g) < reset_prob)[:, None, None, None]
            current = torch.where(reset, image(fish), new)
        data = {"pixels": torch.stack(obs, 1), "action": torch.stack(act, 1), "next": {"pixels": torch.stack(nxt, 1)}}
        yield TensorDict(data, [fish, steps])


def _fill(buffer: FrameOnceBuffer, batches) -> dict[int, TensorDict]:
    """Extend `buffer` with every batch, and return what each row must hold (the last write)."""
    truth: dict[int, TensorDict] = {}
    for batch in batches:
        flat = batch.reshape(-1)
        for row, i in enumerate(buffer.extend(batch).tolist()):
            truth[i] = flat[row]
    return truth


def _assert_holds(buffer: FrameOnceBuffer, truth: dict[int, TensorDict]) -> None:
    rows = torch.arange(len(buffer))
    got = buffer[rows]
    want = torch.stack([truth[i] for i in rows.tolist()])
    for key in ("pixels", ("next", "pixels"), "action"):
        torch.testing.assert_close(got[key], want[key], rtol=0, atol=0)


@pytest.mark.parametrize(("size", "fish", "steps", "reset_prob"), [(17, 3, 4, 0.2), (50, 4, 5, 0.0), (9, 2, 4, 1.0)])
def test_every_row_reads_back_what_was_collected_as_the_ring_wraps(size, fish, steps, reset_prob):
    buffer = FrameOnceBuffer(size)
    truth: dict[int, TensorDict] = {}
    for batch in _batches(25, fish, steps, reset_prob):
        truth.update(_fill(buffer, [batch]))
        _assert_holds(buffer, truth)  # after every batch, wrapped or not
        drawn = buffer.sample(32)
        want = torch.stack([truth[i] for i in drawn["index"].tolist()])
        torch.testing.assert_close(drawn["pixels"], want["pixels"], rtol=0, atol=0)
        torch.testing.assert_close(drawn["next", "pixels"], want["next", "pixels"], rtol=0, atol=0)


def test_images_are_stored_once_except_at_episode_starts_and_the_rings_edge():
    buffer = FrameOnceBuffer(400)
    _fill(buffer, _batches(10, 4, 10, 0.0))  # 400 rows, no resets: only each fish's first row
    assert buffer.own_count == 4
    _fill(buffer, _batches(5, 4, 10, 0.0, seed=1))  # a new stream: every fish starts afresh
    assert buffer.own_count == 8  # 4 starts of the new stream + the 4 oldest rows left of the old
    never = FrameOnceBuffer(40)
    _fill(never, _batches(4, 2, 5, 1.0))  # every step a new episode: nothing to share
    assert never.own_count == 40


def test_its_state_dict_is_tensors_only_and_a_restored_buffer_draws_the_same_batches():
    stream = list(_batches(12, 3, 4, 0.3))
    buffer = FrameOnceBuffer(60)
    _fill(buffer, stream[:9])
    state = buffer.state_dict()

    def leaves(tree):
        for value in tree.values():
            yield from leaves(value) if isinstance(value, dict) else [value]

    assert all(isinstance(v, (torch.Tensor, int)) for v in leaves({**state, "format": torch.zeros(0)}))
    restored = FrameOnceBuffer(60)
    restored.load_state_dict(state)
    torch.manual_seed(3)
    a = buffer.sample(16)
    torch.manual_seed(3)
    b = restored.sample(16)
    for key in ("index", "pixels", ("next", "pixels"), "action"):
        torch.testing.assert_close(a[key], b[key], rtol=0, atol=0)
    _fill(buffer, stream[9:])  # and both go on alike, the same stream
    _fill(restored, stream[9:])
    rows = torch.arange(60)
    torch.testing.assert_close(buffer[rows]["pixels"], restored[rows]["pixels"], rtol=0, atol=0)
    assert restored.own_count == buffer.own_count  # the fish's newest rows came back: links go on
    with pytest.raises(ValueError, match="frame-once"):
        FrameOnceBuffer(30).load_state_dict({"format": "something else"})


def test_its_state_dict_copies_the_images_only_when_at_most_half_full():
    """A checkpoint never needs more RAM than the full buffer: more than half full, the state holds
    views of the images (the file then holds the whole storage); at most half full, a compact copy
    (the file holds only what is stored). Copying 350k of 400k images took a run to the OOM killer."""
    for batches, shared in ((3, True), (2, False)):  # 36 or 24 of 60 rows
        buffer = FrameOnceBuffer(60)
        _fill(buffer, _batches(batches, 3, 4, 0.0))
        state = buffer.state_dict()
        assert buffer.next_frames is not None
        storage = state["next_frames"].untyped_storage()
        assert (storage.data_ptr() == buffer.next_frames.untyped_storage().data_ptr()) is shared
        assert storage.nbytes() == (60 if shared else 12 * batches) * buffer.next_frames[0].numel()


def test_a_resume_holds_the_images_once_in_ram_while_it_restores_them(tmp_path, monkeypatch):
    """load_buffer reads the buffer file as pages of the file (torch.load mmap), so while it copies
    them into the buffer, the process's anonymous memory grows by the buffer, not twice that (a
    resume at 400k images would otherwise need 13 GB)."""
    from fishrl.run.checkpoint import load_buffer, save_buffer

    def anon_bytes() -> int:
        status = dict(line.split(":", 1) for line in Path("/proc/self/status").read_text().splitlines())
        return int(status["RssAnon"].split()[0]) * 1024

    image = (1, 128, 128)
    fish, steps = 8, 25
    g = torch.Generator().manual_seed(0)
    frames = torch.randint(0, 255, (fish, steps + 1, *image), dtype=torch.uint8, generator=g)
    batch = {"pixels": frames[:, :-1], "action": torch.zeros(fish, steps, 2), "next": {"pixels": frames[:, 1:]}}
    buffer = FrameOnceBuffer(1000)  # kept alive: no freed memory for the restore to reuse
    for _ in range(6):  # 1,200 of 1,000 slots: the ring wrapped, full
        buffer.extend(TensorDict(batch, [fish, steps]).clone())
    save_buffer(tmp_path, buffer, 7)
    restored = FrameOnceBuffer(1000)
    grew: list[int] = []
    copy_in = restored.load_state_dict
    monkeypatch.setattr(restored, "load_state_dict", lambda state: (copy_in(state), grew.append(anon_bytes() - start)))
    start = anon_bytes()
    assert load_buffer(tmp_path, restored, 7)
    images = 1000 * frames[0, 0].numel()  # 16 MB
    assert grew[0] < 1.5 * images  # ~1.05x: the buffer's own images (2.05x without mmap, alone)


def test_the_training_collector_s_batches_link_step_to_step_and_read_back_exactly(tmp_path):
    """With the debug preset's env and TorchRL's collector (random actions, 4 fish, 20-step
    episodes), nearly every image is stored once: own copies only at episode starts and each
    fish's first step; and every row reads back what was collected."""
    from conftest import compose_config

    from fishrl.collect import make_collector, make_train_env
    from fishrl.config import typed
    from fishrl.replay import make_replay_buffer

    cfg = typed(compose_config("train", "experiment=debug", "obs.size=16", "obs.rho=0.9", "env.num_envs=4"), "train")
    env = make_train_env(**cfg.env_groups())
    buffer = make_replay_buffer(cfg.buffer, tmp_path, pixels=True)
    assert isinstance(buffer, FrameOnceBuffer)
    collector = make_collector(
        dataclasses.replace(cfg.collector, total_frames=96, init_random_frames=96, frames_per_batch=8), env, None, 0
    )
    truth: dict[int, TensorDict] = {}
    episodes = 0
    for data in collector:
        assert data.batch_size == (4, 2)  # [fish, time]
        episodes += int(data["next", "done"].sum())
        truth.update(_fill(buffer, [data.select("pixels", ("next", "pixels"), "action").clone()]))
    collector.shutdown()
    _assert_holds(buffer, truth)
    assert len(buffer) == 96 and buffer.own_count <= 4 + episodes < 96 // 2


@pytest.mark.slow
def test_a_debug_run_trains_the_same_weights_with_either_buffer(tmp_path):
    """The frame-once buffer draws what TorchRL's storage holds, so a pixel run ends on the same
    weights, bit for bit, with buffer.frames_once=true (default) and false; and it checkpoints
    about half the images."""
    from conftest import compose_config

    from fishrl.train import train

    weights, images = {}, {}
    for once in (True, False):
        run = tmp_path / f"once_{once}"
        train(compose_config("train", "experiment=debug", "logger=none", f"buffer.frames_once={once}"), run)
        weights[once] = torch.load(run / "checkpoints" / "policy.pt", weights_only=True)["state_dict"]
        images[once] = sum(p.stat().st_size for p in (run / "checkpoints").glob("buffer-*.pt"))
    for name, value in weights[True].items():
        torch.testing.assert_close(value, weights[False][name], rtol=0, atol=0)
    assert images[True] < 0.6 * images[False]


def test_batches_for_the_disk_buffer_stay_on_the_cpu(tmp_path):
    """The training loop leaves collected batches where its buffer's storage is (`buffer.storage.device`):
    the on-disk memmap is on the CPU whatever the device (its draws are moved there), the in-memory
    buffers on the device. No GPU here: fake CUDA tensors for what a buffer allocates at once."""
    from torch._subclasses.fake_tensor import FakeTensorMode

    from fishrl.config import BufferConfig
    from fishrl.replay import make_replay_buffer

    def where(storage, pixels=False):
        with FakeTensorMode():
            buffer = make_replay_buffer(BufferConfig(storage=storage, size=100), tmp_path, "cuda:1", pixels=pixels)
        return str(buffer.storage.device)

    assert where("memmap") == where("memmap", pixels=True) == "cpu"
    assert where("memory") == where("memory", pixels=True) == "cuda:1"


def test_the_disk_check_counts_every_tensor_of_a_stored_transition():
    """transition_bytes sums the nested ("next", ...) leaves too: the free-space check before a
    checkpoint must not underestimate the buffer."""
    from tensordict import TensorDict
    from torchrl.data import LazyTensorStorage

    from fishrl.replay import RowBuffer
    from fishrl.run.checkpoint import transition_bytes

    buffer = RowBuffer(storage=LazyTensorStorage(10))
    step = {"observation": torch.zeros(3, 11), "action": torch.zeros(3, 2, dtype=torch.float64)}
    step["next"] = {
        "observation": torch.zeros(3, 11),
        "reward": torch.zeros(3, 1),
        "done": torch.zeros(3, 1, dtype=bool),
    }
    buffer.extend(TensorDict(step, batch_size=[3]))
    # float32 obs, float64 action, next: obs, reward, done; and the int64 "index" the buffer adds
    assert transition_bytes(buffer) == 11 * 4 + 2 * 8 + (11 * 4 + 4 + 1) + 8


# ------------------------------------------------------------------ the saved buffer
def test_a_partly_filled_buffer_is_saved_as_its_transitions_not_its_whole_storage(tmp_path):
    from fishrl.config import BufferConfig
    from fishrl.replay import make_replay_buffer
    from fishrl.run.checkpoint import load_buffer, save_buffer

    buffer = make_replay_buffer(BufferConfig(size=1000), tmp_path)
    frames = TensorDict({"pixels": torch.ones(10, 64, 64, dtype=torch.uint8)}, batch_size=[10])
    buffer.extend(frames)
    path = save_buffer(tmp_path, buffer, frames=10)
    assert path.stat().st_size < 3 * 10 * 64 * 64  # ~41 KB of images, not the 4 MB storage
    again = make_replay_buffer(BufferConfig(size=1000), tmp_path)
    assert load_buffer(tmp_path, again, frames=10) and len(again) == 10
    assert torch.equal(again.storage[:10]["pixels"], frames["pixels"])
