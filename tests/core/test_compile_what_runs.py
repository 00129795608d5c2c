"""A run compiles the laws it flies and no other (``gnc.laws``): the built-in laws come into
the loop as function arguments, each compiled once on its first use, and every code of
``Pitch`` and ``Lateral`` but the user's has its law there."""

import subprocess
import sys

from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.gnc import laws

COMPILED = """
import rlv_takeoff as rt
from rlv_takeoff.core.gnc import laws
from rlv_takeoff.core.sim import loop
result = rt.simulate(rt.load_scenario("nominal", {"run.t_end_s": 2.0})[0])
named = {**laws.PITCH_LAWS, **{100 + k: f for k, f in laws.LATERAL_LAWS.items()}}
print(sorted(f.__name__ for f in named.values() if f.signatures))
print(len(loop.start.signatures), len(loop.advance.signatures), result.status)
"""


def test_a_nominal_run_compiles_its_own_laws_alone():
    """In a process of its own: the IMPC and the lateral MPC, not the constrained MPC (and its
    QP), the LQR or the PID laws; the loop once."""
    done = subprocess.run([sys.executable, "-c", COMPILED], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    compiled, entries = done.stdout.splitlines()
    assert compiled == str(["lateral_mpc_law", "pitch_impc"])
    assert entries == "1 1 time_limit"


def test_every_code_but_the_users_has_its_law():
    assert set(laws.PITCH_LAWS) == set(lay.Pitch) - {lay.Pitch.USER}
    assert set(laws.LATERAL_LAWS) == set(lay.Lateral) - {lay.Lateral.USER}
