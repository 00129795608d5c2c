"""Save a run, branch it, restore it (docs/open-loop.md, "Step by step: the Simulator").

``rt.Simulator`` flies the built-in ``nominal`` takeoff tick by tick. At 20 s, before the laws
rotate, the run is saved; a branch then holds the elevator full nose-up (a negative deflection
pitches the nose up, docs/model.md) while the laws fly everything else: the nose wheel lifts
early and the tail strikes the runway. Restored from the snapshot and flown on with the laws
alone, the run is the uninterrupted ``simulate("nominal")`` exactly: every row, event, metric.
"""

import numpy as np

import rlv_takeoff as rt

T_SAVE_S = 20.0  # before the laws rotate (26.4 s)
BRANCH_S = 5.0  # the longest the branch is flown

whole = rt.simulate("nominal")
sim = rt.Simulator("nominal")
while sim.t_s < T_SAVE_S:
    sim.step()
saved = sim.state()
print(f"saved at t = {sim.t_s:.2f} s: V = {sim.observation['V']:.1f} m/s, on three wheels")

while not sim.done and sim.t_s < T_SAVE_S + BRANCH_S:
    sim.step(commands={"delta_e_cmd_deg": -30.0})
branch = ", ".join(f"{e['event']} at {e['t_s']:.2f} s" for e in sim.result().events)
print(f"the branch rotated early, the laws at {whole.metrics['t_rotation_s']:.2f} s: {branch}")
print(f"the branch ended: {sim.status} (max pitch {sim.result().metrics['max_pitch_deg']:.1f} deg)")

sim.restore(saved)
print(f"restored: t = {sim.t_s:.2f} s, V = {sim.observation['V']:.1f} m/s")
while not sim.done:
    sim.step()
again = sim.result()
same = (
    again.status == whole.status
    and np.array_equal(again.data, whole.data)
    and again.events == whole.events
    and again.metrics == whole.metrics
)
assert same, "the restored run differs from the uninterrupted one"
print(
    f"restored and flown on: identical to the uninterrupted run ({again.data.shape[0]} rows, "
    f"{len(again.events)} events, every metric; {again.status} at "
    f"t = {again.metrics['t_end_s']:.2f} s)"
)
