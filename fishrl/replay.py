"""The replay buffers: TorchRL's storages drawn by rows, and one that stores each image once.

`make_replay_buffer` picks one from `buffer=`; `store` puts a collected batch in it.

A pixel transition holds the image before its step and the one after, and the one after step t of
a fish is the one before its step t + 1, unless an episode started in between. TorchRL's storages
keep every key of every row, so a pixel buffer costs two images a transition; TorchRL has no
storage that shares a tensor between rows, hence this class. It keeps TorchRL's buffer for
everything but the images (its round-robin writer, random sampler and row-gathering storage) and
holds the images itself:

- `next_frames[i]`: the image after the transition in row i, for every row;
- `prev[i]`: the row of the same fish's previous step, whose next image is row i's image; or -1,
  and then row i's image is in `own_frames[i]` (episode starts, a fish's first step in the buffer,
  and the rows whose previous step the ring has overwritten).

`own_frames` is allocated at full size but written at those rows only: the kernel makes a page
resident when it is first written, so a buffer of 60 s episodes holds ~1.01 images a transition.
Draws gather whole rows (`index_select`), as `collect._RowGather` does; `state_dict` is tensors only.
"""

from __future__ import annotations

from pathlib import Path

import torch
from tensordict import TensorDict, TensorDictBase, is_tensor_collection
from torchrl.data import LazyMemmapStorage, LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers.samplers import RandomSampler

from fishrl.config import BufferConfig


class _RowGather:
    """Draws a batch with `index_select` on each stored tensor instead of advanced indexing: the
    same values, but torch's advanced indexing copies a batch of uint8 images element by element
    (~3 ms for 128 images of 128 x 128 here) where `index_select` copies whole rows (~0.3 ms)."""

    def get(self, index):
        storage = self._storage
        rows = isinstance(index, torch.Tensor) and index.ndim == 1 and index.dtype in (torch.int64, torch.int32)
        if not rows or self.ndim != 1 or not is_tensor_collection(storage):  # anything else: TorchRL's own way
            return super().get(index)
        if not self._is_full:
            storage = storage[: self._len_along_dim0]
        index = index.to(storage.device)
        return storage.apply(lambda x: torch.index_select(x, 0, index), batch_size=index.shape)


class RowGatherTensorStorage(_RowGather, LazyTensorStorage):
    """TorchRL's in-memory storage, drawing batches by rows (`_RowGather`)."""


class RowGatherMemmapStorage(_RowGather, LazyMemmapStorage):
    """TorchRL's on-disk storage, drawing batches by rows (`_RowGather`)."""


def tensor_bytes(tensors) -> int:
    """Bytes the tensors hold (their elements, not their storages)."""
    return sum(t.numel() * t.element_size() for t in tensors)


class RowBuffer(TensorDictReplayBuffer):
    """TorchRL's replay buffer of whole rows, with what a checkpoint asks of every fishrl buffer
    (`extend_batch`, `transition_bytes`, `checkpoint_state`, `load_checkpoint_state`; the
    frame-once buffer has the same), so the checkpoint never asks which buffer it holds."""

    kind = "rows"  # what `checkpoint_state` holds; a file of another kind is not loaded into it

    def extend_batch(self, data: TensorDictBase) -> None:
        """A collected `[fish, time]` batch, as rows."""
        self.extend(data.reshape(-1))

    def transition_bytes(self) -> int:
        """Bytes one stored transition takes (all its tensors), from the first one."""
        return tensor_bytes(self.storage[:1].values(True, True))

    def checkpoint_state(self) -> dict:
        """The stored transitions (storage order) and the writer's cursor, as tensors: nothing in
        them runs code on load (TorchRL's own `dumps` pickles part of its state)."""
        n = len(self)
        data = self.storage[:n]
        # the slice is a view, and torch.save writes a view's whole storage (a 96-frame debug run wrote
        # its 1,000-slot pixel buffer, 33 MB). Copied when at most half full: the copy then costs less
        # RAM than it saves disk; fuller, the file holds at most twice its transitions
        if 2 * n <= self.storage.max_size:
            data = data.clone()
        return {"data": data.to_dict(), "writer": self.writer.state_dict()}

    def load_checkpoint_state(self, saved: dict) -> None:
        n = len(next(iter(_leaves(saved["data"]))))
        self.extend(TensorDict(saved["data"], batch_size=[n]))
        self.writer.load_state_dict(saved["writer"])


def _leaves(tree: dict):
    for value in tree.values():
        yield from _leaves(value) if isinstance(value, dict) else (value,)


FRAME = "pixels"
NEXT_FRAME = ("next", "pixels")
FORMAT = "fishrl-frame-once-buffer-v1"


class FrameOnceBuffer:
    """Replay of `size` transitions whose `pixels` and `("next", "pixels")` share their images."""

    def __init__(self, size: int, device: str | torch.device = "cpu") -> None:
        self.size = int(size)
        self.device = torch.device(device)
        self.rows = TensorDictReplayBuffer(
            storage=RowGatherTensorStorage(self.size, device=device), sampler=RandomSampler()
        )
        self.next_frames: torch.Tensor | None = None  # allocated at the first batch, when the image shape is known
        self.own_frames: torch.Tensor | None = None
        self.prev = torch.full((self.size,), -1, dtype=torch.long, device=self.device)
        self.succ = torch.full((self.size,), -1, dtype=torch.long, device=self.device)
        self.last_row: torch.Tensor | None = None  # each fish's newest row

    # the parts of TorchRL's buffer the training loop and checkpoints read
    @property
    def storage(self):
        return self.rows.storage

    @property
    def writer(self):
        return self.rows.writer

    def __len__(self) -> int:
        return len(self.rows)

    kind = "frame_once"  # what `checkpoint_state` holds (see `RowBuffer`)

    def extend_batch(self, data: TensorDictBase) -> None:
        """A collected `[fish, time]` batch as it is: `extend` links each step to the one before."""
        self.extend(data)

    def checkpoint_state(self) -> dict:
        return {"frame_once": self.state_dict()}

    def load_checkpoint_state(self, saved: dict) -> None:
        self.load_state_dict(saved["frame_once"])

    def _allocate(self, frame: torch.Tensor) -> None:
        shape = (self.size, *frame.shape[1:])
        self.next_frames = torch.empty(shape, dtype=frame.dtype, device=self.device)
        self.own_frames = torch.empty(shape, dtype=frame.dtype, device=self.device)

    def extend(self, data: TensorDictBase) -> torch.Tensor:
        """Store a collected batch `[fish, time]` (TorchRL's collector layout); returns the rows
        written, fish after fish, in time order.

        A row links to its previous step only where the two images are equal bit for bit, so an
        episode start (or any wrapper that changes frames) simply keeps its own copy: what a draw
        returns is always what was collected."""
        if data.ndim != 2:
            raise ValueError(f"FrameOnceBuffer.extend takes a [fish, time] batch; got {tuple(data.batch_size)}.")
        fish, steps = data.batch_size
        flat = data.reshape(-1)
        frames, next_frames = flat.get(FRAME).to(self.device), flat.get(NEXT_FRAME).to(self.device)
        if self.next_frames is None:
            self._allocate(frames)
        assert self.next_frames is not None and self.own_frames is not None
        index = self.rows.extend(flat.exclude(FRAME, NEXT_FRAME)).to(self.device)

        # rows still held whose image is the next image of a row written over now: their own copy
        orphans = self.succ[index]
        keep = (orphans >= 0) & ~torch.isin(orphans, index)
        if keep.any():
            self.own_frames[orphans[keep]] = self.next_frames[index[keep]]
            self.prev[orphans[keep]] = -1

        # each row's previous step: the row before it in the batch, or the fish's newest row so far
        t = torch.arange(steps, device=self.device).repeat(fish)
        first = t == 0
        last = self.last_row if self.last_row is not None else torch.full((fish,), -1, device=self.device)
        prev = torch.where(first, last.repeat_interleave(steps), index.roll(1))
        linked = (prev >= 0) & ~(first & torch.isin(prev, index))  # ... unless written over now
        earlier = (linked & first).nonzero().flatten()  # the previous image is in the buffer
        if len(earlier):
            linked[earlier] = _equal_rows(self.next_frames[prev[earlier]], frames[earlier])
        within = (linked & ~first).nonzero().flatten()  # the previous image comes in this batch
        if len(within):
            linked[within] = _equal_rows(next_frames[within - 1], frames[within])

        self.next_frames[index] = next_frames
        own = ~linked
        self.own_frames[index[own]] = frames[own]
        self.prev[index] = torch.where(linked, prev, -1)
        self.succ[index] = -1
        self.succ[prev[linked]] = index[linked]
        self.last_row = index.view(fish, steps)[:, -1].clone()
        return index

    @property
    def own_count(self) -> int:
        """Rows that hold their own image (the rest share their previous step's next image)."""
        return int((self.prev[: len(self)] < 0).sum())

    def sample(self, batch_size: int) -> TensorDictBase:
        """`batch_size` transitions drawn uniformly with replacement, both images filled in."""
        td = self.rows.sample(batch_size)
        return self._with_frames(td, td.get("index").to(self.device))

    def __getitem__(self, index: torch.Tensor) -> TensorDictBase:
        """The stored transitions at rows `index`, both images filled in."""
        index = torch.as_tensor(index, dtype=torch.long, device=self.device)
        return self._with_frames(self.storage[index], index)

    def _with_frames(self, td: TensorDictBase, index: torch.Tensor) -> TensorDictBase:
        assert self.next_frames is not None and self.own_frames is not None, "a draw before any extend()"
        prev = self.prev.index_select(0, index)
        frames = torch.index_select(self.next_frames, 0, prev.clamp(min=0))
        own = (prev < 0).nonzero().flatten()
        if len(own):  # whole rows again: a boolean-mask copy goes element by element (~10x slower)
            frames.index_copy_(0, own, torch.index_select(self.own_frames, 0, index.index_select(0, own)))
        td.set(FRAME, frames)
        td.set(NEXT_FRAME, torch.index_select(self.next_frames, 0, index))
        return td

    def transition_bytes(self) -> int:
        """Bytes a stored transition takes: its row, one image, and its links."""
        assert self.next_frames is not None
        row = tensor_bytes(self.storage[:1].values(True, True))
        return row + self.next_frames[0].numel() * self.next_frames.element_size() + 16

    # ------------------------------------------------------------------ checkpoints
    def state_dict(self) -> dict:
        """Everything a resumed run needs to draw the same batches, as tensors (no pickled objects)."""
        n = len(self)
        assert self.next_frames is not None and self.own_frames is not None
        rows = self.storage[:n]
        # a view writes its whole storage (see resume.save_buffer), a copy doubles what it copies:
        # copied only when at most half full, so a checkpoint never needs more RAM than the full
        # buffer (copying 350k of 400k images took a run to 12.8 GB and the OOM killer, 2026-12-22)
        small = 2 * n <= self.size
        rows = rows.clone() if small else rows
        own = (self.prev[:n] < 0).nonzero().flatten()
        next_frames = self.next_frames[:n].clone() if small else self.next_frames[:n]
        return {
            "format": FORMAT,
            "rows": rows.to_dict(),
            "writer": self.writer.state_dict(),
            "next_frames": next_frames,
            "own_index": own,
            "own_frames": self.own_frames[own],
            "prev": self.prev[:n].clone(),
            "succ": self.succ[:n].clone(),
            "last_row": self.last_row if self.last_row is not None else torch.empty(0, dtype=torch.long),
        }

    def load_state_dict(self, state: dict) -> None:
        if state.get("format") != FORMAT:
            raise ValueError(f"not a frame-once buffer state (format {state.get('format')!r})")
        next_frames = state["next_frames"]
        n = next_frames.shape[0]
        if n > self.size:
            raise ValueError(f"the saved buffer holds {n} transitions, more than buffer.size = {self.size}")
        self.rows.extend(TensorDict(state["rows"], batch_size=[n]))
        self.rows.writer.load_state_dict(state["writer"])
        self._allocate(next_frames[:1])
        assert self.next_frames is not None and self.own_frames is not None
        self.next_frames[:n] = next_frames.to(self.device)
        own = state["own_index"].to(self.device)
        self.own_frames[own] = state["own_frames"].to(self.device)
        self.prev[:n] = state["prev"].to(self.device)
        self.succ[:n] = state["succ"].to(self.device)
        self.last_row = state["last_row"].to(self.device) if state["last_row"].numel() else None


def make_replay_buffer(
    cfg: BufferConfig, run_dir: Path, device: str = "cpu", pixels: bool = False
) -> RowBuffer | FrameOnceBuffer:
    """Replay in RAM (on `device`; with `pixels`, each image stored once unless
    `buffer.frames_once=false`) or on disk (memmap; batches are moved to `device` when drawn).
    No batch size of its own: every draw says how many transitions it takes."""
    if pixels and cfg.frames_once and cfg.storage == "memory":
        return FrameOnceBuffer(cfg.size, device=device)
    if cfg.storage == "memmap":
        storage = RowGatherMemmapStorage(
            cfg.size, scratch_dir=cfg.scratch_dir or str(run_dir / "buffer"), existsok=True
        )
        transform = None if device == "cpu" else (lambda td: td.to(device))
        return RowBuffer(storage=storage, sampler=RandomSampler(), transform=transform)
    storage = RowGatherTensorStorage(cfg.size, device=device)
    return RowBuffer(storage=storage, sampler=RandomSampler())


def _equal_rows(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Which rows of two image batches are equal bit for bit."""
    return (a == b).flatten(1).all(-1)
