"""Visualisation (optional): rerun recordings of worlds and plans.  Only this package imports rerun."""

from .rerun_viz import PlanRecording, write_plan_recording

__all__ = ["PlanRecording", "write_plan_recording"]
