"""Mutation testing of the conformance kit: generic operators on a plugin's source.

Operators (on the AST of the functions named): swap ``+``/``-``, swap ``*``/``/``, swap
``<``/``<=`` (and ``>``/``>=``), perturb a numeric constant, swap the arguments of
``atan2``, drop a unary minus. A mutant counts when the brute-force oracle proves it
wrong: ``n`` random joint vectors in the ranges, their frames by FK, and the mutant must
give back the original joints among its reached configurations, with every OK
configuration reproducing its target (1e-4 mm / 1e-4 rad: far above rounding). The kill
rate is the share of those mutants that ``check_kinematics`` fails; mutants the kit fails
and the oracle does not are listed for a look (an edge bug, or a false alarm).
"""

from __future__ import annotations

import ast
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["OPERATORS", "Site", "kernel_plugin", "kernel_plugin_source", "mutants", "mutate",
           "numerical_oracle", "oracle", "run_mutants"]

SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult}
CMP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt}
OPERATORS = ("swap +/-", "swap */ /", "swap < / <=", "perturb constant", "swap atan2 args",
             "drop unary minus")


@dataclass(frozen=True)
class Site:
    """One place a mutation applies: the operator, the n-th matching node, its line."""

    operator: str
    index: int
    line: int
    function: str

    @property
    def name(self) -> str:
        """Unique among a plugin's sites: a line may hold several of one kind."""
        return f"{self.operator} in {self.function} (line {self.line}, site {self.index})"


def _kind(node: ast.AST) -> str | None:
    if isinstance(node, ast.BinOp) and type(node.op) in (ast.Add, ast.Sub):
        return "swap +/-"
    if isinstance(node, ast.BinOp) and type(node.op) in (ast.Mult, ast.Div):
        return "swap */ /"
    if isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in CMP:
        return "swap < / <="
    if isinstance(node, ast.Constant) and type(node.value) in (int, float) \
            and not isinstance(node.value, bool):
        return "perturb constant"
    if isinstance(node, ast.Call) and len(node.args) == 2 and (
            (isinstance(node.func, ast.Attribute) and node.func.attr == "atan2")
            or (isinstance(node.func, ast.Name) and node.func.id == "atan2")):
        return "swap atan2 args"
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return "drop unary minus"
    return None


def _walk(tree: ast.Module, functions: Sequence[str]) -> list[tuple[ast.AST, str]]:
    """Every mutable node inside the named top-level functions, in source order."""
    out = []
    for fn in tree.body:
        if isinstance(fn, ast.FunctionDef) and fn.name in functions:
            for node in ast.walk(fn):
                if _kind(node) is not None:
                    out.append((node, fn.name))
    return out


def mutants(source: str, functions: Sequence[str]) -> list[Site]:
    """Every mutation site of ``source`` inside ``functions``."""
    tree = ast.parse(source)
    return [Site(str(_kind(n)), i, getattr(n, "lineno", 0), f)
            for i, (n, f) in enumerate(_walk(tree, functions))]


def mutate(source: str, functions: Sequence[str], site: Site) -> str:
    """The source with the one mutation of ``site`` applied."""
    tree = ast.parse(source)
    node, _ = _walk(tree, functions)[site.index]
    if isinstance(node, ast.BinOp):
        node.op = SWAP[type(node.op)]()
    elif isinstance(node, ast.Compare):
        node.ops = [CMP[type(node.ops[0])]()]
    elif isinstance(node, ast.Constant):
        v = node.value
        node.value = (v + 1) if isinstance(v, int) else (v * 1.01 if v != 0 else 0.01)
    elif isinstance(node, ast.Call):
        node.args = node.args[::-1]
    elif isinstance(node, ast.UnaryOp):
        parent = _parent(tree, node)
        for field, value in ast.iter_fields(parent):
            if value is node:
                setattr(parent, field, node.operand)
            elif isinstance(value, list):
                setattr(parent, field, [node.operand if x is node else x for x in value])
    return ast.unparse(ast.fix_missing_locations(tree))


def _parent(tree: ast.AST, child: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        for c in ast.iter_child_nodes(node):
            if c is child:
                return node
    raise ValueError("node not in tree")


def oracle(host: Any, number: int, n: int = 10000, seed: int = 0) -> str:
    """Brute force: "" when ``n`` random round trips hold, else what went wrong."""
    from ..frames import rotation_angle
    from ..warnings import Warn
    from ._base import answer_frames
    from .strategies import sampling_box

    r = host.robot
    rng = np.random.default_rng(seed)
    lo, hi = sampling_box(r)
    Q = rng.uniform(lo, hi, (n, r.dofs))
    T = host.forward(Q)
    try:
        res = host.inverse(T, number=number)
    except Exception as exc:  # a mutant may break anything
        return f"error: {str(exc).splitlines()[0][:100]}"
    q, w = res.q, res.warnings
    reached = np.isin(w, [int(Warn.OK), int(Warn.SINGULAR), int(Warn.SWE_EXCEED)])
    d = np.abs(q - Q[:, None, :])
    d = np.where(r.rotary, np.abs(np.angle(np.exp(1j * (q - Q[:, None, :])))), d)
    found = (np.nan_to_num(d, nan=np.inf).max(axis=-1) < 1e-6) & reached
    if not found.any(axis=1).all():
        i = int(np.flatnonzero(~found.any(axis=1))[0])
        return f"round trip {i}: the original joints are not among the reached configurations"
    ok = (w == int(Warn.OK)) & np.all(np.isfinite(q), axis=-1)
    if ok.any():
        F = answer_frames(host, q[ok])
        Tt = np.broadcast_to(T[:, None], (*q.shape[:2], 4, 4))[ok]
        dp = np.linalg.norm(F[:, :3, 3] - Tt[:, :3, 3], axis=1)
        da = rotation_angle(F, Tt) if r.dofs >= 4 else np.zeros(len(F))
        if (dp > 1e-4).any() or (da > 1e-4).any():
            return f"an OK configuration misses its target by {dp.max():.3g} mm"
    return ""


def numerical_oracle(host: Any, number: int, n: int = 10000, seed: int = 0) -> str:
    """Brute force for a numerical solver (one answer, its declared tolerance): "" when
    every one of ``n`` random reachable targets, solved from where the host stands, is
    reached and every OK answer reproduces its target within the slot's declared
    tolerance (built-in 14 solves all 10,000 on the KR 125/2 and the UR5), else what
    went wrong."""
    from ..frames import rotation_angle
    from ..warnings import Warn
    from ._base import answer_frames, profile_of
    from .strategies import sampling_box

    r = host.robot
    rng = np.random.default_rng(seed)
    lo, hi = sampling_box(r)
    T = host.forward(rng.uniform(lo, hi, (n, r.dofs)))
    try:
        res = host.inverse(T, number=number)
    except Exception as exc:  # a mutant may break anything
        return f"error: {str(exc).splitlines()[0][:100]}"
    w = res.warnings[:, 0]
    reached = np.isin(w, [int(Warn.OK), int(Warn.SINGULAR), int(Warn.SWE_EXCEED)])
    if not reached.all():
        return f"target {int(np.flatnonzero(~reached)[0])}: a reachable target is Unreach"
    mm, rad = profile_of(host, number).tolerance_for(r) or (1e-6, 1e-6)
    q = res.q[:, 0]
    ok = (w == int(Warn.OK)) & np.all(np.isfinite(q), axis=-1)
    if not np.all(np.isfinite(q[reached])):
        return "a reached answer has joints that are not finite"
    if not bool(np.all(r.within_range(q[reached]))):
        return "a reached answer lies outside the travel ranges"
    if ok.any():
        F = answer_frames(host, q[ok])
        dp = np.linalg.norm(F[:, :3, 3] - T[ok][:, :3, 3], axis=1)
        da = rotation_angle(F, T[ok])
        if (dp > mm * (1 + 1e-6)).any() or (da > rad * (1 + 1e-6)).any():
            return (f"an OK answer misses its target by {dp.max():.3g} mm / {da.max():.3g} "
                    f"rad (declared {mm:g} mm / {rad:g} rad)")
    return ""


def kernel_plugin_source() -> str:
    """Built-in 14's kernel (er_dvlp/_kernels/numerical.py) as one plugin file on slot 2
    with 14's profile, for the generic operators (its functions: ``_lm``, ``_in_range``,
    ``_judge``, ``solve``, ...); compiled once per mutant (no cache)."""
    from .._kernels import numerical as kernel

    src = Path(kernel.__file__).read_text(encoding="utf-8")
    src = src.replace("from .chain import", "from er_dvlp._kernels.chain import")
    src = src.replace("cache=True", "cache=False")
    return src + '''

import er_dvlp as _er
from er_dvlp.context import current as _current
from er_dvlp.solvers import numerical as _nm


def _inverse_batch(T):
    robot = _current().robot
    opt = _nm.NumericalOptions.from_robot(robot)
    T = np.ascontiguousarray(T, dtype=np.float64)
    q0 = np.ascontiguousarray(np.broadcast_to(_er.inq_q_solut(), (len(T), robot.dofs)))
    q, stats = solve(robot._packed, T, q0, _nm._kernel_params(robot, opt))
    w = np.where(stats[:, 0] != 0.0, _er.WARN_OK, _er.WARN_UNREACH).astype(np.int64)
    return q[:, None, :], w[:, None]


def _inverse(bTt):
    q, w = _inverse_batch(np.asarray(bTt)[None])
    return [(q[0, 0], int(w[0, 0]))]


@_er.hookimpl
def er_register_kinematics(register):
    register(slot=2, name="14's kernel as a plugin", inverse=_inverse, configs=1,
             inverse_batch=_inverse_batch, profile=_nm.PROFILE)
'''


def run_mutants(source: str, functions: Sequence[str], robot: str | Path, number: int,
                sample: int | None = None, seed: int = 0, oracle_n: int = 10000,
                check: Callable[[Path], Any] | None = None,
                oracle_fn: Callable[[Any, int, int, int], str] | None = None
                ) -> list[dict[str, Any]]:
    """Oracle and kit on a sample of the mutants of ``source``; a row per mutant:
    site, oracle verdict ("" = not proven wrong), kit verdict (the failing property or
    "" when it passes). ``check(path)`` runs the kit on a plugin file (default:
    ``check_kinematics`` at the default budget); ``oracle_fn`` decides what is proven
    wrong (default :func:`oracle`; :func:`numerical_oracle` for a numerical solver)."""
    from ..host import Host
    from . import check_kinematics

    sites = mutants(source, functions)
    rng = np.random.default_rng(seed)
    if sample is not None and sample < len(sites):
        sites = [sites[i] for i in sorted(rng.choice(len(sites), sample, replace=False))]

    def default_check(path: Path) -> Any:
        return check_kinematics(robot, number, plugins=[path], entry_points=False,
                                stop_on_failure=True)

    check = check or default_check
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, site in enumerate(sites):
            path = Path(tmp) / f"mutant_{k}.py"
            path.write_text(mutate(source, functions, site), encoding="utf-8")
            try:
                host = Host(robot, plugins=[path], entry_points=False)
                verdict = (oracle_fn or oracle)(host, number, oracle_n, seed)
            except Exception as exc:
                verdict = f"error: {str(exc).splitlines()[0][:100]}"
            try:
                report = check(path)
                kit = "" if report.passed else report.failures[0].name
            except Exception as exc:
                kit = f"error: {type(exc).__name__}"
            rows.append({"site": site.name, "operator": site.operator, "oracle": verdict,
                         "kit": kit})
    return rows


#: The plugin shim :func:`kernel_plugin` appends to a built-in solver's kernel source.
_KERNEL_SHIM = """

# --- the kernel as a plugin (er_dvlp.testing._mutation.kernel_plugin) ---
from types import SimpleNamespace as _NS

from er_dvlp.hookspecs import hookimpl as _hookimpl
from er_dvlp.solvers import {solver} as _solver
from er_dvlp.solvers._common import run_kernel as _run
from er_dvlp.solvers._common import single_and_batch as _single_and_batch
from er_dvlp.solvers._common import targets as _targets

_K = _NS(CONFIGS=CONFIGS, DOFS=DOFS, GRAIN=GRAIN, solve=solve, solve_range=solve_range)


def _batch(robot, T):
    return _run(_K, _targets(robot, T, {slot}), _solver.params(robot))


_inverse, _inverse_batch = _single_and_batch(_batch)


@_hookimpl
def er_register_kinematics(register):
    register(slot={slot}, name="kernel of " + _solver.NAME, inverse=_inverse,
             configs=CONFIGS, inverse_batch=_inverse_batch, labels=_solver.CONFIG_LABELS)
"""


def kernel_plugin(kernel: str, solver: str, slot: int) -> str:
    """The source of built-in kernel module ``er_dvlp._kernels.<kernel>`` as a plugin file
    on ``slot``, so that :func:`mutate` can plant bugs in a compiled solver: its own
    functions stay numba functions (compiled when the plugin loads, without numba's
    cache or threads), the shared scalar helpers come from the installed package, and
    the parameter array from ``er_dvlp.solvers.<solver>.params`` (the layout is the
    module's constants, which the operators leave alone: they change only functions)."""
    from .._kernels import _HERE

    src = (_HERE / f"{kernel}.py").read_text(encoding="utf-8")
    for dep in ("_scalar", "host"):  # the kernel's imports of its sibling modules
        src = src.replace(f"from .{dep} import", f"from er_dvlp._kernels.{dep} import")
    src = src.replace("cache=True", "cache=False").replace("parallel=True", "parallel=False")
    return src + _KERNEL_SHIM.format(solver=solver, slot=slot)
