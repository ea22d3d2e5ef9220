"""Issue 20, items 9, 10, 12 and 16 on robot files: every number read from a TOML, URDF or
OPW yaml file finite and in range, exact vector lengths, nesting and integer size guarded,
files larger than the limit or no regular file refused before reading; the numerical
solver's options bounded. Each refusal is one RobotFileError naming the file and field."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from conftest import ROBOTS

import er_dvlp as er
from er_dvlp._robot_dict import MAX_RESTARTS
from er_dvlp.cli import main
from er_dvlp.formats._read import MAX_FILE_BYTES
from er_dvlp.solvers.numerical import NumericalOptions

DATA = Path(__file__).parent / "data"
KR6 = (ROBOTS / "kr6_r700.toml").read_text(encoding="utf-8")
URDF = (DATA / "abb_irb2400.urdf").read_text(encoding="utf-8")
YAML = (ROBOTS / "opw_parameters_kr6_r700.yaml").read_text(encoding="utf-8")


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _refused(path, says):
    with pytest.raises(er.RobotFileError) as info:
        er.load_robot(path)
    msg = str(info.value)
    assert str(path) in msg or path.name in msg
    assert says in msg, msg
    return msg


# --- item 9 and 16: the numerical solver's options ----------------------------------


@pytest.mark.parametrize("table, says", [
    ("mask = [0, 0, 0, 0, 0, 0]", "numerical.mask"),
    ("restarts = 1000000000", "numerical.restarts"),
    ("iterations = 100000000", "numerical.iterations"),
    ("seed = -1", "numerical.seed"),
    ("weights = [0, 0, 0, 0, 0, 0]", "numerical.weights"),
    ("tol_trans = 0", "numerical.tol_trans"),
    ("tol_rot = -1", "numerical.tol_rot"),
])
def test_numerical_options_out_of_range_are_refused(tmp_path, table, says):
    p = _write(tmp_path, "r.toml", KR6 + f"\n[numerical]\n{table}\n")
    _refused(p, says)


def test_restarts_at_the_documented_maximum_are_accepted(tmp_path):
    p = _write(tmp_path, "r.toml", KR6 + f"\n[numerical]\nrestarts = {MAX_RESTARTS}\n")
    assert er.load_robot(p).numerical["restarts"] == MAX_RESTARTS


@pytest.mark.parametrize("kw", [dict(mask=(0.0,) * 6), dict(restarts=10**9), dict(seed=-1),
                                dict(tol_trans=float("nan")), dict(iterations=0),
                                dict(weights=(0.0,) * 6)])
def test_numerical_options_in_the_api_are_checked_too(kw):
    with pytest.raises(er.KinematicsError, match="numerical solver 14"):
        NumericalOptions(**kw)


def test_a_masked_out_solver_does_not_report_a_far_target_ok():
    r = er.load_robot(ROBOTS / "kr6_r700.toml")
    with pytest.raises(er.KinematicsError, match="mask"):
        NumericalOptions.from_robot(r, mask=(0.0,) * 6)


# --- item 10 and 12: TOML ---------------------------------------------------------------


@pytest.mark.parametrize("extra, says", [
    ("\n[tool]\nxyz = [1e308, 0, 0]\n", "tool.xyz[0]"),
    ("\n[tool]\nxyz = [" + "9" * 400 + ", 0, 0]\n", "tool.xyz[0]"),
    ("\n[tool]\nxyz = [" + "9" * 5000 + ", 0, 0]\n", "not valid TOML"),
    ("\nnest = " + "[" * 50000 + "]" * 50000 + "\n", "nested too deeply"),
    ('\nplugins = ["a\\u0000b.py"]\n', "plugins[0]"),
    ('\ndescription = "a\\u0000b"\n', "description"),
])
def test_bad_numbers_and_structures_in_toml_are_refused(tmp_path, extra, says):
    p = _write(tmp_path, "r.toml", extra + KR6 if extra.startswith("\nnest") or
               extra.startswith("\nplugins") or extra.startswith("\ndescription")
               else KR6 + extra)
    _refused(p, says)


def test_a_body_scale_of_1e308_is_refused(tmp_path):
    (tmp_path / "m.stl").write_bytes(b"solid x\nendsolid x\n")
    text = KR6 + '\n[[bodies]]\nmesh = "m.stl"\nscale = 1e308\n'
    _refused(_write(tmp_path, "r.toml", text), "bodies[0].scale")


@pytest.mark.parametrize("suffix", [".toml", ".yaml", ".urdf"])
def test_files_over_the_limit_are_refused_before_reading(tmp_path, suffix):
    p = tmp_path / f"big{suffix}"
    with open(p, "wb") as f:
        f.truncate(MAX_FILE_BYTES + 1)  # sparse: no disk used
    _refused(p, "MiB")


@pytest.mark.parametrize("suffix", [".toml", ".yaml", ".urdf"])
def test_a_device_is_no_robot_file(tmp_path, suffix):
    p = tmp_path / f"zero{suffix}"
    p.symlink_to("/dev/zero")
    _refused(p, "not a regular file")


# --- item 10 and 12: URDF -------------------------------------------------------------


def _urdf_with(old, new):
    assert old in URDF
    return URDF.replace(old, new, 1)


@pytest.mark.parametrize("old, new, says", [
    ('<axis xyz="0 0 1"/>', '<axis xyz="0 1"/>', "<axis xyz>"),
    ('<axis xyz="0 0 1"/>', '<axis xyz="0 0 1 0.705"/>', "<axis xyz>"),
    ('<axis xyz="0 0 1"/>', '<axis xyz="nan 0 1"/>', "<axis xyz>"),
    ('<origin xyz="0 0 0" rpy="0 0 0"/>', '<origin xyz="nan 0 0" rpy="0 0 0"/>', "<origin xyz>"),
    ('<origin xyz="0 0 0" rpy="0 0 0"/>', '<origin xyz="0 1 2 0.705" rpy="0 0 0"/>',
     "<origin xyz>"),
    ('<origin xyz="0 0 0" rpy="0 0 0"/>', '<origin xyz="0 0 0" rpy="inf 0 0"/>', "<origin rpy>"),
    ('lower="', 'lower="nan" x="', "<limit lower>"),
])
def test_urdf_numbers_must_be_exactly_n_finite_ones(tmp_path, old, new, says):
    pytest.importorskip("yourdfpy")
    _refused(_write(tmp_path, "r.urdf", _urdf_with(old, new)), says)


def test_urdf_mesh_scale_nan_is_refused(tmp_path):
    pytest.importorskip("yourdfpy")
    (tmp_path / "m.stl").write_bytes(b"solid x\nendsolid x\n")
    vis = '<visual><geometry><mesh filename="m.stl" scale="nan 1 1"/></geometry></visual>'
    text = URDF.replace('<link name="base_link"/>', f'<link name="base_link">{vis}</link>', 1)
    assert 'scale="nan 1 1"' in text
    _refused(_write(tmp_path, "r.urdf", text), "<mesh scale>")


def _chain_urdf(n):
    links = "".join(f'<link name="l{i}"/>' for i in range(n + 1))
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        f'<origin xyz="0 0 0.001" rpy="0 0 0"/><axis xyz="0 0 1"/>'
        f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>' for i in range(n))
    return f'<?xml version="1.0"?><robot name="long">{links}{joints}</robot>'


def _tree_lines(tmp_path, n):
    """Python lines run by the URDF tree check for a chain of n joints (counted with a
    trace function: a measure of work that does not depend on the machine's load)."""
    import sys

    from er_dvlp.formats import urdf

    p = _write(tmp_path, f"long{n}.urdf", _chain_urdf(n))
    model = urdf._parse(p)
    count = [0]
    code = urdf._tree.__code__

    def tracer(frame, event, arg):
        if frame.f_code is not code:
            return None
        def local(frame, event, arg):
            if event == "line":
                count[0] += 1
            return local
        return local

    sys.settrace(tracer)
    try:
        parent, root = urdf._tree(p, model)
    finally:
        sys.settrace(None)
    assert root == "l0" and len(parent) == n
    return count[0]


def test_urdf_loading_is_not_quadratic_in_the_joints(tmp_path):
    """The loop check walked every link to the root: n^2 steps for a chain (8000 joints
    took 22 s). Four times the joints must cost about four times the lines, not 16."""
    pytest.importorskip("yourdfpy")
    small, big = _tree_lines(tmp_path, 200), _tree_lines(tmp_path, 800)
    assert big < 5 * small, (small, big)


# --- item 10 and 12: OPW yaml ---------------------------------------------------------


@pytest.mark.parametrize("old, new, says", [
    ("c4: 0.080", "c4: .nan", "c4"),
    ("c4: 0.080", "c4: " + "9" * 400, "c4"),
    ("opw_kinematics_joint_offsets: [", "opw_kinematics_joint_offsets: [.inf, ", "offsets[0]"),
])
def test_non_finite_numbers_in_opw_yaml_are_refused(tmp_path, old, new, says):
    if old not in YAML:
        pytest.skip(f"{old!r} not in the shipped yaml")
    text = YAML.replace(old, new, 1)
    if "offsets: [.inf" in text:  # keep 6 entries
        text = re.sub(r"(opw_kinematics_joint_offsets: \[\.inf, )([^,\]]+, )", r"\1", text)
    _refused(_write(tmp_path, "opw_parameters_x.yaml", text), says)


@pytest.mark.parametrize("text, says", [
    ("a: " + "[" * 50000 + "]" * 50000 + "\n", "nested too deeply"),
    ("a: " + "9" * 5000 + "\n", "not a readable YAML"),
])
def test_deep_or_huge_yaml_is_refused(tmp_path, text, says):
    _refused(_write(tmp_path, "opw_parameters_x.yaml", text), says)


# --- the command line: the robot named, exit 2 -------------------------------------------


def test_ik_on_a_nan_urdf_robot_is_exit_2_naming_the_file(tmp_path, capsys):
    pytest.importorskip("yourdfpy")
    p = _write(tmp_path, "r.urdf", _urdf_with('<axis xyz="0 0 1"/>', '<axis xyz="nan 0 1"/>'))
    assert main(["ik", str(p), "--pose", "900", "0", "1200", "0", "90", "0"]) == 2
    err = capsys.readouterr().err
    assert "r.urdf" in err and "<axis xyz>" in err and "--q" not in err
    assert np.isfinite(1.0)


# --- found by tests/test_fuzz_cli.py: every refusal is one line --------------------------


@pytest.mark.parametrize("name, text", [
    ("opw_parameters_x.yaml", "a: [1, 2\nb: 3\n"),
    ("r.urdf", URDF.replace("<robot", "<robot\0", 1) if "<robot" in URDF else URDF),
    ("r.toml", KR6.replace('name = "', 'name = "a\\nb ', 1)),
])
def test_parser_messages_are_one_line(tmp_path, name, text):
    if name.endswith(".urdf"):
        pytest.importorskip("yourdfpy")
    msg = _refused(_write(tmp_path, name, text), "")
    assert "\n" not in msg, msg
