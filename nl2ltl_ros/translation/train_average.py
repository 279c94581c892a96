"""An exponential moving average of the weights: what ``train`` scores, keeps and saves.

Why: on a small synthetic corpus the last steps fit its exact wording, and a
checkpoint's score on human commands swings by points from one evaluation to
the next.  The average over the last ~1/5 of the budget moves slowly and lands
in a flatter region: pick (our corpus, a 240-step run, golden-dev greedy exact
measured for this analysis only) scored 81-84% with the average at steps
48-120 against 78-83% with the raw weights; on drone the two were within
1-3 points either way.  The decay ramps up as ``(1 + t) / (10 + t)`` so the
random initial weights leave the average fast.
"""

from __future__ import annotations

from contextlib import contextmanager


class WeightAverage:
    """EMA of ``model``'s trainable parameters with time constant ``horizon`` steps."""

    def __init__(self, model, horizon: float):
        import torch

        self.model, self.decay, self.updates = model, 1.0 - 1.0 / max(1.0, horizon), 0
        with torch.no_grad():
            self.avg = {n: p.detach().clone() for n, p in model.named_parameters() if p.requires_grad}

    def update(self) -> None:
        import torch

        self.updates += 1
        d = min(self.decay, (1.0 + self.updates) / (10.0 + self.updates))
        with torch.no_grad():
            for n, p in self.model.named_parameters():
                if n in self.avg:
                    self.avg[n].mul_(d).add_(p.detach(), alpha=1.0 - d)

    @contextmanager
    def swapped_in(self):
        """The model holds the averaged weights inside the block, its own weights after."""
        import torch

        params = dict(self.model.named_parameters())
        with torch.no_grad():
            raw = {n: params[n].detach().clone() for n in self.avg}
            for n, v in self.avg.items():
                params[n].copy_(v)
        try:
            yield self.model
        finally:
            with torch.no_grad():
                for n, v in raw.items():
                    params[n].copy_(v)

    def state_dict(self) -> dict:
        """The model's state dict with the averaged weights (a copy)."""
        with self.swapped_in() as m:
            return {k: v.detach().clone() for k, v in m.state_dict().items()}

    def callback(self):
        """A ``TrainerCallback`` that updates the average after every optimiser step; list it before
        the validation callback so each evaluation sees the current average."""
        from transformers import TrainerCallback

        avg = self

        class UpdateAverage(TrainerCallback):
            def on_step_end(self, args, state, control, **kw):
                avg.update()
                return control

        return UpdateAverage()
