"""cspace: configuration spaces of planar robot arms, from Python.

Load a scene, ask it for a collision checker, maps or a plan::

    import cspace, numpy as np
    scene = cspace.Scene.load("scenes/seed.toml")      # or cspace.Scene.seed()
    chk = scene.checker("exact")                        # "tree", "exact" or "parry"
    chk.collides(scene.start)                           # False
    chk.collides_many(np.random.default_rng(1).uniform(0, 2 * np.pi, (10**6, 2)))
    grid = scene.cspace_map(resolution=512)             # uint8 (512, 512), 255 free, 0 collision

The work is done by the Rust crates of the cspace workspace (the same code as the `cspace`
command line); this package converts arguments and results. Bad arguments raise ``ValueError``
naming the argument; a bad scene raises :class:`SceneError`, a failed plan :class:`PlanError`
(both ``ValueError`` subclasses). Benchmark campaigns on Dask: ``python -m cspace.campaign``.

Scenes can also be built from values, ``cspace.Scene(links=[0.25, 0.25], base=(0.5, 0.5),
circles=np.array([[x, y, r], ...]))``, validated as files are; figures are in
:mod:`cspace.plot` (matplotlib). A roadmap built once answers many queries:
``rm = cspace.Roadmap(scene, samples=1000, threads=2); rm.query(start=a, goal=b)``, its
``rm.nodes`` and ``rm.edges`` arrays for plotting.

Processes: scenes, checkers and plans pickle (to ``multiprocessing``, joblib, Dask). Parallel
calls run on a thread pool of the module's own, rebuilt in a forked child, so a
``fork``-based ``multiprocessing.Pool`` or ``os.fork()`` after a parallel call works; as with
any threaded library, the ``"spawn"`` and ``"forkserver"`` start methods are the ones to
prefer (``multiprocessing.get_context("spawn")``; the default from Python 3.14). Ctrl-C stops
a running ``Scene.plan`` and raises ``KeyboardInterrupt``.
"""

from ._cspace import (
    BACKENDS,
    DEFAULT_DEPTH,
    PALETTE,
    PLAN_DEFAULTS,
    Checker,
    Plan,
    PlanError,
    Roadmap,
    Scene,
    SceneError,
    Trajectory,
    __version__,
)

__all__ = [
    "BACKENDS",
    "DEFAULT_DEPTH",
    "PALETTE",
    "PLAN_DEFAULTS",
    "Checker",
    "Plan",
    "PlanError",
    "Roadmap",
    "Scene",
    "SceneError",
    "Trajectory",
    "__version__",
]
