"""Visualisation (optional): rerun recordings of worlds and plans, and live streams from the
running nodes.  Only this package imports rerun."""

from .live import LiveStream, analytics_off, open_live, parse_setting
from .rerun_viz import PlanRecording, write_plan_recording

__all__ = ["LiveStream", "PlanRecording", "analytics_off", "open_live", "parse_setting", "write_plan_recording"]
