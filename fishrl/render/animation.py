"""Animations and contact sheets of a run: the fish's path beside its observation images.

python -m fishrl.render.animation docs/figures/observations.png   # a gallery of curvatures
"""

from __future__ import annotations

import sys
from pathlib import Path

import cv2
import numpy as np
import pandas as pd

from fishrl.render.renderer import BodyRenderer, overlay

PANEL = 256


def observation_frames(psi1: np.ndarray, psi2: np.ndarray, renderer: BodyRenderer | None = None) -> np.ndarray:
    """Eq 21 images `(T, H, W)` uint8 for a sequence of joint angles sampled every t_o."""
    renderer = renderer or BodyRenderer()
    masks = renderer.masks(psi1, psi2)
    previous = np.concatenate([masks[:1], masks[:-1]])
    return overlay(masks, previous)


def _label(img: np.ndarray, text: str, org=(6, 18), scale=0.45) -> None:
    """Each line of `text` from `org` down, the font shrunk until the widest line fits the panel:
    a header never runs into the panel beside it."""
    font, lines = cv2.FONT_HERSHEY_SIMPLEX, text.split("\n")
    widest = max(cv2.getTextSize(line, font, scale, 1)[0][0] for line in lines)
    scale *= min(1.0, (img.shape[1] - 2 * org[0]) / max(widest, 1))
    for i, line in enumerate(lines):
        at = (org[0], org[1] + round(i * 40 * scale))
        cv2.putText(img, line, at, font, scale, (255, 255, 255), 1, cv2.LINE_AA)


def world_panel(
    path_xy: np.ndarray,
    pose: tuple[float, float, float],
    psi: tuple[float, float],
    renderer: BodyRenderer,
    bounds,
    label: str = "",
    theta_star: float | None = None,
    waypoints: np.ndarray | None = None,
    current_waypoint: int | None = None,
    line: tuple[float, float, float] | None = None,
) -> np.ndarray:
    """World view (RGB): the path so far, the body outline (head red), the heading (white) and the
    target heading (green) arrows, and the task's waypoints (current one filled) or line."""
    (x0, x1), (y0, y1) = bounds
    scale = (PANEL - 20) / max(x1 - x0, y1 - y0)
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)

    def to_px(x, y):
        return np.stack([PANEL / 2 + (np.asarray(x) - cx) * scale, PANEL / 2 - (np.asarray(y) - cy) * scale], -1)

    def pt(x, y):
        return tuple(int(round(v)) for v in to_px(x, y))

    img = np.full((PANEL, PANEL, 3), 30, np.uint8)
    if line is not None:  # g1 x + g2 y + g3 = 0 across the view
        g1, g2, g3 = line
        d = np.array([g2, -g1]) / np.hypot(g1, g2)
        foot = -g3 * np.array([g1, g2]) / (g1 * g1 + g2 * g2)
        centre = foot + d * np.dot(np.array([cx, cy]) - foot, d)
        span = 2 * max(x1 - x0, y1 - y0)
        a, b = centre - span * d, centre + span * d
        cv2.line(img, pt(*a), pt(*b), (90, 160, 90), 1, cv2.LINE_AA)
    for k, (wx_, wy_) in enumerate(np.asarray(waypoints) if waypoints is not None else []):
        cv2.circle(img, pt(wx_, wy_), 5, (90, 200, 90), -1 if k == current_waypoint else 1, cv2.LINE_AA)
    if len(path_xy) > 1:
        poly = np.round(to_px(path_xy[:, 0], path_xy[:, 1]) * 16).astype(np.int32)
        cv2.polylines(img, [poly], False, (255, 200, 120), 1, cv2.LINE_AA, shift=4)
    x, y, theta = pose
    body = renderer.polygons([psi[0]], [psi[1]])[0]
    c, s = np.cos(theta), np.sin(theta)
    wx = x + c * body[:, 0] - s * body[:, 1]
    wy = y + s * body[:, 0] + c * body[:, 1]
    cv2.fillPoly(img, [np.round(to_px(wx, wy) * 16).astype(np.int32)], (230, 230, 230), cv2.LINE_AA, shift=4)
    head = body[:, 0].max()
    cv2.circle(img, pt(x + c * head, y + s * head), 3, (255, 60, 60), -1)
    reach = 0.3 * max(x1 - x0, y1 - y0)
    cv2.arrowedLine(img, pt(x, y), pt(x + reach * c, y + reach * s), (255, 255, 255), 1, cv2.LINE_AA, tipLength=0.15)
    if theta_star is not None:
        tip = (x + reach * np.cos(theta_star), y + reach * np.sin(theta_star))
        cv2.arrowedLine(img, pt(x, y), pt(*tip), (80, 220, 80), 1, cv2.LINE_AA, tipLength=0.15)
    if label:
        _label(img, label)
    return img


def _path_panel(table: pd.DataFrame, upto: int, renderer: BodyRenderer, bounds) -> np.ndarray:
    """World view (RGB) of a `fishrl-simulate` table at row `upto`."""
    row = table.iloc[upto]
    path = np.stack([table.x.to_numpy()[: upto + 1], table.y.to_numpy()[: upto + 1]], -1)
    label = f"t = {row.t:6.1f} s  theta = {np.degrees(row.theta):7.1f} deg"
    return world_panel(path, (row.x, row.y, row.theta), (row.psi1, row.psi2), renderer, bounds, label)


def _bounds(table: pd.DataFrame, margin: float = 10.0):
    return (
        (table.x.min() - margin, table.x.max() + margin),
        (table.y.min() - margin, table.y.max() + margin),
    )


def write_animation(
    table: pd.DataFrame, path: str | Path, t_a: float = 0.5, fps: float = 8.0, max_frames: int = 400
) -> Path:
    """GIF (or MP4 by suffix) of a `fishrl-simulate` table: world view | observation image."""
    import imageio.v3 as iio

    path = Path(path)
    renderer = BodyRenderer()
    per = max(1, int(round(t_a / float(table.t.iloc[1] - table.t.iloc[0]))))
    rows = np.arange(0, len(table), per)
    rows = rows[:: max(1, int(np.ceil(len(rows) / max_frames)))]
    obs = observation_frames(table.psi1.to_numpy()[rows], table.psi2.to_numpy()[rows], renderer)
    bounds = _bounds(table)
    frames = []
    for k, r in enumerate(rows):
        right = cv2.cvtColor(cv2.resize(obs[k], (PANEL, PANEL), interpolation=cv2.INTER_NEAREST), cv2.COLOR_GRAY2RGB)
        _label(right, "observation z(t)")
        frames.append(np.concatenate([_path_panel(table, int(r), renderer, bounds), right], 1))
    if path.suffix.lower() == ".gif":
        iio.imwrite(path, np.stack(frames), duration=1000.0 / fps, loop=0)
    else:
        iio.imwrite(path, np.stack(frames), fps=fps)
    return path


def contact_sheet(images: np.ndarray, labels: list[str], path: str | Path, cols: int = 6, zoom: int = 2) -> Path:
    """A grid of uint8 images with a label under each, as a PNG."""
    path = Path(path)
    h, w = images.shape[1:3]
    cell_h, cell_w = h * zoom + 22, w * zoom + 4
    rows = int(np.ceil(len(images) / cols))
    sheet = np.full((rows * cell_h, cols * cell_w), 40, np.uint8)
    for i, (img, text) in enumerate(zip(images, labels)):
        r, c = divmod(i, cols)
        big = cv2.resize(img, (w * zoom, h * zoom), interpolation=cv2.INTER_NEAREST)
        sheet[r * cell_h + 2 : r * cell_h + 2 + h * zoom, c * cell_w + 2 : c * cell_w + 2 + w * zoom] = big
        cv2.putText(
            sheet,
            text,
            (c * cell_w + 6, r * cell_h + h * zoom + 17),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.42,
            255,
            1,
            cv2.LINE_AA,
        )
    cv2.imwrite(str(path), sheet)
    return path


def run_contact_sheet(table: pd.DataFrame, path: str | Path, n: int = 18, t_a: float = 0.5) -> Path:
    per = max(1, int(round(t_a / float(table.t.iloc[1] - table.t.iloc[0]))))
    rows = np.arange(0, len(table), per)
    obs = observation_frames(table.psi1.to_numpy()[rows], table.psi2.to_numpy()[rows])
    pick = np.linspace(0, len(rows) - 1, min(n, len(rows))).round().astype(int)
    labels = [f"t={table.t.iloc[rows[k]]:.1f}s" for k in pick]
    return contact_sheet(obs[pick], labels, path)


def curvature_gallery(path: str | Path) -> Path:
    """Masks over a grid of joint angles (psi1 rows x psi2 columns), each overlaid on the straight body."""
    renderer = BodyRenderer()
    values = np.radians([-45, -25, 0, 25, 45])
    p1, p2 = np.meshgrid(values, values, indexing="ij")
    masks = renderer.masks(p1.ravel(), p2.ravel())
    straight = renderer.masks([0.0], [0.0]).repeat(len(masks), 0)
    labels = [f"psi1={np.degrees(a):+.0f} psi2={np.degrees(b):+.0f}" for a, b in zip(p1.ravel(), p2.ravel())]
    return contact_sheet(overlay(masks, straight), labels, path, cols=5)


if __name__ == "__main__":
    print(curvature_gallery(sys.argv[1] if len(sys.argv) > 1 else "observations.png"))


def write_video(frames: np.ndarray, path: str | Path, fps: float = 8.0) -> Path:
    """RGB frames `(T, H, W, 3)` as a GIF (imageio) or an MP4 (H.264, yuv420p: what every browser
    plays; by the ffmpeg that imageio-ffmpeg ships, so no system ffmpeg is needed), by the suffix of
    `path`. Written beside it and renamed, so an interrupted write (Ctrl-C) leaves no partial video."""
    path = Path(path)
    partial = path.with_name(f".{path.stem}.partial{path.suffix}")  # the writers pick the format by suffix
    try:
        _write_video(frames, partial, fps)
        partial.replace(path)
    finally:
        partial.unlink(missing_ok=True)
    return path


def _write_video(frames: np.ndarray, path: Path, fps: float) -> None:
    if path.suffix.lower() == ".gif":
        import imageio.v3 as iio

        iio.imwrite(path, frames, duration=1000.0 / fps, loop=0)
        return
    import imageio_ffmpeg

    h, w = frames.shape[1:3]
    even = np.pad(frames, ((0, 0), (0, h % 2), (0, w % 2), (0, 0)), mode="edge")  # yuv420p halves both sides
    writer = imageio_ffmpeg.write_frames(
        str(path), (w + w % 2, h + h % 2), fps=fps, codec="libx264", pix_fmt_out="yuv420p", macro_block_size=2
    )
    writer.send(None)  # the generator starts ffmpeg
    for frame in even:
        writer.send(np.ascontiguousarray(frame, dtype=np.uint8))
    writer.close()


def frame_label(case: str, t: float, theta_error_deg: float) -> str:
    """A world view's header: the case on its own line (when a video shows several), then the time
    and the heading error, each named with its unit."""
    prefix = f"{case}\n" if case else ""
    return f"{prefix}t {t:5.1f} s  theta_e {theta_error_deg:+6.1f} deg"


def rollout_frames(
    frames: dict[str, np.ndarray],
    t: np.ndarray,
    names: list[str],
    cases: int = 4,
    waypoints: np.ndarray | None = None,
    line: tuple[float, float, float] | None = None,
    max_frames: int = 240,
) -> np.ndarray:
    """World views of an evaluation rollout (`evaluate.Rollout.frames`, arrays `(T + 1, B)`): `cases`
    of its fish spread evenly over the batch, first and last among them (a yaw grid's -170, -50, 60
    and 180 deg rather than its first four), side by side: `(T', 256, 256 * cases, 3)` RGB."""
    renderer = BodyRenderer()
    shown = np.unique(np.linspace(0, len(names) - 1, min(cases, len(names))).round().astype(int))
    n = len(shown)
    rows = np.arange(len(t))[:: max(1, int(np.ceil(len(t) / max_frames)))]
    out = []
    for k in rows:
        panels = []
        for b in shown:
            x, y = frames["x"][:, b], frames["y"][:, b]
            half = max(12.0, 0.5 * max(np.ptp(x), np.ptp(y)) + 6.0)
            bounds = (
                (0.5 * (x.min() + x.max()) - half, 0.5 * (x.min() + x.max()) + half),
                (0.5 * (y.min() + y.max()) - half, 0.5 * (y.min() + y.max()) + half),
            )
            current = int(frames["waypoint"][k, b]) if "waypoint" in frames else None
            label = frame_label(names[b] if n > 1 else "", t[k], np.degrees(frames["theta_error"][k, b]))
            panels.append(
                world_panel(
                    np.stack([x[: k + 1], y[: k + 1]], -1),
                    (x[k], y[k], frames["theta"][k, b]),
                    (frames["psi1"][k, b], frames["psi2"][k, b]),
                    renderer,
                    bounds,
                    label,
                    frames["theta_target"][k, b],
                    waypoints,
                    current,
                    line,
                )
            )
        out.append(np.concatenate(panels, 1))
    return np.stack(out)
