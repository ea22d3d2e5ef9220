"""docs/reach.md: its sh and python blocks run, as tests/test_docs.py runs the other pages."""

from __future__ import annotations

from test_docs import ROOT, blocks, run_sh


def test_reach_page_blocks_run(tmp_path, monkeypatch):
    (tmp_path / "tutorial").symlink_to(ROOT / "tutorial")
    monkeypatch.chdir(tmp_path)
    ns: dict[str, object] = {"__name__": "__doc_page__"}
    ran = 0
    for _kind, _arg, lang, code in blocks(ROOT / "docs" / "reach.md"):
        if lang == "python":
            exec(compile(code, f"docs/reach.md:block{ran}", "exec"), ns)
            ran += 1
        elif lang == "sh":
            for line in code.splitlines():
                run_sh(line, tmp_path)
            ran += 1
    assert ran == 2
    assert (tmp_path / "kr125_z1200.png").exists() and (tmp_path / "sr6.npz").exists()
