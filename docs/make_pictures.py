"""Regenerates the pictures in docs/img/: `python docs/make_pictures.py`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import er_dvlp as er
from er_dvlp import plot, reach

ROOT = Path(__file__).resolve().parents[1]
IMG = ROOT / "docs" / "img"
ROBOTS = ROOT / "tutorial" / "robots"


def main() -> None:
    IMG.mkdir(exist_ok=True)
    kuka = er.Host(ROBOTS / "kr125_dh.toml", entry_points=True)
    scara = er.Host(ROBOTS / "sr6_dh.toml", entry_points=True)
    plot.save_pose(kuka, np.zeros(6), IMG / "kr125_home.png",
                   title="KUKA KR 125/2 at q = 0: TIP at (1620, 0, 1910) mm")
    plot.save_pose(scara, np.array([0.0, 0.0, 0.0, 0.0]), IMG / "sr6_home.png",
                   title="Bosch turbo SCARA SR6 at q = 0: TIP at (600, 0, 630) mm")
    target = er.xyzabc_to_frame([1500, 300, 1600, 20 * er.RAD, 60 * er.RAD, 10 * er.RAD])
    plot.save_configs(kuka, target, IMG / "kr125_configs.png", number=17)
    plot.save_configs(scara, scara.forward(np.array([0.3, 0.9, -100.0, 0.2])),
                      IMG / "sr6_configs.png")
    ur5 = er.Host(ROBOTS / "ur5_dh.toml", entry_points=True)
    plot.save_configs(ur5, ur5.forward(np.array([30, -60, 80, -110, -70, 20]) * er.RAD),
                      IMG / "ur5_configs.png", number=18)
    kuka.move_to(np.array([20, -10, 20, 30, 40, 50]) * er.RAD)
    tr = kuka.jog_tcp(0.0, 200.0, 0.0, frame="world", steps=20, passes=2)
    plot.save_trace(kuka, tr, IMG / "kr125_trace.png",
                    title="DLL #10: TCP jogged 200 mm along world y, twice there and back")
    # docs/reach.md: er-dvlp reach kr125_dh --kin 17 --box -2700 2700 -2700 2700 -400 3100
    #   --step 100 --orientations cone:-z,30,16, then reach-show --slice z=1200
    grid = reach.Grid.box([-2700, 2700, -2700, 2700, -400, 3100], 100)
    kmap = reach.compute_map(kuka.robot, grid, reach.parse_orientations("cone:-z,30,16"),
                             number=17)
    reach.save_slice(kmap, "z", 1200, IMG / "reach_kr125_z1200.png")
    kuka_triangle(IMG / "tutorial_kuka_triangle.png")
    scara_triangle(IMG / "tutorial_scara_triangle.png")
    kuka_wrist(IMG / "tutorial_kuka_wrist.png")
    layers(IMG / "architecture_layers.png")
    general6r_search(IMG / "general6r_search.png")
    general6r_elim(IMG / "general6r_elim.png")
    for p in sorted(IMG.glob("*.png")):
        print(p.relative_to(ROOT))


def general6r_search(path: Path) -> None:
    """docs/solvers.md, solver 16: the search residual of one FANUC CRX-10iA/L target
    along its four branches, and the roots that are its solutions."""
    import matplotlib.pyplot as plt

    from er_dvlp.solvers import general6r as g6

    robot = er.load_robot(ROOT / "tests" / "data" / "fanuc_crx10ial.urdf")
    pl = g6.plan(robot)
    q = np.radians([30.0, 20.0, -40.0, 60.0, 45.0, 10.0])
    T = robot.forward(q)[None]
    L = g6._loop(pl, T)
    t = np.linspace(-np.pi, np.pi, 2001)
    _th, f, margin = g6._branch(pl, *(x[:, None] for x in L), t[None])
    sols, w = g6.solve(robot, T)
    found = sols[0][w[0] != er.WARN_UNREACH]
    roots = np.mod(found[:, pl.order[pl.search]] + np.pi, 2 * np.pi) - np.pi
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for b in range(4):
        y = np.where(margin[0, :, b] >= 0, f[0, :, b], np.nan)
        ax.plot(np.degrees(t), y, lw=1.4, label=f"branch {b}")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.plot(np.degrees(roots), np.zeros_like(roots), "ko", ms=5,
            label=f"{len(roots)} solutions")
    ax.set_xlabel(f"search angle: q{pl.order[pl.search] + 1} [deg]")
    ax.set_ylabel("residual  w1 . R_H w2 - w1 . w2")
    ax.set_title("Solver 16 on the CRX-10iA/L: one target, the residual of the 1-D search",
                 fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


#: A fully general 6R arm (d, a, alpha) [mm, mm, deg] (tests' random_general(119), rounded)
#: and a pose of it with 16 real solutions.
GENERAL_ARM = ((273.744, 379.450, -40.098), (153.982, 60.744, -98.875),
               (-289.993, 301.962, -38.927), (228.567, 138.994, -113.960),
               (66.894, 212.624, 45.167), (-157.020, 482.588, 94.234))
GENERAL_POSE = (0.23927, -2.37039, 1.11133, -1.61560, 1.13532, -1.21606)


def general6r_elim(path: Path) -> None:
    """docs/solvers.md, solver 16: the elimination on a fully general arm -- the smallest
    singular value of Sigma(x2) (divided by its largest) over loop angle 2, and the
    solutions' values of that angle, where it drops to zero."""
    import matplotlib.pyplot as plt

    from er_dvlp.solvers import _g6_elim as el
    from er_dvlp.solvers import general6r as g6

    joints = [{"type": "R", "d": d, "a": a, "alpha": al} for d, a, al in GENERAL_ARM]
    robot = er.Robot.from_dict({"name": "general 6R", "kinematics": "dh",
                                "joints": joints})
    e = el.arrangement(robot)
    T = robot.forward(np.array(GENERAL_POSE))[None]
    S0, S1, S2, _, _ = el.sigma(*el.bilinear(*el._loop(e, T)[:3]))
    t = np.linspace(-np.pi, np.pi, 4001)
    x = np.tan((t - el.OFFSETS[0]) / 2)[:, None, None]
    sv = np.linalg.svd(S0 + S1 * x + S2 * x * x, compute_uv=False)
    q, w = g6.solve(robot, T)
    axis = int(el._loop(e, T)[3][2])
    roots = np.mod(e.sign * q[0][w[0] == er.WARN_OK][:, axis] + np.pi, 2 * np.pi) - np.pi
    fig, ax = plt.subplots(figsize=(8, 4.2))
    ax.semilogy(np.degrees(t), sv[:, -1] / sv[:, 0], lw=1.2, label="sigma_min / sigma_max")
    ax.plot(np.degrees(roots), np.full(roots.shape, 1e-9), "k^", ms=6,
            label=f"{len(roots)} solutions (their q{axis + 1})")
    ax.set_ylim(1e-10, 1.0)
    ax.set_xlabel(f"loop angle 2 = q{axis + 1} [deg]")
    ax.set_ylabel("Sigma(x2): smallest / largest singular value")
    ax.set_title("Solver 16's elimination on a general 6R arm: one target with 16 real "
                 "solutions", fontsize=10)
    ax.legend(fontsize=8, loc="upper center", ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _arc(ax, centre, r, a0, a1, label, color, *, off=1.25):
    """The angle between directions a0 and a1 [rad] (the smaller way round) at centre,
    labelled at its middle."""
    a1 = a0 + float(np.remainder(a1 - a0 + np.pi, 2 * np.pi) - np.pi)
    t = np.linspace(a0, a1, 40)
    ax.plot(centre[0] + r * np.cos(t), centre[1] + r * np.sin(t), color=color, lw=1.5)
    m = 0.5 * (a0 + a1)
    ax.annotate(label, (centre[0] + off * r * np.cos(m), centre[1] + off * r * np.sin(m)),
                color=color, ha="center", va="center", fontsize=11)


def _direction(v):
    return float(np.arctan2(v[1], v[0]))


def kuka_triangle(path: Path) -> None:
    """The arm of the KR 125/2 (universal file) in the plane of axes 2 and 3, with the
    triangle of stage 01 and the offset l1x of stage 06: rr, beta, gamma, delta, q2."""
    plt = plot._mpl()
    host = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    q = np.array([0.0, 15.0, 25.0, 0.0, 0.0, 0.0]) * er.RAD
    F = host.robot.link_frames(q)
    # the plane of axes 2 and 3: horizontal along axis 1's direction (q1 = 0: x), z up
    S, E, W = (np.array([F[k][0, 3], F[k][2, 3]]) for k in (1, 2, 3))
    l1z, l1x = F[1][2, 3], F[1][0, 3]
    fig, ax = plt.subplots(figsize=(7.0, 6.0), dpi=100)
    ax.plot([0, 0], [0, l1z], color="#263238", lw=3)
    ax.plot([0, l1x], [l1z, l1z], color="#263238", lw=3)
    ax.plot(*zip(S, E, strict=True), color="#263238", lw=3)
    ax.plot(*zip(E, W, strict=True), color="#263238", lw=3)
    ax.plot(*zip(S, W, strict=True), "--", color="#1976d2", lw=1.5)
    for pt, name in ((np.array([0, 0]), "base"), (S, "shoulder (axis 2)"),
                     (E, "elbow (axis 3)"), (W, "wrist centre")):
        ax.plot(*pt, "o", color="#263238", ms=6)
        ax.annotate(name, pt, xytext=(8, -14), textcoords="offset points", fontsize=9)
    ax.annotate("l1x", ((0 + l1x) / 2, l1z), xytext=(0, 6), textcoords="offset points",
                ha="center", fontsize=11)
    ax.annotate("l1z", (0, l1z / 2), xytext=(6, 0), textcoords="offset points", fontsize=11)
    ax.annotate("rr", (S + W) / 2, xytext=(6, -14), textcoords="offset points",
                color="#1976d2", fontsize=11)
    ax.annotate("l2", (S + E) / 2, xytext=(10, -4), textcoords="offset points", fontsize=11)
    ax.annotate("l3", (E + W) / 2, xytext=(0, 8), textcoords="offset points", fontsize=11)
    ax.plot([S[0], S[0] + 900], [S[1], S[1]], ":", color="#757575", lw=1)
    ax.plot([S[0], S[0]], [S[1], S[1] + 900], ":", color="#757575", lw=1)
    a_sw, a_se = _direction(W - S), _direction(E - S)
    _arc(ax, S, 330, 0.0, a_sw, "delta", "#388e3c")
    _arc(ax, S, 230, a_sw, a_se, "gamma", "#d32f2f")
    _arc(ax, S, 480, a_se, np.pi / 2, "q2", "#6a1b9a")
    _arc(ax, E, 200, _direction(W - E), _direction(S - E), "beta", "#ef6c00")
    ax.set_aspect("equal")
    ax.set_xlabel("along axis 1's direction [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title("KR 125/2 in the plane of axes 2 and 3 (q2 = 15, q3 = 25 deg):\n"
                 "q2 = 90 - delta - gamma, q3 = 180 - beta (+ the l3x offset dq3)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def kuka_wrist(path: Path) -> None:
    """The wrist of stages 03 and 04: one target, the arm fixed (front, elbow up), the
    two wrist solutions q4 q5 q6 and q4 + 180, -q5, q6 + 180, with their n o a frames."""
    plt = plot._mpl()
    host = er.Host(ROBOTS / "kr125_universal.toml", entry_points=False)
    q = np.array([10.0, 10.0, 20.0, 30.0, 50.0, 20.0]) * er.RAD
    res = host.inverse(host.forward(q), number=17)
    fig = plt.figure(figsize=(9.0, 4.6), dpi=100)
    for i, k in enumerate((0, 1)):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        plot.draw_robot(ax, host, res.q[k], frame_size=110, bodies=False)
        F = host.robot.link_frames(res.q[k])
        c = F[4][:3, 3]  # the wrist centre
        ax.set_xlim(c[0] - 300, c[0] + 300)
        ax.set_ylim(c[1] - 300, c[1] + 300)
        ax.set_zlim(c[2] - 300, c[2] + 300)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(18, -70)
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
        qd = res.q[k][3:] * er.DEG
        ax.set_title(("q4 q5 q6 from R456 (ZYZ)" if k == 0 else
                      "the flip: q4 + 180, -q5, q6 + 180") +
                     f"\nq4 {qd[0]:.0f}, q5 {qd[1]:.0f}, q6 {qd[2]:.0f} deg", fontsize=9)
    fig.suptitle("R456 = R123^-1 bTt: one wrist orientation, two joint solutions (frames "
                 "of axes 4, 5, 6 and the TIP:\nred n, green o, blue a; the TIP's frame is "
                 "the same)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def scara_triangle(path: Path) -> None:
    """The SR6 seen from above: the arm triangle of stage 01 (rr, beta, gamma, delta) and
    the annulus the arm reaches."""
    plt = plot._mpl()
    host = er.Host(ROBOTS / "sr6_universal.toml", entry_points=False)
    q = np.array([-10.0, 100.0, -100.0, 0.0]) * np.where(host.robot.rotary, er.RAD, 1.0)
    F = host.robot.link_frames(q)
    A1, A2, T = (np.array(F[k][:2, 3]) for k in (0, 1, 2))
    l1x, l2x = np.linalg.norm(A2 - A1), np.linalg.norm(T - A2)
    fig, ax = plt.subplots(figsize=(6.5, 6.0), dpi=100)
    t = np.linspace(0, 2 * np.pi, 200)
    for r, style in ((l1x + l2x, "-"), (abs(l1x - l2x), "-")):
        ax.plot(r * np.cos(t), r * np.sin(t), style, color="#9e9e9e", lw=1)
    ax.fill(np.r_[(l1x + l2x) * np.cos(t), abs(l1x - l2x) * np.cos(t[::-1])],
            np.r_[(l1x + l2x) * np.sin(t), abs(l1x - l2x) * np.sin(t[::-1])],
            color="#e3f2fd", zorder=0)
    ax.plot(*zip(A1, A2, strict=True), color="#263238", lw=3)
    ax.plot(*zip(A2, T, strict=True), color="#263238", lw=3)
    ax.plot(*zip(A1, T, strict=True), "--", color="#1976d2", lw=1.5)
    for pt, name in ((A1, "axis 1"), (A2, "axis 2 (elbow)"), (T, "target (x, y)")):
        ax.plot(*pt, "o", color="#263238", ms=6)
        ax.annotate(name, pt, xytext=(8, -14), textcoords="offset points", fontsize=9)
    ax.annotate("l1x", (A1 + A2) / 2, xytext=(4, -14), textcoords="offset points", fontsize=11)
    ax.annotate("l2x", (A2 + T) / 2, xytext=(8, 0), textcoords="offset points", fontsize=11)
    ax.annotate("rr", (A1 + T) / 2, xytext=(-22, 4), textcoords="offset points",
                color="#1976d2", fontsize=11)
    ax.plot([0, 650], [0, 0], ":", color="#757575", lw=1)
    a_t, a_2 = _direction(T - A1), _direction(A2 - A1)
    _arc(ax, A1, 470, 0.0, a_t, "delta", "#388e3c", off=1.1)
    _arc(ax, A1, 150, a_2, a_t, "gamma", "#d32f2f", off=1.45)
    _arc(ax, A2, 70, _direction(T - A2), _direction(A1 - A2), "beta", "#ef6c00", off=1.7)
    ax.annotate("reached: |l1x - l2x| <= rr <= l1x + l2x", (0, -(l1x + l2x) - 40),
                ha="center", fontsize=9, color="#1565c0")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title("SR6 from above (q1 = -10, q2 = 100 deg): q1 = delta - gamma, "
                 "q2 = 180 - beta", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def layers(path: Path) -> None:
    """docs/architecture.md: the rooms of er_dvlp by layer, bottom first, each with its
    modules, and an arrow for every pair of rooms one imports the other (read from the
    source by tests/test_layers.py, the test that holds the rules)."""
    import importlib.util

    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    spec = importlib.util.spec_from_file_location("test_layers", ROOT / "tests" / "test_layers.py")
    assert spec is not None and spec.loader is not None
    tl = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tl)
    rooms: dict[str, list[str]] = {}
    for m in tl.MODULES:
        rooms.setdefault(tl._layer(m)[1], []).append(m or "er_dvlp")
    place: dict[str, tuple[float, float]] = {}
    ranks = sorted({r for r, _, _ in tl.LAYERS})
    fig, ax = plt.subplots(figsize=(12, 8.5))
    for rank in ranks:
        names = [room for r, room, _ in tl.LAYERS if r == rank]
        for i, room in enumerate(names):
            w = 11.0 / len(names)
            x0, y0 = 0.5 + i * w, rank * 2.0
            place[room] = (x0 + w / 2, y0 + 0.7)
            ax.add_patch(FancyBboxPatch((x0 + 0.1, y0), w - 0.2, 1.4,
                                        boxstyle="round,pad=0.05", fc="#eef3fb", ec="#3060a0"))
            mods = sorted(m.removeprefix(f"{room}.") for m in rooms.get(room, []))
            text = ", ".join(mods)
            lines, cur = [], ""
            for word in text.split(" "):
                if len(cur) + len(word) > int(w * 11.5):
                    lines.append(cur)
                    cur = ""
                cur += word + " "
            lines.append(cur)
            ax.text(x0 + 0.25, y0 + 1.25, f"{room} (layer {rank})", fontsize=10,
                    fontweight="bold", va="top")
            ax.text(x0 + 0.25, y0 + 0.95, "\n".join(lines[:5]), fontsize=6.5, va="top",
                    family="monospace")
    pairs = {(tl._layer(a)[1], tl._layer(b)[1]) for a, bs in tl.GRAPH.items() for b in bs}
    for a, b in sorted(pairs):
        if a == b:
            continue
        (xa, ya), (xb, yb) = place[a], place[b]
        ax.add_patch(FancyArrowPatch((xa, ya - 0.75), (xb, yb + 0.75), arrowstyle="-|>",
                                     mutation_scale=10, color="#888888", lw=0.8,
                                     connectionstyle="arc3,rad=0.08"))
    ax.set_xlim(0, 12)
    ax.set_ylim(-0.5, max(ranks) * 2.0 + 1.8)
    ax.axis("off")
    ax.set_title("er_dvlp: the layers, bottom first; an arrow for each pair of rooms where "
                 "one imports the other (always downward)", fontsize=10)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    main()
