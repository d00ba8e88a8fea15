"""Start-up: what a process loads, and the ahead-of-time kernels (bitwise the JIT's, used only when exact).

No timings here (``benchmarks/startup.py`` measures them): these are the properties the fast start-up
rests on. ``import gelato`` and ``gelato --help`` load neither numba nor matplotlib; with the compiled
module in place a whole ``gelato reshape`` does not import numba, nor the certified stage's solvers when
the band's rounds succeed; every twin gives bitwise the answer of
numba's JIT on the same arguments, and refuses arguments it was not compiled for.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gelato.engine import EngineConfig, build_fields
from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Plane, Pose, Sphere, _jit, kernel_cache
from gelato.geometry import kernels as gk
from gelato.scene import Scene, SceneObject

ROOT = Path(__file__).resolve().parents[1]


def _modules_after(code: str, env: dict[str, str] | None = None) -> set[str]:
    """The modules loaded by a fresh interpreter after running ``code``."""
    probe = code + "\nimport sys, json; print(json.dumps(sorted(sys.modules)))"
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env={**os.environ, **(env or {})}
    )
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stdout.strip().splitlines()[-1]))


def _heavy(modules: set[str]) -> set[str]:
    return {m for m in modules if m.split(".")[0] in ("numba", "llvmlite", "matplotlib")}


def test_import_gelato_loads_neither_numba_nor_matplotlib() -> None:
    assert _heavy(_modules_after("import gelato")) == set()


def test_gelato_help_loads_neither_numba_nor_matplotlib() -> None:
    code = (
        "from gelato.cli.main import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "try:\n    main(['reshape', '--help'])\nexcept SystemExit:\n    pass\n"
    )
    assert _heavy(_modules_after(code)) == set()


@pytest.fixture(scope="module")
def twins() -> Any:
    """The compiled module of the current kernels (built here if missing; skipped where it cannot be)."""
    if not kernel_cache.enabled():
        pytest.skip(kernel_cache.status())
    module = kernel_cache.build()
    if module is None:
        pytest.skip(kernel_cache.status())
    return module


def test_a_warm_reshape_does_not_import_numba(twins: Any, tmp_path: Path) -> None:
    code = (
        "import gelato.demo as d, json, pathlib\n"
        f"p = pathlib.Path({str(tmp_path)!r})\n"
        "(p / 's.json').write_text(json.dumps(d.demo_sample().raw))\n"
        "from gelato.cli.main import main\n"
        "try:\n    main(['reshape', str(p / 's.json'), '--out', str(p / 'o.json'), '-q'])\n"
        "except SystemExit as e:\n    assert e.code in (0, 3), e.code\n"
    )
    modules = _modules_after(code)
    assert (tmp_path / "o.json").is_file()
    assert _heavy(modules) == set()
    # the band's rounds succeed here: the certified stage's solvers (about 0.4 s of imports) stay unloaded
    assert {
        m for m in modules if m.split(".")[0] in ("osqp", "clarabel") or m.startswith("scipy.sparse")
    } == set()


def test_the_jit_and_the_twins_write_the_same_result_file(twins: Any, tmp_path: Path) -> None:
    from gelato.demo import demo_sample

    sample = tmp_path / "s.json"
    sample.write_text(json.dumps(demo_sample().raw))
    outs = {}
    for mode in ("1", "0"):
        out = tmp_path / f"o{mode}.json"
        cmd = [sys.executable, "-m", "gelato", "reshape", str(sample), "--out", str(out), "-q"]
        done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "GELATO_AOT": mode})
        assert done.returncode in (0, 3), done.stderr
        data = json.loads(out.read_text())
        data.pop("elapsed_s")
        outs[mode] = data
    assert outs["1"] == outs["0"]


# -- each twin against numba's JIT, bitwise ----------------------------------------------------------
def _scene() -> Scene:
    def at(x: float, y: float, z: float, yaw: float = 0.0) -> Pose:
        return Pose(position=[x, y, z], quaternion_xyzw=[0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)])

    return Scene(
        (
            SceneObject("table", Cuboid(size=(1.2, 0.8, 0.04), pose=at(0.0, 0.3, 0.72))),
            SceneObject("bowl", Cylinder(radius=0.08, height=0.06, pose=at(0.1, 0.25, 0.77, 0.3))),
            SceneObject("vase", Sphere(radius=0.06, pose=at(-0.4, 0.1, 0.86))),
            SceneObject("cone", Cone(radius=0.05, height=0.12, pose=at(0.35, 0.45, 0.8, 1.0))),
            SceneObject("pill", Capsule(radius=0.03, height=0.1, pose=at(-0.2, 0.5, 0.8, 2.0))),
            SceneObject("tray", Plane(size=(0.3, 0.2), pose=at(0.3, 0.0, 0.745))),
        )
    )


CONSTRAINTS: list[list[dict[str, Any]]] = [
    [{"type": "distance", "direction": "closer", "target": "bowl", "intensity": 1.5}],
    [{"type": "distance", "direction": "farther", "target": "vase"}, {"type": "above", "target": "table"}],
    [{"type": "cartesian", "direction": "right", "amount": 0.1}, {"type": "speed", "direction": "slower"}],
    [{"type": "speed", "direction": "faster", "target": "cone"}, {"type": "below", "target": "tray"}],
]


def _path(rng: np.random.Generator, n: int) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    xyz = np.column_stack([-0.7 + 1.4 * s, 0.1 + 0.3 * s, 0.9 + 0.05 * np.sin(6 * s)])
    w = np.column_stack([xyz + rng.normal(0.0, 0.02, xyz.shape), 0.2 + 0.05 * rng.random(n)])
    w.setflags(write=False)
    return w


def _bits(value: Any) -> Any:
    """A value's exact bits: arrays as (dtype, shape, bytes), tuples element by element."""
    if isinstance(value, tuple):
        return tuple(_bits(v) for v in value)
    if isinstance(value, np.ndarray):
        return (value.dtype.str, value.shape, value.tobytes())
    return np.asarray(value).tobytes() if isinstance(value, float) else value


def _copy(args: tuple[Any, ...]) -> tuple[Any, ...]:
    """Fresh copies of the array arguments (same values, same read-only flags)."""
    out = []
    for a in args:
        if isinstance(a, np.ndarray):
            c = a.copy()
            c.setflags(write=a.flags.writeable)
            a = c
        out.append(a)
    return tuple(out)


def _run_both(twins: Any, name: str, args: tuple[Any, ...]) -> None:
    """Call twin and JIT on copies of the same arguments; results and outputs must match bitwise."""
    args_twin, args_jit = _copy(args), _copy(args)
    assert kernel_cache.lookup(name, args_twin) is not None, f"the twin of {name} refuses these arguments"
    got = getattr(twins, name)(*args_twin)
    want = _jit.exported()[name].dispatcher(*kernel_cache.jit_arguments(name, args_jit))
    assert _bits(got) == _bits(want)
    for a, b in zip(args_twin, args_jit, strict=True):
        assert _bits(a) == _bits(b)


@pytest.mark.parametrize("constraints", CONSTRAINTS, ids=lambda c: "+".join(x["type"] for x in c))
def test_engine_twins_match_the_jit(twins: Any, constraints: list[dict[str, Any]]) -> None:
    cfg = EngineConfig()
    scene = _scene()
    fields = build_fields(scene, constraints, cfg)
    rng = np.random.default_rng(7)
    for n in (2, 40, 150):
        w0 = _path(rng, n)
        gains = (cfg.k, cfg.k_ang, cfg.k_self, cfg.k_speed, cfg.k_obstacle, cfg.eta)
        limits = (cfg.iterations, cfg.tolerance, cfg.max_step_m, n % 2 == 0)
        solve = (w0, fields.table(), fields.geometry, *gains, *limits, np.empty_like(w0), np.zeros(5))
        _run_both(twins, "solve_loop", solve)
        forces = (w0.copy(), w0, fields.table(), fields.geometry, cfg.k_self, cfg.k_obstacle)
        _run_both(twins, "external_forces", forces)
        p = np.ascontiguousarray(w0[:, :3])
        exempt = np.zeros(n, dtype=np.bool_)
        exempt[0] = True
        movable = ~exempt
        _run_both(twins, "clearance_scan", (p, fields.safety_geometry, 0.02, 0.005, exempt))
        _run_both(twins, "repair", (p, movable, exempt, fields.safety_geometry, 0.05, 0.005, 8))


def test_geometry_twins_match_the_jit(twins: Any) -> None:
    scene = _scene()
    rng = np.random.default_rng(11)
    points = np.ascontiguousarray(rng.uniform([-0.8, -0.3, 0.6], [0.8, 0.9, 1.0], (500, 3)))
    points[:7] = [o.primitive.position for o in scene.objects] + [[0.3, 0.0, 0.745]]  # centres, a surface
    codes, params, Rs, ts = scene.kernel_arrays()
    n, m = len(points), len(scene.objects)
    outputs = (np.empty((n, m, 3)), np.empty((n, m, 3)), np.empty((n, m)))
    _run_both(twins, "query_scene", (codes, params, Rs, ts, points, *outputs))
    for obj in scene.objects:
        prim = obj.primitive
        pose = (prim.code, prim.kernel_params, prim.pose.R_world_local, prim.pose.position, points)
        none3, none1 = np.empty((0, 3)), np.empty(0)
        _run_both(twins, "points_all", (*pose, np.empty((n, 3)), np.empty((n, 3)), np.empty(n)))
        _run_both(twins, "points_closest", (*pose, np.empty((n, 3)), none3, none1))
        _run_both(twins, "points_distance", (*pose, none3, none3, np.empty(n)))


def test_a_twin_refuses_arguments_it_was_not_compiled_for(twins: Any) -> None:
    geo = build_fields(_scene(), CONSTRAINTS[0], EngineConfig()).safety_geometry
    p = np.zeros((4, 3))
    exempt = np.zeros(4, dtype=np.bool_)
    assert kernel_cache.lookup("clearance_scan", (p, geo, 0.02, 0.005, exempt)) is not None
    wide = np.zeros((4, 6))
    refused = [
        (wide[:, :3], geo, 0.02, 0.005, exempt),  # not C-contiguous
        (p.astype(np.float32), geo, 0.02, 0.005, exempt),  # another dtype
        (p[None], geo, 0.02, 0.005, exempt),  # another number of dimensions
        (p, geo, 1, 0.005, exempt),  # an int where the kernel takes a float (numba would type it int64)
        (p, geo, 0.02, 0.005),  # an argument short
        (p.tolist(), geo, 0.02, 0.005, exempt),  # not an array
    ]
    for args in refused:
        assert kernel_cache.lookup("clearance_scan", args) is None
    readonly = p.copy()
    readonly.setflags(write=False)
    movable = np.ones(4, dtype=np.bool_)
    assert kernel_cache.lookup("repair", (readonly, movable, exempt, geo, 0.05, 0.005, 8)) is None
    assert kernel_cache.lookup("repair", (p, movable, exempt, geo, 0.05, 0.005, True)) is None  # bool != int


def test_a_refused_call_still_answers_through_numba(twins: Any) -> None:
    """A non-contiguous batch takes numba's dispatcher and gives the twin's answer for the same points."""
    prim = _scene().objects[1].primitive
    wide = np.random.default_rng(3).uniform(-0.5, 0.5, (50, 6))
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    n = len(wide)
    args = (prim.code, prim.kernel_params, prim.pose.R_world_local, prim.pose.position)
    sd_strided, sd_twin = np.empty(n), np.empty(n)
    gk._POINTS_LOOPS[gk.MODE_DISTANCE, False](*args, strided, np.empty((0, 3)), np.empty((0, 3)), sd_strided)
    twins.points_distance(*args, np.ascontiguousarray(strided), np.empty((0, 3)), np.empty((0, 3)), sd_twin)
    assert sd_strided.tobytes() == sd_twin.tobytes()


def test_the_cache_folder_follows_numba_cache_dir(tmp_path: Path) -> None:
    code = "from gelato.geometry import kernel_cache as k; print(k.cache_dir()); print(k.module_path())"
    done = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)},
    )
    folder, module = done.stdout.split()
    assert Path(folder) == tmp_path / "gelato" and Path(module).parent == tmp_path / "gelato"
    assert Path(module).name.startswith("_gelato_kernels_")


def test_gelato_aot_0_turns_the_twins_off() -> None:
    code = "from gelato.geometry import kernel_cache as k; print(k.enabled(), k.lookup('repair', ()))"
    for value, expected in (("0", "False None"), ("off", "False None")):
        env = {**os.environ, "GELATO_AOT": value}
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
        assert done.stdout.strip() == expected, done.stderr


def test_a_process_without_the_engine_can_compile_the_reshape_kernels(tmp_path: Path) -> None:
    """``gelato register`` never imports the engine; the first-run compile must still find its kernels."""
    code = (
        "import sys\n"
        "import gelato.geometry.kernels\n"
        "assert 'gelato.engine.kernels' not in sys.modules\n"
        "from numba.core.dispatcher import Dispatcher\n"
        "Dispatcher.compile = lambda self, sig: None  # the names and the locks, not the compile\n"
        "from gelato.geometry import kernel_cache as k\n"
        "k.cache_dir().mkdir(parents=True)\n"
        "done = k._compile_jit('test', list(k._RUN_ORDER))\n"
        "print(sorted(done))\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(sorted(kernel_cache._RUN_ORDER))
