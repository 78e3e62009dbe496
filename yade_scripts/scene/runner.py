"""The stage runner: how every stage of a yade script steps the scene.

One :class:`StageRunner` per stage (deposit, unloading, final settling, lift, heap) owns what
all stages share: ``O.run`` in chunks of ~2 s of wall time (so that progress lines stay
frequent on a 90,000-sphere scene and a Ctrl-C is answered within seconds), the smoothed step
rate, a progress line at least every ``run.progress_interval_s`` s of wall time, a checkpoint
every ``run.checkpoint_interval_s`` s (0 = never; scene/checkpoint.py writes it) and the wall
time carried in the checkpointed ``state["wall_time"]`` (s), so that a resumed run reports the
wall time of all its sessions, and per stage label the steps and wall time it took
(``state["stages"]``, also checkpointed: meta.yaml ``performance.stages``, the per-stage record a
paper-scale build's benchmark reads). What a stage does between chunks (the equilibrium criterion, a
density halving, the cylinder's height) stays with the stage. Inside yade.

Example (inside yade)
---------------------
>>> runner = StageRunner(params, state, ".checkpoint", "specimen unload")     # doctest: +SKIP
>>> runner.run(5000, progress=lambda: f"step {O.iter}")                        # doctest: +SKIP
>>> runner.checkpoint_if_due()                                                 # doctest: +SKIP
"""
import sys
import time

from .checkpoint import save_checkpoint

#: wall time (s) of one chunk of steps once the step rate is known; the first chunk is 10 steps
CHUNK_WALL_S = 2.0


def log(msg):
    """A progress line on stdout, flushed (yade-batch logs and the launcher read it live)."""
    print(msg, flush=True)
    sys.stdout.flush()


class StageRunner:
    """Stepping, progress lines, checkpoints and wall time of one stage.

    Parameters
    ----------
    params : the resolved params (``run.progress_interval_s``, ``run.checkpoint_interval_s``).
    state : the dict carried by checkpoints; ``state["wall_time"]`` (s) is kept current.
    checkpoint_dir : folder of the checkpoint, or None (no checkpoints).
    label : the progress lines' prefix, e.g. "specimen deposit".
    """

    def __init__(self, params, state, checkpoint_dir, label):
        run = params["run"]
        self.label = label
        self.state = state
        self.checkpoint_dir = checkpoint_dir
        self.progress_interval = float(run["progress_interval_s"])
        self.checkpoint_interval = float(run["checkpoint_interval_s"]) if checkpoint_dir else 0.0
        state.setdefault("wall_time", 0.0)
        self._t_start = time.time() - state["wall_time"]
        self._t_progress = self._t_checkpoint = time.time()
        #: smoothed steps per second of wall time (None before the first chunk)
        self.rate = None

    def run(self, n, progress=None):
        """Run ``n`` steps in chunks; between chunks, a progress line ``progress()`` when due."""
        from yade import O
        target = O.iter + int(n)
        while O.iter < target:
            chunk = min(target - O.iter, 10 if not self.rate else max(1, int(CHUNK_WALL_S * self.rate)))
            t0, i0 = time.time(), O.iter
            O.run(chunk, True)
            elapsed = time.time() - t0
            self._account(O.iter - i0, elapsed)
            if elapsed > 0:
                rate = (O.iter - i0) / elapsed
                self.rate = rate if self.rate is None else 0.7 * self.rate + 0.3 * rate
            if O.iter < target:
                self.progress_if_due(progress)
        self.update_wall_time()

    def _account(self, steps, wall_s):
        """Add a chunk to this stage's record ``state["stages"][label]`` (steps, wall s)."""
        rec = self.state.setdefault("stages", {}).setdefault(self.label, {"steps": 0, "wall_s": 0.0})
        rec["steps"] += int(steps)
        rec["wall_s"] += float(wall_s)

    def update_wall_time(self):
        """``state["wall_time"]`` = wall time of this run so far, earlier sessions included (s)."""
        self.state["wall_time"] = time.time() - self._t_start
        return self.state["wall_time"]

    def progress_if_due(self, progress):
        """Print ``[label] progress()`` if run.progress_interval_s has passed since the last line."""
        if progress is not None and time.time() - self._t_progress >= self.progress_interval:
            self._t_progress = time.time()
            log(f"[{self.label}] {progress()}")

    def checkpoint_if_due(self, where=""):
        """Save the scene and the state if run.checkpoint_interval_s has passed since the last one."""
        from yade import O
        self.update_wall_time()
        if self.checkpoint_interval > 0 and time.time() - self._t_checkpoint >= self.checkpoint_interval:
            self._t_checkpoint = time.time()
            save_checkpoint(self.checkpoint_dir, self.state)
            log(f"[{self.label}] checkpoint saved at step {O.iter}{where} in {self.checkpoint_dir}")

    def steps_per_s(self):
        """The smoothed step rate, 0 before the first chunk."""
        return self.rate or 0.0
