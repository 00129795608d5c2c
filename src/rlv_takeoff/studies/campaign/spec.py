"""Campaign specs (TOML): the base scenario, how many runs, the seed, the sampling, the
dispersions (any scipy.stats continuous distribution, truncated by the inverse CDF, a
discrete choice or an integer seed), Gaussian-copula correlations, a full-factorial grid and
which time series to keep. A mistake is one ``ConfigError`` line naming the key, as for
scenarios."""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)
from scipy import stats

from rlv_takeoff.config import ConfigError, Scenario, load_scenario, override, validate_scenario
from rlv_takeoff.config.errors import describe
from rlv_takeoff.config.keys import nest
from rlv_takeoff.config.load import builtin_or_file
from rlv_takeoff.studies.campaign.builtin import SPECS_PACKAGE
from rlv_takeoff.studies.campaign.cases import job_scenario
from rlv_takeoff.studies.campaign.store import (
    METRIC_COLUMNS,
    SPEC_FILE,
    TEXT_METRICS,
    read_document,
)

MAX_RUNS = 10_000_000
Scalar = bool | int | float | str
Pos = Annotated[float, Field(gt=0.0)]
NonNegInt = Annotated[int, Field(ge=0)]


class _Model(BaseModel):
    # strict as a scenario is: a number is a number, never the text "1.0"
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


class _Truncated(_Model):
    """A continuous distribution, optionally truncated to [min, max] by the inverse CDF."""

    min: float | None = None
    max: float | None = None

    def distribution(self) -> Any:
        raise NotImplementedError

    @model_validator(mode="after")
    def _mass_inside(self) -> _Truncated:
        if self.min is not None and self.max is not None and self.min >= self.max:
            raise ValueError(f"min = {self.min} must be below max = {self.max}")
        lo, hi = self.cdf_bounds()
        if not hi > lo:
            raise ValueError(f"[min, max] = [{self.min}, {self.max}] holds no probability")
        return self

    def cdf_bounds(self) -> tuple[float, float]:
        """(F(min), F(max)): the truncation on the probability scale."""
        dist = self.distribution()
        return (
            0.0 if self.min is None else float(dist.cdf(self.min)),
            1.0 if self.max is None else float(dist.cdf(self.max)),
        )

    def quantile(self, q: float) -> float:
        """The value below which the truncated distribution holds ``q``."""
        lo, hi = self.cdf_bounds()
        return float(self.distribution().ppf(lo + q * (hi - lo)))

    def median(self) -> float:
        return self.quantile(0.5)


class Normal(_Truncated):
    """A Gaussian of ``mean`` and ``std``."""

    dist: Literal["normal"]
    mean: float
    std: Pos

    def distribution(self) -> Any:
        return stats.norm(self.mean, self.std)


class Uniform(_Truncated):
    """Uniform on [min, max]."""

    dist: Literal["uniform"]
    min: float
    max: float

    def distribution(self) -> Any:
        return stats.uniform(self.min, self.max - self.min)


class ScipyDist(_Truncated):
    """Any continuous distribution of scipy.stats by name, its parameters (shapes, loc, scale)
    as further keys, e.g. ``{ dist = "lognorm", s = 0.1, scale = 1.0 }``."""

    model_config = ConfigDict(extra="allow", frozen=True, allow_inf_nan=False, strict=True)
    dist: str

    @model_validator(mode="before")
    @classmethod
    def _known(cls, data: Any) -> Any:
        name = data.get("dist") if isinstance(data, dict) else None
        if not isinstance(getattr(stats, str(name), None), stats.rv_continuous):
            raise ValueError(
                f"dist = {name!r}: unknown distribution; use normal, uniform, "
                "choice or a scipy.stats continuous distribution (e.g. lognorm)"
            )
        for key, value in data.items():
            if key not in ("dist", "min", "max") and (
                isinstance(value, bool) or not isinstance(value, int | float)
            ):
                raise ValueError(f"{key} = {value!r}: a parameter of {name} must be a number")
        return data

    def distribution(self) -> Any:
        try:
            frozen = getattr(stats, self.dist)(**(self.model_extra or {}))
            ok = math.isfinite(float(frozen.ppf(0.5)))
        except TypeError as exc:
            raise ValueError(f"{self.dist}: {exc}") from None
        if not ok:
            raise ValueError(f"{self.dist} with {self.model_extra}: invalid parameters")
        return frozen


class Choice(_Model):
    """One of ``values`` (numbers, text or booleans), with ``weights`` (default equal)."""

    dist: Literal["choice"]
    values: Annotated[list[Scalar], Field(min_length=1)]
    weights: list[Annotated[float, Field(ge=0.0)]] | None = None

    @model_validator(mode="after")
    def _consistent(self) -> Choice:
        _same_kind(self.values)
        if self.weights is not None:
            if len(self.weights) != len(self.values):
                raise ValueError(f"weights: {len(self.weights)} for {len(self.values)} values")
            if not sum(self.weights) > 0.0:
                raise ValueError("weights must not all be zero")
        return self

    def probabilities(self) -> np.ndarray:
        w = np.ones(len(self.values)) if self.weights is None else np.array(self.weights)
        return w / w.sum()


SEED_RANGE = 2**31


class Seed(_Model):
    """A seed for a key that takes one (``wind.turbulence_seed``): an integer uniform on
    [0, 2^31), from the case's uniform like any other draw."""

    dist: Literal["seed"]

    def median(self) -> int:
        return SEED_RANGE // 2


_TAGS = ("normal", "uniform", "choice", "seed", "scipy")


def _kind(value: Any) -> str:
    name = value.get("dist") if isinstance(value, dict) else getattr(value, "dist", None)
    return name if name in _TAGS[:-1] else "scipy"


Dispersion = Annotated[
    Annotated[Normal, Tag("normal")]
    | Annotated[Uniform, Tag("uniform")]
    | Annotated[Choice, Tag("choice")]
    | Annotated[Seed, Tag("seed")]
    | Annotated[ScipyDist, Tag("scipy")],
    Discriminator(_kind),
]


def _same_kind(values: list[Scalar]) -> None:
    kinds = {str if isinstance(v, str) else bool if isinstance(v, bool) else float for v in values}
    if len(kinds) > 1:
        raise ValueError(f"values mix numbers, text and booleans: {values}")


class Correlation(_Model):
    """A Gaussian copula over ``keys``: their standard normal scores get ``matrix``."""

    keys: Annotated[list[str], Field(min_length=2)]
    matrix: list[list[float]]

    @model_validator(mode="after")
    def _valid(self) -> Correlation:
        n = len(self.keys)
        if len(set(self.keys)) < n:
            raise ValueError(f"keys repeat: {self.keys}")
        m = np.array(self.matrix, dtype=float) if all(len(r) == n for r in self.matrix) else None
        if m is None or m.shape != (n, n):
            raise ValueError(f"matrix must be {n} x {n} for {n} keys")
        if not (np.allclose(m, m.T) and np.allclose(np.diag(m), 1.0)):
            raise ValueError("matrix must be symmetric with ones on the diagonal")
        if np.linalg.eigvalsh(m).min() <= 1e-12:
            raise ValueError("matrix must be positive definite")
        return self

    def cholesky(self) -> np.ndarray:
        return np.linalg.cholesky(np.array(self.matrix))


class Keep(_Model):
    """Which cases are flown again with their full time series into OUT/cases/."""

    failures: NonNegInt = 0  # the first this many failed takeoffs
    first: NonNegInt = 0  # cases 0 .. first - 1
    worst: NonNegInt = 0  # the worst this many by ``by``
    by: str = "X_liftoff_m"
    order: Literal["largest", "smallest"] = "largest"  # which end of ``by`` is worst

    @field_validator("by")
    @classmethod
    def _metric(cls, by: str) -> str:
        numeric = [m for m in METRIC_COLUMNS if m not in TEXT_METRICS]
        if by not in numeric:
            close = difflib.get_close_matches(by, numeric, n=3, cutoff=0.5)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise ValueError(f"not a numeric metric of metrics.json{hint}")
        return by


class CampaignSpec(_Model):
    """A campaign file; ``[scenario]`` holds tables laid over the base, as in a scenario file."""

    name: str = "campaign"
    description: str = ""
    base: Annotated[str, Field(min_length=1)]
    scenario: dict[str, Any] = {}
    runs: Annotated[int, Field(ge=1, le=MAX_RUNS)] | None = None
    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    sampling: Literal["random", "lhs", "sobol", "saltelli"] = "random"
    time_limit_s: Pos = 60.0
    dispersions: dict[str, Dispersion] = {}
    correlations: list[Correlation] = []
    grid: dict[str, Annotated[list[Scalar], Field(min_length=1)]] = {}
    keep: Keep = Keep()

    @field_validator("grid")
    @classmethod
    def _grid_kinds(cls, grid: dict[str, list[Scalar]]) -> dict[str, list[Scalar]]:
        for values in grid.values():
            _same_kind(values)
        return grid

    @model_validator(mode="after")
    def _consistent(self) -> CampaignSpec:
        both = sorted(set(self.dispersions) & set(self.grid))
        if both:
            raise ValueError(f"{', '.join(both)}: both dispersed and on the grid")
        if not self.dispersions and not self.grid:
            raise ValueError("nothing varies: give [dispersions] or [grid]")
        if self.runs is None and not self.grid:
            raise ValueError("runs: missing (the number of dispersed takeoffs)")
        points = math.prod(len(v) for v in self.grid.values())
        if points * (self.runs or 1) > MAX_RUNS:
            sizes = " x ".join(str(len(v)) for v in self.grid.values())
            raise ValueError(
                f"grid: {sizes} points x {self.runs or 1} runs = "
                f"{points * (self.runs or 1):,} cases; at most {MAX_RUNS:,}"
            )
        seen: set[str] = set()
        for c in self.correlations:
            for key in c.keys:
                if key not in self.dispersions:
                    raise ValueError(f"correlations: {key!r} is not a dispersed key")
                if key in seen:
                    raise ValueError(f"correlations: {key!r} is in two groups")
                seen.add(key)
        if self.sampling == "saltelli":
            d = len(self.dispersions)
            if self.grid or self.correlations:
                raise ValueError(
                    "sampling = 'saltelli' (Sobol indices) takes independent "
                    "dispersions only: no [grid], no [[correlations]]"
                )
            if self.runs is not None and self.runs % (d + 2):
                raise ValueError(
                    f"sampling = 'saltelli' needs runs a multiple of D + 2 = "
                    f"{d + 2} (D = {d} dispersed keys), e.g. "
                    f"{(self.runs // (d + 2) + 1) * (d + 2)}"
                )
        return self


@dataclass(frozen=True)
class Campaign:
    """A validated spec with its base scenario resolved: ``scenario`` is the scenario every
    case starts from (the base with ``[scenario]`` laid over it, the vehicle written out), as
    JSON-able tables; ``origin`` names the spec in messages."""

    spec: CampaignSpec
    scenario: dict[str, Any]
    origin: str

    @property
    def keys(self) -> tuple[str, ...]:
        """The grid keys, then the dispersed keys: the input columns of the table."""
        return (*self.spec.grid, *self.spec.dispersions)

    @property
    def grid_points(self) -> int:
        return math.prod(len(v) for v in self.spec.grid.values())

    @property
    def runs_per_point(self) -> int:
        return self.spec.runs or 1

    @property
    def n_cases(self) -> int:
        return self.grid_points * self.runs_per_point

    @property
    def grows(self) -> bool:
        """Whether case i draws the same inputs whatever the number of runs, so that the
        campaign may grow by more runs: random and sobol sampling without a grid (lhs strata,
        a Saltelli sample and the grid's points depend on the number)."""
        return not self.spec.grid and self.spec.sampling in ("random", "sobol")

    @cached_property
    def base(self) -> Scenario:
        return Scenario.model_validate(self.scenario)

    def document(self) -> dict[str, Any]:
        """campaign.toml: the spec with every default, and the resolved ``[scenario]``; it is
        itself a valid spec that gives the same cases."""
        doc = self.spec.model_dump(mode="json", exclude_none=True)
        return {**doc, "scenario": self.scenario}


def load_spec(source: str | Path) -> Campaign:
    """A campaign from a built-in spec name or a TOML file, validated and resolved; a relative
    ``base`` file is taken from the spec's folder."""
    text, origin, folder = builtin_or_file(str(source), SPECS_PACKAGE, "campaign")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{origin}: invalid TOML: {exc}") from None
    try:
        spec = CampaignSpec.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(describe(_readable(exc.errors()), origin)) from None
    return resolve(spec, origin, folder)


def resolve(spec: CampaignSpec, origin: str = "campaign", folder: Path | None = None) -> Campaign:
    """``spec`` with its base scenario resolved and every varied key and value checked on it."""
    base = str(folder / spec.base) if folder and spec.base.endswith(".toml") else spec.base
    try:
        scenario, _ = load_scenario(base)
        scenario = validate_scenario(override(scenario, **spec.scenario))[0]
    except ConfigError as exc:
        raise ConfigError(f"{origin}: base: {exc}") from None
    campaign = Campaign(spec, job_scenario(scenario), origin)
    for key, values in _probes(spec):
        for value in values:
            try:
                validate_scenario(override(campaign.base, **nest({key: value})))
            except ConfigError as exc:
                raise ConfigError(f"{origin}: {key} = {value!r}: {exc}") from None
    return campaign


def with_runs(campaign: Campaign, runs: int) -> Campaign:
    """``campaign`` with ``runs`` cases instead of its spec's (``--runs``): the first ones,
    which draw the same inputs as in the whole campaign where it ``grows``."""
    spec = campaign.spec
    if spec.grid or spec.sampling == "saltelli":
        raise ConfigError(
            f"--runs {runs}: {campaign.origin} sets its own size (a grid or saltelli sampling)"
        )
    if not 1 <= runs <= MAX_RUNS:
        raise ConfigError(f"--runs {runs}: give 1 to {MAX_RUNS:,} cases")
    return replace(campaign, spec=spec.model_copy(update={"runs": runs}))


def spread(spec: CampaignSpec) -> dict[str, list[Scalar]]:
    """Up to three distinct values of each key the campaign varies over more than one: its
    first grid or choice values, three seeds, or a distribution's median and quartiles."""
    out: dict[str, list[Scalar]] = {key: list(values) for key, values in spec.grid.items()}
    for key, d in spec.dispersions.items():
        if isinstance(d, Choice):
            out[key] = list(d.values)
        elif isinstance(d, Seed):
            out[key] = [SEED_RANGE // 2, SEED_RANGE // 4, 3 * SEED_RANGE // 4]
        else:
            out[key] = [d.quantile(q) for q in (0.5, 0.25, 0.75)]
    distinct = {key: list(dict.fromkeys(values))[:3] for key, values in out.items()}
    return {key: values for key, values in distinct.items() if len(values) > 1}


def stored_campaign(out: Path | str) -> Campaign:
    """The campaign of a campaign folder, exactly as it ran (its resolved base scenario)."""
    out = Path(out)
    document = read_document(out)
    spec = CampaignSpec.model_validate(document)
    return Campaign(spec, document["scenario"], str(out / SPEC_FILE))


def _probes(spec: CampaignSpec) -> list[tuple[str, list[Scalar]]]:
    """Values to try each varied key with: every grid and choice value, the median of a
    continuous distribution (its tails may still be invalid: such cases are rows 'invalid')."""
    probes = [(key, list(values)) for key, values in spec.grid.items()]
    for key, d in spec.dispersions.items():
        probes.append((key, list(d.values) if isinstance(d, Choice) else [d.median()]))
    return probes


def _readable(errors: list[Any]) -> list[dict[str, Any]]:
    """Pydantic errors with the union tags dropped from their keys and dotted keys quoted."""
    out = []
    for err in errors:
        loc = tuple(
            f'"{p}"' if isinstance(p, str) and "." in p else p
            for i, p in enumerate(err["loc"])
            if not (i == 2 and err["loc"][0] == "dispersions" and p in _TAGS)
        )
        out.append({**err, "loc": loc})
    return out
