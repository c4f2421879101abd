"""Body-curvature images: invariants of Phi and Eq 21, agreement with OpenCV, and learnability."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from fishrl.errors import ConfigError
from fishrl.render import BodyRenderer, RenderConfig, overlay
from fishrl.render.outline import N_CONTROL, periodic_spline_matrix
from fishrl.render.raster import fill_opencv
from fishrl.render.renderer import overlay_float

RNG = np.random.default_rng(0)
ANGLES = RNG.uniform(-0.82, 0.82, size=(64, 2))  # |psi| <= 47 deg, the model's range


@pytest.fixture(scope="module")
def renderer():
    return BodyRenderer()


def test_mirror_symmetry_is_exact(renderer):
    """psi -> -psi flips the image top to bottom, pixel for pixel."""
    m = renderer.masks(ANGLES[:, 0], ANGLES[:, 1])
    mirrored = renderer.masks(-ANGLES[:, 0], -ANGLES[:, 1])
    assert np.array_equal(mirrored, m[:, ::-1, :])
    straight = renderer.masks([0.0], [0.0])[0]
    assert np.array_equal(straight, straight[::-1])


def test_body_area_stays_in_a_narrow_band(renderer):
    areas = renderer.masks(ANGLES[:, 0], ANGLES[:, 1]).sum(axis=(1, 2))
    straight = renderer.masks([0.0], [0.0]).sum()
    # the body's area hardly changes with bending (about 1,060 px at 5 px/cm)
    assert 900 < straight < 1300
    assert np.abs(areas / straight - 1).max() < 0.05


def test_image_changes_with_each_angle(renderer):
    base = renderer.masks([0.2], [0.3])[0]
    for d1, d2 in [(math.radians(2), 0.0), (0.0, math.radians(2))]:
        moved = renderer.masks([0.2 + d1], [0.3 + d2])[0]
        assert (moved != base).sum() >= 3, (d1, d2)
    # the fish lies inside the frame with a margin, head to the right
    assert base[:, :5].sum() == 0 and base[:, -5:].sum() == 0
    cols = np.nonzero(base.any(axis=0))[0]
    assert cols.min() > 10 and cols.max() < 118


def test_overlay_has_the_three_levels_of_eq_21(renderer):
    now = renderer.masks([0.0], [0.6])[0]
    before = renderer.masks([0.0], [-0.6])[0]
    z = overlay(now, before)
    assert set(np.unique(z)) == {0, 128, 255}
    assert np.array_equal(z == 255, now == 1)
    np.testing.assert_allclose(z / 255.0, overlay_float(now, before), atol=0.0021)
    # 0.5 exactly where only the previous body was
    assert np.array_equal(z == 128, (before == 1) & (now == 0))


def test_numba_filler_agrees_with_opencv(renderer):
    polys = renderer.polygons(ANGLES[:8, 0], ANGLES[:8, 1])
    ours = renderer.masks(ANGLES[:8, 0], ANGLES[:8, 1])
    cv = fill_opencv(polys, 128, 5.0)
    differ = (ours != cv).sum(axis=(1, 2))
    # they differ only on boundary pixels (OpenCV also fills pixels its edges touch)
    perimeter = np.array(
        [np.abs(np.diff(m.astype(int), axis=0)).sum() + np.abs(np.diff(m.astype(int), axis=1)).sum() for m in ours]
    )
    assert (differ <= 1.2 * perimeter).all() and (differ > 0).any()
    assert ((ours == 1) & (cv == 0)).sum() <= 0.02 * ours.sum()


def test_closed_spline_interpolates_its_control_points():
    w = periodic_spline_matrix(N_CONTROL, 96)
    per = 96 // N_CONTROL
    np.testing.assert_allclose(w[::per], np.eye(N_CONTROL), atol=1e-12)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)  # affine: translations commute


def test_link_lengths_change_the_image(renderer):
    a = renderer.masks([0.3], [0.3], 5.0, 5.0, 5.0)
    b = renderer.masks([0.3], [0.3], 5.0, 5.0, 7.0)
    assert b.sum() > a.sum()


def test_bad_render_config():
    with pytest.raises(ConfigError, match="render.filler"):
        RenderConfig(filler="skimage")
    with pytest.raises(ConfigError, match="obs.rho"):
        RenderConfig(rho=0.0)


@pytest.mark.slow
def test_a_small_cnn_learns_the_joint_angles_from_frames(renderer):
    """The image carries the curvature: a small CNN regresses psi1, psi2 to under 2 degrees."""
    torch.manual_seed(0)
    rng = np.random.default_rng(1)
    n_train, n_test = 3000, 500
    psi = rng.uniform(-0.82, 0.82, size=(n_train + n_test, 2))
    prev = rng.uniform(-0.82, 0.82, size=(n_train + n_test, 2))
    frames = overlay(renderer.masks(psi[:, 0], psi[:, 1]), renderer.masks(prev[:, 0], prev[:, 1]))
    x = torch.nn.functional.avg_pool2d(torch.from_numpy(frames).float().unsqueeze(1) / 255.0, 2)
    y = torch.from_numpy(psi).float()
    net = torch.nn.Sequential(
        torch.nn.Conv2d(1, 16, 5, stride=2, padding=2),
        torch.nn.ReLU(),
        torch.nn.Conv2d(16, 32, 3, stride=2, padding=1),
        torch.nn.ReLU(),
        torch.nn.Conv2d(32, 32, 3, stride=2, padding=1),
        torch.nn.ReLU(),
        torch.nn.Conv2d(32, 32, 3, stride=2, padding=1),
        torch.nn.ReLU(),
        torch.nn.Flatten(),
        torch.nn.Linear(32 * 4 * 4, 128),
        torch.nn.ReLU(),
        torch.nn.Linear(128, 2),
    )
    opt = torch.optim.Adam(net.parameters(), 2e-3)
    for _ in range(6):
        perm = torch.randperm(n_train)
        for i in range(0, n_train, 64):
            idx = perm[i : i + 64]
            loss = torch.nn.functional.mse_loss(net(x[idx]), y[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        err_deg = torch.rad2deg((net(x[n_train:]) - y[n_train:]).abs().mean(0))
    assert (err_deg < 2.0).all(), err_deg
    # a constant guess is far worse: the check is not vacuous
    baseline = torch.rad2deg((y[n_train:] - y[:n_train].mean(0)).abs().mean(0))
    assert (baseline > 15).all()


def test_parallel_filler_matches_the_serial_one_pixel_for_pixel(renderer):
    """From 256 images on the rasterizer runs on all numba threads: the same masks, bit for bit."""
    from fishrl.render.raster import fill_numba

    g = np.random.default_rng(3)
    psi = g.uniform(-0.8, 0.8, size=(300, 2))
    polys = renderer.polygons(psi[:, 0], psi[:, 1])
    serial = fill_numba(polys, 128, 5.0, parallel=False)
    parallel = fill_numba(polys, 128, 5.0, parallel=True)
    assert serial.shape == (300, 128, 128) and serial.sum() > 0
    np.testing.assert_array_equal(parallel, serial)
    np.testing.assert_array_equal(renderer.masks(psi[:, 0], psi[:, 1]), serial)  # masks() takes that path


def test_a_world_views_header_names_what_each_number_is():
    """The README GIF's header read '0  t 60.0 s  e 2.4 deg' (a bare case number,
    an unnamed error); one case shows no case name, several show theirs."""
    from fishrl.render.animation import frame_label

    assert frame_label("", 60.0, 2.4) == "t  60.0 s  theta_e   +2.4 deg"
    assert frame_label("target -170 deg", 1.5, -12.25) == "target -170 deg\nt   1.5 s  theta_e  -12.2 deg"


@pytest.mark.parametrize("rho", [1e30, 1e25, 1e20, 1e-30, 0.0, 129.0])
def test_a_scale_that_cannot_draw_a_fish_is_refused_by_the_render_config(rho):
    """obs.rho = 1e30 crashed the rasteriser (exit 139); 1e20 drew images all fish, 1e-30 empty ones."""
    with pytest.raises(
        ConfigError, match=r"obs.rho = .* must be a number of pixels per cm in \[0.01, obs.size = 128\]"
    ):
        RenderConfig(rho=rho)


def test_the_fish_must_fit_its_image_and_span_enough_pixels_at_exactly_the_bounds_said():
    """Link 2 is centred: Table 1's straight fish reaches 7.5 + 0.9 cm (its nose), so obs.size=128
    fits rho <= 64/8.4; and it spans 16.5 cm (nose and tail fin), so rho >= 8/16.5 gives 8 pixels."""
    from fishrl.config import check_fish_drawn

    low, high = 8 / 16.5, 64 / 8.4
    for rho in (low, 5.0, 0.99 * high, high):
        check_fish_drawn(RenderConfig(rho=rho), 5.0, 5.0, 5.0)
        masks = BodyRenderer(RenderConfig(rho=rho)).masks(np.zeros(1), np.zeros(1))
        assert masks.sum() >= 8 and (rho == high or not masks[0, :, [0, -1]].any())  # whole: not cut at the sides
    for rho in (0.99 * low, 1.01 * high):
        with pytest.raises(ConfigError, match=r"does not draw the fish .* Choose obs.rho in \[0.485, 7.62\]"):
            check_fish_drawn(RenderConfig(rho=rho), 5.0, 5.0, 5.0)
    with pytest.raises(ConfigError, match="does not draw the fish"):  # a longer head link reaches further
        check_fish_drawn(RenderConfig(rho=5.0), 15.0, 5.0, 5.0)


def test_a_crafted_pixel_policy_drawing_no_fish_is_refused_not_a_crash(tmp_path):
    from conftest import compose_config

    from fishrl.eval_cli import run_eval
    from fishrl.train import train

    train(compose_config("train", "experiment=debug", "collector.total_frames=16"), tmp_path / "run")
    policy = torch.load(tmp_path / "run" / "checkpoints" / "policy.pt", weights_only=True)
    policy["spec"]["render"]["rho"] = 1e25
    crafted = tmp_path / "crafted.pt"
    torch.save(policy, crafted)
    cfg = compose_config("evaluate", f"policy={crafted}", "eval=yaw_manoeuvre", "eval.duration_s=2")
    with pytest.raises(ConfigError, match="obs.rho = 1e\\+25 must be"):
        run_eval(cfg, tmp_path / "eval")


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_an_interrupted_video_write_leaves_no_partial_file(tmp_path, monkeypatch, suffix):
    """Ctrl-C during an evaluation's render left a partial GIF."""
    import fishrl.render.animation as animation

    frames = np.zeros((3, 16, 16, 3), dtype=np.uint8)
    path = animation.write_video(frames, tmp_path / f"yaw_grid{suffix}")
    assert path.stat().st_size > 0 and [p.name for p in tmp_path.iterdir()] == [path.name]
    old = path.read_bytes()

    def interrupted(frames, partial, fps):
        partial.write_bytes(b"half a video")
        raise KeyboardInterrupt

    monkeypatch.setattr(animation, "_write_video", interrupted)
    with pytest.raises(KeyboardInterrupt):
        animation.write_video(frames, path)
    assert path.read_bytes() == old and [p.name for p in tmp_path.iterdir()] == [path.name]


@pytest.mark.parametrize("size", [(16, 16), (15, 21)], ids=["even", "odd"])
def test_an_mp4_is_h264_in_yuv420p_which_browsers_play(tmp_path, size):
    """OpenCV's mp4v does not play in browsers; H.264 in yuv420p does (odd sides are padded: the
    format halves both), and every frame is there."""
    import cv2

    import fishrl.render.animation as animation

    frames = np.random.default_rng(0).integers(0, 255, (7, *size, 3), dtype=np.uint8)
    path = animation.write_video(frames, tmp_path / "v.mp4")
    video = cv2.VideoCapture(str(path))
    codec = int(video.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little").decode()
    count = 0
    while video.read()[0]:
        count += 1
    assert codec in ("avc1", "h264") and count == 7
    assert int(video.get(cv2.CAP_PROP_FRAME_HEIGHT)) == size[0] + size[0] % 2


def test_a_suites_video_shows_cases_spread_over_it_each_header_inside_its_panel(monkeypatch):
    """The yaw grid's video showed its first four targets (-170 to -140 deg), and a header with the
    case and the time ran into the next panel."""
    import fishrl.render.animation as animation
    from fishrl.render.animation import PANEL, frame_label, rollout_frames

    b, steps = 36, 3
    frames = {k: np.zeros((steps, b)) for k in ("x", "y", "theta", "theta_error", "theta_target", "psi1", "psi2")}
    frames["theta"][:] = np.radians(np.arange(-170, 190, 10))  # each fish faces its own target
    names = [f"target {t} deg" for t in range(-170, 190, 10)]
    seen, real = [], animation.world_panel

    def panel(path, pose, *args, **kwargs):
        seen.append(round(np.degrees(pose[2])))
        return real(path, pose, *args, **kwargs)

    monkeypatch.setattr(animation, "world_panel", panel)
    video = rollout_frames(frames, np.arange(steps) * 0.5, names)
    assert seen[:4] == [-170, -50, 60, 180] and video.shape[2] == 4 * PANEL
    header = np.zeros((PANEL, PANEL, 3), np.uint8)
    animation._label(header, frame_label("target -170 deg", 60.0, 1.0))
    assert header[:, -3:].max() == 0  # nothing drawn at the panel's right edge


def _camera_pixel(x_cm: float, y_cm: float, size: int = 128, rho: float = 4.0) -> tuple[int, int]:
    """The (row, column) of the camera pixel holding the point (x, y) cm from the fish."""
    return int(math.floor(size / 2 - y_cm * rho)), int(math.floor(x_cm * rho + size / 2))


@pytest.mark.parametrize("frame", ["ego", "world"])
def test_the_camera_draws_the_ray_along_the_heading_to_hold_in_its_frame(renderer, frame):
    """theta = 0.7 rad, theta* = 1.2 rad: the ego frame (the fish's head to the right) draws the ray
    at theta_e = 0.5 rad, the world frame (north up) at theta* = 1.2 rad; beyond the nose only the
    ray is drawn, and never at the other frame's angle."""
    from fishrl.config import CameraConfig
    from fishrl.render.camera import CameraRenderer

    camera = CameraRenderer(128, CameraConfig(frame=frame, rho=4.0, ray_cm=15.0))
    outline = renderer.polygons(np.zeros(1), np.zeros(1))
    mask = camera.masks(outline, np.array([0.7]), np.zeros((1, 0, 2)), np.array([1.2]))[0]
    drawn, other = (0.5, 1.2) if frame == "ego" else (1.2, 0.5)

    def near(r: float, angle: float) -> np.ndarray:  # the 3 x 3 pixels about the point: a line's pixels
        row, col = _camera_pixel(r * math.cos(angle), r * math.sin(angle))
        return mask[row - 1 : row + 2, col - 1 : col + 2]

    for r in (11.0, 13.0, 14.5):
        assert near(r, drawn).any() and not near(r, other).any()
    assert not near(16.0, drawn).any()  # ray_cm long


def test_the_camera_ray_straight_ahead_is_drawn_dark_through_the_body(renderer):
    """On target (theta_e = 0) the ray runs through the head: it is inverted there, not lost in it."""
    from fishrl.config import CameraConfig
    from fishrl.render.camera import CameraRenderer

    camera = CameraRenderer(128, CameraConfig(frame="ego", rho=4.0))
    outline = renderer.polygons(np.zeros(1), np.zeros(1))
    on = camera.masks(outline, np.zeros(1), np.zeros((1, 0, 2)), np.zeros(1))[0]
    body = camera.masks(outline, np.zeros(1), np.zeros((1, 0, 2)), np.full(1, math.pi))[0]
    assert body[_camera_pixel(5.0, 0.0)] == 1 and on[_camera_pixel(5.0, 0.0)] == 0
    assert on[_camera_pixel(5.0, 1.0)] == 1  # the body beside the ray
    assert on[_camera_pixel(11.0, 0.0)] == 1  # beyond the nose


@pytest.mark.parametrize("frame, expect", [("ego", (0.0, 10.0)), ("world", (-10.0, 0.0))])
def test_the_camera_draws_the_recent_path_in_its_frame(renderer, frame, expect):
    """A fish heading north (theta = pi/2) that was 10 cm west: north-up, the dot is 10 cm left;
    turned with the fish (head to the right), it is 10 cm up, on its left side."""
    from fishrl.config import CameraConfig
    from fishrl.render.camera import CameraRenderer

    camera = CameraRenderer(128, CameraConfig(frame=frame, rho=4.0, ray_cm=1.0))
    outline = renderer.polygons(np.zeros(1), np.zeros(1)) * 0.01  # a speck at the centre
    mask = camera.masks(outline, np.array([math.pi / 2]), np.array([[[-10.0, 0.0]]]), np.array([math.pi / 2]))[0]
    row, col = _camera_pixel(*expect)
    assert mask[row - 1 : row + 1, col - 1 : col + 1].all()  # a 2 x 2 dot
    assert mask.sum() <= 4 + 8  # the dot, the speck and the 1 cm ray: nothing else
