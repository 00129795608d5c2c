"""Your own pitch law (docs/open-loop.md): a PD law on the angle-of-attack error flies the
built-in ``nominal`` takeoff to the safe altitude, in place of the paper's IMPC.

    delta_e = delta_e,nom - k_p e - k_d e',   e = alpha - alpha_c,   e' = alpha' - alpha_nom'

with the trim elevator of the nominal as feed-forward (``Ref.delta_e_nom``) and alpha' =
omega_z - theta' (the pitch rate less the flight-path angle's rate). The gains are negative: a
negative elevator pitches the nose up (docs/model.md). The law's memory holds the last error,
logged as the column ``user_e``; the command it writes is ``user_delta_e_cmd_deg``.

Run it: ``python examples/own_pitch_law.py``; or name it in a scenario,
``[control.user] pitch = "path/to/examples/own_pitch_law.py:pd"``.
"""

from rlv_takeoff.laws import Out, Ref, Sig, law, names

P = names(k_p=-2.0, k_d=-0.4)  # elevator per alpha error [rad/rad], per its rate [rad/(rad/s)]
M = names(e=0.0)  # the last alpha error [rad]


@law(params=P, memory=M)
def pd(t, sig, ref, prm, mem, rng, out):
    """Elevator command [rad]: the nominal's trim less the PD terms of the alpha error."""
    e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
    e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] - prm[P.k_p] * e - prm[P.k_d] * e_dot
    mem[M.e] = e
    return 0


if __name__ == "__main__":
    import numpy as np

    import rlv_takeoff as rt

    result = rt.simulate("nominal", pitch_law=pd)
    m = result.metrics
    print(f"nominal flown by the PD law {pd.name}: {result.status}")
    print(f"  lift-off at {m['t_liftoff_s']:.2f} s, {m['V_liftoff_mps']:.1f} m/s")
    print(f"  safe altitude at {m['t_H_safe_s']:.2f} s, max pitch {m['max_pitch_deg']:.2f} deg")
    print(f"  alpha rms error {m['alpha_rms_error_deg']:.3f} deg")
    e = np.degrees(result.column("user_e"))
    print(f"  largest alpha error the law saw: {np.abs(e).max():.3f} deg")
    assert result.status == "safe_altitude" and m["success"]
