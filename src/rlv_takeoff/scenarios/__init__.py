"""Built-in scenarios, as TOML data files (``rlv-takeoff list`` shows them), and the lists of
them that the paper and the report beyond it fly."""

# the scenarios of the paper's figures 7-17, in the order of its figures
PAPER_SCENARIOS = (
    "nominal",
    "lift-10",
    "lift+10",
    "drag-10",
    "drag+10",
    "pitch-moment-20",
    "pitch-moment+20",
    "lateral-offset-1m",
    "lateral-offset-2m",
    "crosswind",
    "ground-effect-mpc",
    "ground-effect-impc",
)
# the built-in scenarios beyond the paper that a reproduce output runs: failures, disturbances
BEYOND_SCENARIOS = (
    "engine-out-before-v1",
    "engine-out-after-v1",
    "wet-runway-rto",
    "gust-at-rotation",
    "turbulence-moderate",
)
