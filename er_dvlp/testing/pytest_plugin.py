"""pytest plugin (entry point ``pytest11``): conformance properties as tests.

``pytest --er-robot FILE --er-kin N [--er-plugins PATH] [--er-examples K] [--er-seed S]
[--er-sweep N] [--er-strict]`` adds one test per property to the run, with the node ids
``er[ok-reaches-target]`` ... (``pytest --er-robot FILE -k er`` runs only those); the
first of them runs the sweep. Fixtures for a user's own tests (docs/testing.md):
``er_robot`` (the robot of ``--er-robot``), ``er_host`` (a host with ``--er-plugins``) and
``er_kin`` (the slot); without ``--er-robot`` a test that asks for them is skipped.
Nothing happens unless ``--er-robot`` is given. Hypothesis keeps its files in a user
cache folder (``$XDG_CACHE_HOME/er_dvlp/hypothesis``), not in ``.hypothesis/`` of the
folder pytest runs in, unless ``--er-hypothesis-dir DIR`` says where.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

from ..formats import load_robot
from ..host import Host
from ..robot import Robot

__all__ = ["ErItem", "er_host", "er_kin", "er_robot"]


def pytest_addoption(parser: Any) -> None:
    g = parser.getgroup("er_dvlp", "er_dvlp kinematics conformance")
    g.addoption("--er-robot", metavar="FILE", help="robot file whose kinematics to check")
    g.addoption("--er-kin", type=int, metavar="N", help="slot to check (default: the file's)")
    g.addoption("--er-plugins", action="append", metavar="PATH", default=[],
                help="plugin file or folder (repeatable)")
    g.addoption("--er-examples", type=int, default=100, metavar="K",
                help="search examples per property (default 100)")
    g.addoption("--er-sweep", type=int, default=10000, metavar="N",
                help="random joint vectors of the sweep (default 10000; 0: none)")
    g.addoption("--er-seed", type=int, default=0, metavar="S", help="seed (default 0)")
    g.addoption("--er-strict", action="store_true", help="no tolerance bands")
    g.addoption("--er-hypothesis-dir", metavar="DIR",
                help="where Hypothesis keeps its files (default: a user cache folder)")


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "er_dvlp" / "hypothesis"


def pytest_configure(config: Any) -> None:
    if not config.getoption("--er-robot"):
        return
    if os.environ.get("HYPOTHESIS_STORAGE_DIRECTORY"):
        return  # the user said where
    from hypothesis.configuration import set_hypothesis_home_dir

    chosen = config.getoption("--er-hypothesis-dir")
    set_hypothesis_home_dir(str(chosen) if chosen else str(_cache_dir()))


class ErItem(pytest.Item):
    """One conformance property as a test: ``er[NAME]``."""

    def __init__(self, *, prop: str, **kw: Any) -> None:
        super().__init__(**kw)
        self.prop = prop

    def runtest(self) -> None:
        from . import PROPERTIES, CheckReport, kit_tolerance, run_property
        from ._tolerance import for_plugin

        cfg = self.config
        host, kin = _host(cfg), _kin(cfg)
        tol = for_plugin(host, kin, kit_tolerance(host, kin, strict=cfg.getoption("--er-strict")))
        res = run_property(host, kin, PROPERTIES[self.prop],
                           examples=cfg.getoption("--er-examples"),
                           seed_=cfg.getoption("--er-seed"), tol=tol, swept=_swept(cfg))
        if res.skipped:
            pytest.skip(res.skipped)
        if not res.passed:
            report = CheckReport(host.robot, kin, cfg.getoption("--er-seed"),
                                 cfg.getoption("--er-examples"),
                                 tuple(cfg.getoption("--er-plugins")), [res],
                                 robot_path=host.robot.path,
                                 flags=tuple(f"--plugins {p}"
                                             for p in cfg.getoption("--er-plugins")))
            raise _Failed(report)

    def repr_failure(self, excinfo: Any, style: Any = None) -> Any:
        if isinstance(excinfo.value, _Failed):
            from . import format_report

            return format_report(excinfo.value.report)
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Path, int, str]:
        return self.path, 0, self.name


class _Failed(Exception):  # noqa: N818  (a failed property, carried to repr_failure)
    def __init__(self, report: Any) -> None:
        super().__init__(report)
        self.report = report


def _host(config: Any) -> Host:
    if not hasattr(config, "_er_host"):
        config._er_host = Host(load_robot(config.getoption("--er-robot")),
                               plugins=config.getoption("--er-plugins"))
        from ._base import set_home

        set_home(config._er_host)  # every example starts where the host stood
    return config._er_host  # type: ignore[no-any-return]


def _kin(config: Any) -> int:
    return _host(config).entry(config.getoption("--er-kin")).slot


def _swept(config: Any) -> Any:
    """The sweep of every property, run once (by the first test that needs it)."""
    if not hasattr(config, "_er_swept"):
        from . import PROPERTIES, _sweep, kit_tolerance
        from ._tolerance import for_plugin

        n = config.getoption("--er-sweep")
        host, kin = _host(config), _kin(config)
        config._er_swept = _sweep.sweep(
            host, kin, list(PROPERTIES),
            for_plugin(host, kin, kit_tolerance(host, kin,
                                                strict=config.getoption("--er-strict"))),
            random=n, special=n // 10, seed=config.getoption("--er-seed"))
    return config._er_swept


def pytest_collection_modifyitems(session: Any, config: Any, items: list[Any]) -> None:
    if not config.getoption("--er-robot"):
        return
    from _pytest.reports import CollectReport

    from . import PROPERTIES

    new = [ErItem.from_parent(session, name=f"er[{p}]", nodeid=f"er[{p}]", prop=p)
           for p in PROPERTIES]
    items.extend(new)
    # count them in "collected N items" like collected tests
    session.ihook.pytest_collectreport(report=CollectReport(
        "er", "passed", None, new))


@pytest.fixture(scope="session")
def er_robot(request: Any) -> Robot:
    """The robot of ``--er-robot`` (skips the test without it)."""
    path = request.config.getoption("--er-robot")
    if not path:
        pytest.skip("no --er-robot FILE given")
    return load_robot(path)


@pytest.fixture(scope="session")
def er_host(request: Any, er_robot: Robot) -> Host:
    """A host of ``er_robot`` with the plugins of ``--er-plugins``."""
    return Host(er_robot, plugins=request.config.getoption("--er-plugins"))


@pytest.fixture(scope="session")
def er_kin(request: Any, er_host: Host) -> int:
    """The slot under test: ``--er-kin`` or the robot file's ``[inverse]``."""
    return er_host.entry(request.config.getoption("--er-kin")).slot
