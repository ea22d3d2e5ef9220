"""Plugin discovery and the slot registry.

Plugins come from exactly these places, in this order (docs/plugins.md):

1. the host's built-in solvers (:mod:`er_dvlp.solvers`, registered by the host itself);
2. the entry-point group ``er_dvlp`` of installed distributions (switch off with
   ``entry_points=False``, ``--no-entry-points`` or ``ER_DVLP_NO_ENTRY_POINTS=1``);
3. files or folders given as ``plugins=`` / ``--plugins PATH`` (a ``.c`` / ``.cpp`` file
   is a C plugin: :mod:`er_dvlp.cplugin`);
4. the environment variable ``ER_DVLP_PLUGINS`` (``os.pathsep``-separated);
5. the robot file's ``plugins`` list (relative to the robot file).

Nothing is imported from the working directory or ``sys.path`` by accident: a plugin
file is loaded under a private module name from its own path.
"""

from __future__ import annotations

import logging
import os
import traceback
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import pluggy

from . import hookspecs
from ._failures import mark_interrupt, short_traceback
from ._loader import load_plugin_path
from .cplugin._build import C_SUFFIXES
from .errors import PluginError
from .solvers import BUILTIN_SLOTS

__all__ = [
    "BUILTIN_SLOTS",
    "ENTRY_POINT_GROUP",
    "ENV_NO_ENTRY_POINTS",
    "ENV_PLUGINS",
    "KinematicsEntry",
    "Registry",
    "load_plugin_path",
    "make_plugin_manager",
]

NOTE_LOGGER = logging.getLogger("er_dvlp.plugins")
"""Notes about plugins (an explicit plugin taking a slot from an installed one), logged at
WARNING level once per process: without logging configured Python prints them on stderr."""

ENTRY_POINT_GROUP = "er_dvlp"
ENV_PLUGINS = "ER_DVLP_PLUGINS"
ENV_NO_ENTRY_POINTS = "ER_DVLP_NO_ENTRY_POINTS"
USER_SLOTS = range(2, 14)
MAX_SLOT = 99
#: Where a plugin came from: the host's own solvers, an installed distribution's entry
#: point, or given explicitly (``plugins=``, ``--plugins``, ``ER_DVLP_PLUGINS``, robot file).
BUILTIN, ENTRY_POINT, EXPLICIT = "built-in", "entry point", "explicit"
MAX_LABEL = 40
_NOTED: set[str] = set()


@dataclass(frozen=True)
class KinematicsEntry:
    """One line of the selection list: a solver registered on a slot.

    ``labels``: one short name per configuration (``"cfg 0"`` .. by default), as the
    plugin gave them to ``register(..., labels=[...])``; ``origin``: ``"built-in"``,
    ``"entry point"`` or ``"explicit"`` (see :mod:`er_dvlp.plugins`).
    """

    slot: int
    name: str
    inverse: Any
    configs: int
    forward: Any = None
    plugin: str = "?"
    builtin: bool = False
    #: Optional vectorised ``inverse_batch(bTt (N,4,4)) -> (q (N,K,dofs), warnings (N,K))``.
    inverse_batch: Any = None
    labels: tuple[str, ...] = ()
    origin: str = EXPLICIT
    #: what kind of solver it is (the conformance kit's profile); None: closed form
    profile: hookspecs.SolverProfile | None = None

    def __post_init__(self) -> None:
        if not self.labels and isinstance(self.configs, int) and 0 <= self.configs <= 8:
            object.__setattr__(self, "labels", tuple(f"cfg {k}" for k in range(self.configs)))

    @property
    def label(self) -> str:
        return f"{self.slot} - {self.name}"


def _check_labels(who: str, slot: int, labels: Any, configs: Any) -> tuple[str, ...]:
    if labels is None:
        return ()
    if isinstance(labels, str | bytes) or not isinstance(labels, Sequence):
        raise PluginError(f"{who}: slot {slot}: labels must be a list of strings, one per "
                          f"configuration, got {labels!r}")
    out = tuple(labels)
    if isinstance(configs, int) and len(out) != configs:
        raise PluginError(f"{who}: slot {slot}: {len(out)} labels for {configs} "
                          "configurations; give one label per configuration")
    for k, lab in enumerate(out):
        if not isinstance(lab, str) or not lab.strip() or "\n" in lab or len(lab) > MAX_LABEL:
            raise PluginError(f"{who}: slot {slot}: label {k} must be a short one-line string "
                              f"(1..{MAX_LABEL} characters), got {lab!r}")
    return out


class Registry:
    """Slots -> :class:`KinematicsEntry`, filled through the ``er_register_kinematics`` hook.

    An explicit plugin takes a slot from an entry-point plugin (``notes`` says so);
    any other pair of plugins on one slot is a :class:`~er_dvlp.PluginError`.
    """

    def __init__(self) -> None:
        self._entries: dict[int, KinematicsEntry] = {}
        self.notes: list[str] = []

    def register_from(self, plugin: str, *, builtin: bool = False,
                      origin: str | None = None) -> hookspecs.Register:
        """The ``register`` callable handed to one plugin (so errors can name it)."""
        where = origin or (BUILTIN if builtin else EXPLICIT)

        def register(slot: int, name: str, inverse: Any, configs: int,
                     forward: Any = None, inverse_batch: Any = None,
                     labels: Sequence[str] | None = None,
                     profile: hookspecs.SolverProfile | None = None) -> None:
            labs = _check_labels(f"plugin {plugin!r}", slot, labels, configs)
            if profile is not None and not isinstance(profile, hookspecs.SolverProfile):
                raise PluginError(f"plugin {plugin!r}: slot {slot}: profile must be an "
                                  f"er_dvlp.SolverProfile, got {profile!r}")
            self.add(KinematicsEntry(slot, name, inverse, configs, forward, plugin, builtin,
                                     inverse_batch, labs, where, profile))

        return register

    def add(self, e: KinematicsEntry) -> None:
        who = f"plugin {e.plugin!r}"
        if isinstance(e.slot, bool) or not isinstance(e.slot, int):
            raise PluginError(f"{who}: slot must be an integer, got {e.slot!r}")
        if not e.builtin:
            if e.slot in BUILTIN_SLOTS:
                raise PluginError(
                    f"{who}: slot {e.slot} is held by the built-in solver "
                    f"'{BUILTIN_SLOTS[e.slot]}'; user kinematics take slots 2..13 "
                    f"(or a free slot 16..{MAX_SLOT} with its own forward)")
            if not (e.slot in USER_SLOTS or 16 <= e.slot <= MAX_SLOT):
                raise PluginError(f"{who}: slot {e.slot} is out of range; user kinematics "
                                  f"take slots 2..13, or 16..{MAX_SLOT} with their own forward")
            if e.forward is not None and e.slot in USER_SLOTS:
                raise PluginError(f"{who}: slot {e.slot} uses the host's forward kinematics; "
                                  f"only a slot from 16 to {MAX_SLOT} may bring forward=")
        most = 16 if e.builtin else 8  # built-in 16 gives every solution of a 6R arm
        if isinstance(e.configs, bool) or not isinstance(e.configs, int) or \
                not 0 <= e.configs <= most:
            raise PluginError(f"{who}: slot {e.slot}: configs must be an integer 0..{most}, "
                              f"got {e.configs!r}")
        if not isinstance(e.name, str) or not e.name:
            raise PluginError(f"{who}: slot {e.slot}: name must be a non-empty string")
        if not callable(e.inverse):
            raise PluginError(f"{who}: slot {e.slot}: inverse must be callable, "
                              f"got {e.inverse!r}")
        if e.forward is not None and not callable(e.forward):
            raise PluginError(f"{who}: slot {e.slot}: forward must be callable or None")
        if e.inverse_batch is not None and not callable(e.inverse_batch):
            raise PluginError(f"{who}: slot {e.slot}: inverse_batch must be callable or None")
        old = self._entries.get(e.slot)
        if old is not None:
            if {old.origin, e.origin} == {ENTRY_POINT, EXPLICIT}:
                keep, drop = (e, old) if e.origin == EXPLICIT else (old, e)
                self.notes.append(
                    f"note: slot {e.slot}: plugin {keep.plugin!r} ({keep.name!r}, given "
                    f"explicitly) takes the slot from the installed plugin {drop.plugin!r} "
                    f"({drop.name!r})")
                self._entries[e.slot] = keep
                return
            raise PluginError(f"slot {e.slot} is registered twice: by plugin {old.plugin!r} "
                              f"({old.name!r}) and by plugin {e.plugin!r} ({e.name!r}); "
                              "move one of them to a free slot")
        self._entries[e.slot] = e

    def get(self, slot: int) -> KinematicsEntry | None:
        return self._entries.get(slot)

    def __iter__(self) -> Iterable[KinematicsEntry]:  # type: ignore[override]
        return iter(sorted(self._entries.values(), key=lambda e: e.slot))

    def __len__(self) -> int:
        return len(self._entries)


def emit_notes(notes: Iterable[str]) -> None:
    """Log each note once per process on :data:`NOTE_LOGGER` (WARNING: shown on stderr)."""
    for n in notes:
        if n not in _NOTED:
            _NOTED.add(n)
            NOTE_LOGGER.warning(n)


def _env_paths() -> list[str]:
    raw = os.environ.get(ENV_PLUGINS, "")
    return [x for x in raw.split(os.pathsep) if x.strip()]


def _as_sources(plugins: Any) -> list[Any]:
    """``plugins=``: one path or module, or a sequence of them (a str is one path).

    Refused before anything is imported: an empty (or blank) path, which would mean the
    working folder (give ``"."`` for that), bytes, ``None`` or a number among them."""
    if isinstance(plugins, str | Path | ModuleType):
        out = [plugins]
    elif plugins is None:
        return []
    elif isinstance(plugins, bytes | bytearray | memoryview):
        out = [plugins]
    else:
        try:
            out = list(plugins)
        except TypeError:
            out = [plugins]  # one plugin object
    for i, x in enumerate(out):
        at = f"plugins[{i}]" if len(out) > 1 or not isinstance(plugins, str | Path) \
            else "plugins"
        if isinstance(x, str) and not x.strip():
            raise PluginError(f"{at}: an empty plugin path ({x!r}); it would import every "
                              "*.py of the working folder. Give a plugin file or folder "
                              "(\".\" for the working folder, if you mean it)")
        if x is None or isinstance(x, bytes | bytearray | memoryview | int | float | complex):
            raise PluginError(f"{at}: a plugin path is a str or Path (or a plugin module), "
                              f"got {type(x).__name__} {x!r}"
                              + ("; decode it first" if isinstance(x, bytes) else ""))
    return out


def make_plugin_manager(
    plugins: Sequence[str | Path | ModuleType | object] | str | Path = (),
    *,
    robot_plugins: Sequence[str | Path] = (),
    entry_points: bool | None = None,
    env: bool = True,
    builtins: bool = True,
    robot_file: str | Path | None = None,
) -> pluggy.PluginManager:
    """Build a fresh plugin manager (there is no module-level one).

    ``plugins`` are paths (files or folders) or already imported modules/objects; one
    str or Path is one path. ``entry_points=None`` loads the ``er_dvlp`` entry points
    unless ``ER_DVLP_NO_ENTRY_POINTS`` is set to a non-empty value other than ``0``.
    ``robot_file`` names the file whose ``plugins`` field gave ``robot_plugins`` (for
    the messages).
    """
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    origins: dict[str, str] = {}
    if builtins:
        from . import solvers

        for mod in solvers.BUILTIN_MODULES:
            pm.register(mod, name=f"builtin:{mod.__name__.rsplit('.', 1)[-1]}")
    if entry_points is None:
        entry_points = os.environ.get(ENV_NO_ENTRY_POINTS, "") in ("", "0")
    if entry_points:
        try:
            pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
        except KeyboardInterrupt as exc:
            raise mark_interrupt(exc, f"an installed '{ENTRY_POINT_GROUP}' entry point, "
                                 "at import") from None
        except (Exception, SystemExit) as exc:
            raise PluginError(f"an installed '{ENTRY_POINT_GROUP}' entry point failed to load:"
                              f"\n{''.join(traceback.format_exception_only(type(exc), exc))}"
                              "(switch entry points off with --no-entry-points or "
                              f"{ENV_NO_ENTRY_POINTS}=1)") from None
        for plug, _dist in pm.list_plugin_distinfo():
            origins[pm.get_name(plug) or ""] = ENTRY_POINT
    sources: list[tuple[Any, str | None]] = [(x, None) for x in _as_sources(plugins)]
    if env:
        sources += [(x, f"{ENV_PLUGINS}") for x in _env_paths()]
    field = f"robot file {robot_file}: field 'plugins'" if robot_file else "the robot's plugins"
    sources += [(x, field) for x in robot_plugins]
    for src, where in sources:
        try:
            _add_source(pm, src, origins, where)
        except PluginError as exc:
            if where is None:
                raise
            raise PluginError(f"{where}: entry {str(src)!r}: {exc}") from None
    try:
        pm.check_pending()
    except pluggy.PluginValidationError as exc:
        raise PluginError(f"{exc}; the hook is called er_register_kinematics "
                          "(see `er-dvlp docs hooks`)") from None
    pm.er_dvlp_origins = origins  # type: ignore[attr-defined]
    return pm


def _add_source(pm: pluggy.PluginManager, src: Any, origins: dict[str, str],
                where: str | None) -> None:
    if isinstance(src, str | Path) and Path(src).suffix.lower() in C_SUFFIXES:
        from .cplugin import load_c_plugin  # a C/C++ file: compiled, run in a worker

        plug = load_c_plugin(src)
        if not pm.is_registered(plug):
            _register(pm, plug, plug.__name__)
            origins[plug.__name__] = EXPLICIT if where is None else f"{EXPLICIT}:{where}"
        return
    if isinstance(src, str | Path):
        for name, mod in load_plugin_path(src):
            if pm.is_registered(mod):
                continue
            _register(pm, mod, name)
            origins[name] = EXPLICIT if where is None else f"{EXPLICIT}:{where}"
            if not pm.get_hookcallers(mod):
                pm.unregister(mod)
                raise PluginError(
                    f"plugin file {name} defines no hook: decorate a function "
                    "`er_register_kinematics(register)` with @er_dvlp.hookimpl "
                    "(see `er-dvlp docs plugins`)")
    elif not pm.is_registered(src):
        name = getattr(src, "__name__", None) or repr(src)
        _register(pm, src, name)
        origins[name] = EXPLICIT
        if not pm.get_hookcallers(src):
            pm.unregister(src)
            raise PluginError(
                f"plugin {name!r} ({type(src).__name__}) defines no hook: give a plugin "
                "file or folder (str or Path), or a module with an @er_dvlp.hookimpl "
                "`er_register_kinematics(register)`")


def _register(pm: pluggy.PluginManager, obj: object, name: str) -> None:
    try:
        pm.register(obj, name=name)
    except ValueError as exc:  # name already registered
        raise PluginError(f"plugin {name!r} is given twice ({exc})") from None
    except pluggy.PluginValidationError as exc:
        raise PluginError(f"plugin {name!r}: {exc}") from None


def collect(pm: pluggy.PluginManager) -> Registry:
    """Call every plugin's ``er_register_kinematics`` and return the filled registry.

    The registry's notes (an explicit plugin taking a slot from an installed one) are
    logged once per process on :data:`NOTE_LOGGER`.
    """
    reg = Registry()
    origins: dict[str, str] = getattr(pm, "er_dvlp_origins", {})
    hook = pm.hook.er_register_kinematics
    for impl in reversed(hook.get_hookimpls()):  # registration order
        name = impl.plugin_name
        builtin = name.startswith("builtin:")
        origin = origins.get(name, EXPLICIT)
        where = origin.partition(":")[2]
        origin = BUILTIN if builtin else origin.partition(":")[0]
        try:
            impl.function(register=reg.register_from(name, builtin=builtin, origin=origin))
        except PluginError as exc:
            if not where:
                raise
            raise PluginError(f"{where}: {exc}") from None
        except KeyboardInterrupt as exc:
            raise mark_interrupt(exc, f"plugin {name!r}, in er_register_kinematics") from None
        except (Exception, SystemExit) as exc:
            what = (f"called sys.exit({exc.code!r})" if isinstance(exc, SystemExit) else
                    f"raised {type(exc).__name__}: {exc}")
            pre = f"{where}: " if where else ""
            raise PluginError(f"{pre}plugin {name!r}: er_register_kinematics {what}\n"
                              f"{short_traceback(exc, skip_first=True, only_trace=True)}"
                              .rstrip()) from None
    emit_notes(reg.notes)
    return reg
