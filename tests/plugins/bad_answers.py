"""A plugin that misbehaves on demand (tests/test_host_refuse.py): MODE["m"] picks how.

Slot 6, 2 configurations, 6 axes; MODE["w"] is the warning it returns in "warning" mode.
"""

import itertools
import sys

import numpy as np

import er_dvlp as er

MODE = {"m": "ok", "w": 0}
SEEN = {}


def _recurse(n):
    return _recurse(n + 1) + 1


def inverse(bTt):
    m = MODE["m"]
    if m == "warning":
        return [(np.zeros(6), MODE["w"]), (np.zeros(6), er.WARN_OK)]
    if m == "buffer-warning":  # EASY-ROB style, a warning that is no integer
        er.inq_q(0)[:] = 0.0
        er.inq_q(1)[:] = 0.0
        er.inq_warnings()[0] = MODE["w"]
        er.inq_warnings()[1] = er.WARN_OK
        return None
    if m == "dict":
        return {"q": np.zeros(6), "w": 0}
    if m == "endless":
        return ((np.zeros(6), er.WARN_OK) for _ in itertools.count())
    if m == "exit":
        sys.exit(3)
    if m == "ctrl-c":
        raise KeyboardInterrupt
    if m == "recursion":
        return _recurse(0)
    if m == "unset":  # EASY-ROB style: configuration 1 unreachable, joints left alone
        er.inq_q(0)[:] = 0.5
        er.inq_warnings()[0] = er.WARN_OK
        er.inq_warnings()[1] = er.WARN_UNREACH
        return None
    if m == "none-ok":
        return [(None, er.WARN_OK), (np.zeros(6), er.WARN_OK)]
    if m == "readonly":  # try to change what the host hands out
        for get in (er.inq_q_solut, er.inq_tTw, er.inq_bT0):
            a = get()
            try:
                a.setflags(write=True)
                a[...] = 7.0
                SEEN[get.__name__] = "changed"
            except ValueError:
                SEEN[get.__name__] = "refused"
    if bTt[0, 3] > 1000.0:  # beyond reach: both Unreach, joints unset
        return [(None, er.WARN_UNREACH), (np.full(6, np.nan), er.WARN_UNREACH)]
    return [(np.zeros(6), er.WARN_OK), (np.ones(6), er.WARN_SINGULAR)]


def inverse_batch(T):
    SEEN["batch"] = True
    if MODE["m"] == "batch-write":
        T[0, 0, 3] = 99.0  # read-only: refused
    if MODE["m"] == "batch-sneak":
        T.setflags(write=True)  # a copy: the caller's array stays as it was
        T[0, 0, 3] = 99.0
    if MODE["m"] == "batch-bool":
        return np.zeros((len(T), 2, 6)), np.zeros((len(T), 2), dtype=bool)
    return np.zeros((len(T), 2, 6)), np.zeros((len(T), 2), dtype=np.int64)


@er.hookimpl
def er_register_kinematics(register):
    register(slot=6, name="DLL #5 bad answers", inverse=inverse, configs=2,
             labels=["elbow up", "elbow down"])
    register(slot=7, name="DLL #6 bad batch", inverse=inverse, configs=2,
             inverse_batch=inverse_batch)
