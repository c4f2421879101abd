"""Classical controllers evaluated through the same code as learned policies."""

from fishrl.controllers.heading import StrokeHeadingController

__all__ = ["StrokeHeadingController"]
