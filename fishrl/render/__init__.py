"""Overhead images of the fish's body curvature (Eqs 19-21)."""

from fishrl.render.outline import BodyShape, body_outline
from fishrl.render.renderer import BodyRenderer, RenderConfig, overlay

__all__ = ["BodyRenderer", "BodyShape", "RenderConfig", "body_outline", "overlay"]
