"""Your own control law (docs/open-loop.md): a function of one fixed signature,

    law(t, sig, ref, prm, mem, rng, out) -> status

compiled once by numba (``law``), that flies the pitch channel, the lateral channel or both in
place of the built-in laws, with no recompilation of the core. ``sig[Sig.alpha]`` reads a
signal, ``ref[Ref.alpha_cmd]`` a reference of the guidance, ``out[Out.delta_e_cmd] = ...``
writes a command; ``prm`` and ``mem`` are its parameters and memory by the ``names`` it
declares; ``uniform(rng)`` and ``normal(rng)`` draw from its seeded generator. Status 0 goes
on, anything else ends the run (``user_law_failed``)."""

from rlv_takeoff.core.gnc.user import LAW, SIGNATURE, normal, uniform
from rlv_takeoff.core.layout.user import Out, Ref, Sig
from rlv_takeoff.design.user_laws import Law, LawError, Names, as_law, law, names

__all__ = [
    "LAW",
    "SIGNATURE",
    "Law",
    "LawError",
    "Names",
    "Out",
    "Ref",
    "Sig",
    "as_law",
    "law",
    "names",
    "normal",
    "uniform",
]
