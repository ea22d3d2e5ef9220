"""The lazy kernel loader: cache detection and a stale cache after a shared file changed."""

from __future__ import annotations

import os

import er_dvlp._kernels as kernels


def _touch(path, mtime):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("x")
    os.utime(path, (mtime, mtime))


def test_a_cache_older_than_a_shared_file_is_dropped(tmp_path, monkeypatch):
    monkeypatch.setattr(kernels, "_HERE", tmp_path)
    monkeypatch.setattr(kernels, "DEPENDS", {"k": ("_shared",)})
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "none"))
    index = tmp_path / "__pycache__" / "k.solve-10.py311.nbi"
    data = tmp_path / "__pycache__" / "k.solve-10.py311.1.nbc"
    _touch(index, 1000)
    _touch(data, 1000)
    _touch(tmp_path / "_shared.py", 900)
    assert kernels._cached("k")  # newer than what it was compiled with
    _touch(tmp_path / "_shared.py", 2000)
    assert not kernels._cached("k")
    assert not index.exists() and not data.exists()
    assert not kernels._cached("other")


def test_a_cache_under_numba_cache_dir_counts(tmp_path, monkeypatch):
    monkeypatch.setattr(kernels, "_HERE", tmp_path / "_kernels")
    (tmp_path / "_kernels").mkdir()
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    assert not kernels._cached("k")
    _touch(tmp_path / "cache" / "_kernels_0123abcd" / "k.solve-3.py311.nbi", 1000)
    assert kernels._cached("k")


def test_every_kernel_module_is_named():
    assert {"helpers", "opw", "scara"} <= set(kernels.names())
    assert not any(n.startswith("_") for n in kernels.names())


def test_depends_names_every_kernel_module_a_kernel_imports_from():
    """numba's cache only watches a kernel's own file: a cross-module import must be in
    DEPENDS so that an edit of the other file drops the cache."""
    import re

    for path in kernels._HERE.glob("*.py"):
        text = path.read_text(encoding="utf-8")
        used = set(re.findall(r"^\s*from \.(\w+) import", text, flags=re.M))
        assert used <= set(kernels.DEPENDS.get(path.stem, ())), path.name
    assert {"chain", "jacobian", "numerical", "host"} <= set(kernels.names())
