"""A sweep file: base cases, a grid and/or zipped lists of overrides, and shared stages, expanded
into the graph of runs (`Run`, each with the runs it starts from).

    sweep: deck_clearance            # name (default: the file's stem)
    description: ...
    set: {resolution.h_over_dx: 25}  # every run and stage: dotted case keys, YAML values (--set)
    stages:                          # shared runs (a flume precursor, run once)
      flume:
        case: ../focused_h070.yaml   # relative to the sweep file
        set: {case.end_time: 16.0}
        inherit: [resolution.h_over_dx]   # a run's values of these keys make their own stage run
    runs:                            # one group or a list of groups
      start_from: flume              # warm start from the stage's snapshot at start_at
      start_at: 16.0                 # (or branch_from: STAGE, from its last checkpoint)
      grid: {scheme.tic: [true, false]}          # every combination ...
      zip:                                       # ... times these lists, element by element
        case: [../h070.yaml, ../h070_hb07785.yaml]
        tag.clearance_m: [0.0485, 0.0785]        # tag.*: labels for the table and plots
    figures:                         # extra table columns: a statistic of one probe column
      - {name: WG1 max [m], family: gauges, column: WG1, stat: max}
    plots:                           # a figure of the table against a tag or an override
      - {x: tag.clearance_m, y: [V_G max [m3/m], Fx max [N/m]]}

In a group, `grid` and `zip` may hold `case`, `start_from`, `branch_from`, `start_at` and `tag.*`
as well as case keys. Every mistake is a SweepError: one line naming the key.
"""

from __future__ import annotations

import fnmatch
import hashlib
import itertools
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from taichi_sph.tools import deck_figures

RUN_KEYS = ("case", "start_from", "branch_from", "start_at")  # what a run is, beside overrides
TOP_KEYS = ("sweep", "description", "set", "stages", "runs", "figures", "plots", "slam")
SLAM_DEFAULTS = {  # deck_figures.analyse's
    "impact_load": deck_figures.IMPACT_LOAD,
    "near": deck_figures.SLAM_NEAR,
    "filter": deck_figures.FILTER_S,
}
GROUP_KEYS = RUN_KEYS + ("set", "grid", "zip")
STAGE_KEYS = ("case", "set", "inherit", "start_from", "branch_from", "start_at")
FIGURE_KEYS = ("name", "family", "column", "stat")
STATS = ("max", "min", "mean", "last")
DEFAULT_INHERIT = ("resolution.h_over_dx", "runtime.precision")
NAME_MAX = 100  # characters of a run directory's name before it is shortened with a hash


class SweepError(ValueError):
    """A mistake in the sweep file or its command (one line, exit 2)."""


@dataclass
class Run:
    """One simulate run of the sweep: a stage (shared) or a leaf (a row of the table)."""

    name: str
    case: Path
    overrides: dict  # dotted key -> value, in the order they apply
    stage: str | None = None  # the stage it is a run of (None: a leaf)
    start_from: str | None = None  # name of the run it warm-starts from ...
    start_at: float | None = None
    branch_from: str | None = None  # ... or branches from
    tags: dict = field(default_factory=dict)
    varied: dict = field(default_factory=dict)  # the overrides its group varies (its name)

    @property
    def needs(self) -> list[str]:
        return [n for n in (self.start_from, self.branch_from) if n]

    def set_args(self) -> list[str]:
        """--set KEY=VALUE arguments (values as YAML, as the simulate command parses them)."""
        return [f"{k}={_yaml_value(v)}" for k, v in self.overrides.items()]


@dataclass
class Sweep:
    name: str
    description: str
    file: Path
    runs: dict  # name -> Run, each after the runs it needs
    figures: list
    plots: list
    slam: dict = field(default_factory=lambda: dict(SLAM_DEFAULTS))

    @property
    def leaves(self) -> list[Run]:
        return [r for r in self.runs.values() if r.stage is None]

    def only(self, patterns: list[str]) -> None:
        """Keep the leaves whose names match one of the glob patterns, and the stages they
        need (SweepError when a pattern matches none)."""
        if not patterns:
            return
        for pat in patterns:
            if not any(fnmatch.fnmatchcase(r.name, pat) for r in self.leaves):
                names = ", ".join(r.name for r in self.leaves)
                raise SweepError(f"--only {pat}: matches no run (runs: {names})")
        keep = {
            r.name for r in self.leaves if any(fnmatch.fnmatchcase(r.name, p) for p in patterns)
        }
        for name in reversed(list(self.runs)):  # dependants come after what they need
            if name in keep:
                keep.update(self.runs[name].needs)
        self.runs = {n: r for n, r in self.runs.items() if n in keep}


def _yaml_value(v) -> str:
    return json.dumps(v) if not isinstance(v, str) else v


def _name_part(key: str, value) -> str:
    text = f"{key}={_yaml_value(value)}"
    return re.sub(r"[^A-Za-z0-9._=+-]", "_", text)


def run_name(base: str, varied: dict) -> str:
    """A deterministic directory name: the case (or stage) and the overrides it varies."""
    parts = [base] + [_name_part(k, varied[k]) for k in sorted(varied)]
    name = "__".join(parts)
    if len(name) > NAME_MAX:
        digest = hashlib.sha1(name.encode()).hexdigest()[:8]
        name = f"{name[: NAME_MAX - 9]}_{digest}"
    return name


def _mapping(value, where: str) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise SweepError(f"{where}: must be a mapping, got {type(value).__name__}")
    return dict(value)


def _check_keys(block: dict, allowed, where: str) -> None:
    for k in block:
        if k not in allowed and not (where.endswith(("grid", "zip")) and _case_key(k)):
            raise SweepError(f"{where}.{k}: unknown key (allowed: {', '.join(allowed)})")


def _case_key(k) -> bool:
    return isinstance(k, str) and bool(re.fullmatch(r"[A-Za-z_][\w]*(\.[\w]+)+", k))


def _overrides(block: dict, where: str) -> dict:
    for k in block:
        if not _case_key(k):
            raise SweepError(f"{where}.{k}: not a dotted case key (e.g. scheme.tic)")
    return dict(block)


def _case_path(value, base: Path, where: str) -> Path:
    if not isinstance(value, str):
        raise SweepError(f"{where}: a case file path, got {value!r}")
    path = (base / value).resolve()
    if not path.is_file():
        raise SweepError(f"{where}: {value}: no such case file (paths are relative to the sweep)")
    return path


def _rows(group: dict, where: str) -> list[dict]:
    """The group's combinations: the grid's product times the zip's rows."""
    grid = _mapping(group.get("grid"), f"{where}.grid")
    zipped = _mapping(group.get("zip"), f"{where}.zip")
    _check_keys(grid, RUN_KEYS, f"{where}.grid")
    _check_keys(zipped, RUN_KEYS, f"{where}.zip")
    for k, v in {**grid, **zipped}.items():
        if not isinstance(v, list) or not v:
            raise SweepError(f"{where}: {k}: a non-empty list of values, got {v!r}")
    both = set(grid) & set(zipped)
    if both:
        raise SweepError(f"{where}: {sorted(both)[0]} is in both grid and zip")
    lengths = {len(v) for v in zipped.values()}
    if len(lengths) > 1:
        raise SweepError(f"{where}.zip: lists of different lengths ({sorted(lengths)})")
    zrows = [dict(zip(zipped, vals)) for vals in zip(*zipped.values())] if zipped else [{}]
    grows = [dict(zip(grid, vals)) for vals in itertools.product(*grid.values())] or [{}]
    return [{**g, **z} for g in grows for z in zrows]


def load(path: str | Path, extra: list[str] = ()) -> Sweep:
    """Read and expand a sweep file (raises SweepError); `extra`: KEY=VALUE overrides added to
    its `set` (the command's --set)."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise SweepError(f"{path}: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise SweepError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    doc = _mapping(doc, str(path))
    _check_keys(doc, TOP_KEYS, "sweep file")
    base = path.parent.resolve()
    shared = _overrides(_mapping(doc.get("set"), "set"), "set")
    for text in extra:
        key, sep, value = text.partition("=")
        if not sep or not _case_key(key.strip()):
            raise SweepError(f"--set {text!r}: expected KEY=VALUE with a dotted case key")
        try:
            shared[key.strip()] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise SweepError(f"--set {key}: value {value!r} is not valid YAML") from None
    stages = _mapping(doc.get("stages"), "stages")
    for sname, st in stages.items():
        st = _mapping(st, f"stages.{sname}")
        _check_keys(st, STAGE_KEYS, f"stages.{sname}")
        if "case" not in st:
            raise SweepError(f"stages.{sname}: needs a case")
        stages[sname] = st
    groups = doc.get("runs")
    if groups is None:
        raise SweepError("sweep file: needs runs")
    groups = groups if isinstance(groups, list) else [groups]
    runs: dict[str, Run] = {}

    def stage_run(sname: str, inherited_from: dict, where: str, chain=()) -> str:
        """The run of stage `sname` for a dependant with these overrides (created once)."""
        if sname not in stages:
            known = ", ".join(stages) or "none"
            raise SweepError(f"{where}: no stage {sname!r} (stages: {known})")
        if sname in chain:
            loop = " -> ".join(chain + (sname,))
            raise SweepError(f"stages.{sname}: starts from itself ({loop})")
        st = stages[sname]
        inherit = st.get("inherit", list(DEFAULT_INHERIT))
        if not isinstance(inherit, list):
            raise SweepError(f"stages.{sname}.inherit: a list of dotted keys")
        own = _overrides(_mapping(st.get("set"), f"stages.{sname}.set"), f"stages.{sname}.set")
        inherited = {k: inherited_from[k] for k in inherit if k in inherited_from}
        varied = {k: v for k, v in inherited.items() if shared.get(k, object()) != v}
        overrides = {**shared, **own, **inherited}
        name = run_name(sname, varied)
        if name not in runs:
            run = Run(
                name,
                _case_path(st["case"], base, f"stages.{sname}.case"),
                overrides,
                stage=sname,
                varied=varied,
            )
            up = chain + (sname,)
            _link(run, st, f"stages.{sname}", lambda s, w: stage_run(s, overrides, w, up))
            runs[name] = run
        return name

    for gi, group in enumerate(groups):
        where = f"runs[{gi}]" if len(groups) > 1 else "runs"
        group = _mapping(group, where)
        _check_keys(group, GROUP_KEYS, where)
        own = _overrides(_mapping(group.get("set"), f"{where}.set"), f"{where}.set")
        rows = _rows(group, where)
        # runs of one case with the same overrides from different stages: the stage names them
        plain = [(row.get("case", group.get("case")), _varied(row)) for row in rows]
        by_stage = len({json.dumps(x, sort_keys=True, default=str) for x in plain}) < len(rows)
        for row in rows:
            spec = {k: group[k] for k in RUN_KEYS if k in group}
            spec.update({k: row[k] for k in RUN_KEYS if k in row})
            tags = {k[4:]: v for k, v in row.items() if k.startswith("tag.")}
            varied = _varied(row)
            if "case" not in spec:
                raise SweepError(f"{where}: needs a case (in the group, its grid or its zip)")
            case = _case_path(spec["case"], base, f"{where}.case")
            overrides = {**shared, **own, **varied}
            name_vary = dict(varied)
            for k in ("start_from", "branch_from"):
                if k in row and by_stage:
                    name_vary[k] = row[k]
            name = run_name(case.stem, name_vary)
            if name in runs:
                raise SweepError(f"{where}: two runs named {name} (the same case and overrides)")
            run = Run(name, case, overrides, tags=tags, varied=varied)
            _link(run, spec, where, lambda s, w, o=overrides: stage_run(s, o, w))
            runs[name] = run
    return Sweep(
        name=str(doc.get("sweep") or path.stem),
        description=str(doc.get("description") or ""),
        file=path.resolve(),
        runs=runs,
        figures=_figures(doc.get("figures")),
        slam=_slam(doc.get("slam")),
        plots=_plots(doc.get("plots")),
    )


def _varied(row: dict) -> dict:
    """The case keys a row of a group sets (not what it starts from, not its tags)."""
    return {k: v for k, v in row.items() if k not in RUN_KEYS and not k.startswith("tag.")}


def _link(run: Run, spec: dict, where: str, stage_of) -> None:
    """Set where a run starts from: a warm start (start_from + start_at) or a branch."""
    if "start_from" in spec and "branch_from" in spec:
        raise SweepError(f"{where}: start_from and branch_from exclude each other")
    if "start_from" in spec:
        at = spec.get("start_at")
        if not isinstance(at, (int, float)) or isinstance(at, bool):
            raise SweepError(f"{where}.start_at: a time in s is needed with start_from, got {at!r}")
        run.start_from = stage_of(spec["start_from"], f"{where}.start_from")
        run.start_at = float(at)
    elif "start_at" in spec:
        raise SweepError(f"{where}.start_at: only with start_from")
    if "branch_from" in spec:
        run.branch_from = stage_of(spec["branch_from"], f"{where}.branch_from")


def _slam(value) -> dict:
    """How the deck figures find the slam: F_y [N/m] through `impact_load` nearest `near` [s],
    pressures and forces through a `filter` [s] moving average."""
    value = _mapping(value, "slam")
    _check_keys(value, tuple(SLAM_DEFAULTS), "slam")
    for k, v in value.items():
        if not isinstance(v, (int, float)) or isinstance(v, bool) or v < 0:
            raise SweepError(f"slam.{k}: a number >= 0, got {v!r}")
    return {**SLAM_DEFAULTS, **{k: float(v) for k, v in value.items()}}


def _entries(value, section: str, keys, shape: str):
    """(i, mapping) for each entry of a list-of-mappings section (figures, plots), each checked
    for unknown keys."""
    value = value or []
    if not isinstance(value, list):
        raise SweepError(f"{section}: a list of {shape}")
    for i, entry in enumerate(value):
        entry = _mapping(entry, f"{section}[{i}]")
        _check_keys(entry, keys, f"{section}[{i}]")
        yield i, entry


def _figures(value) -> list:
    out = []
    for i, f in _entries(value, "figures", FIGURE_KEYS, "{name, family, column, stat}"):
        for k in ("family", "column"):
            if not isinstance(f.get(k), str):
                raise SweepError(f"figures[{i}].{k}: needed (a probe family, one of its columns)")
        stat = f.get("stat", "max")
        if stat not in STATS:
            raise SweepError(f"figures[{i}].stat: {stat!r}: one of {', '.join(STATS)}")
        out.append({"name": str(f.get("name") or f"{f['column']} {stat}"), **f, "stat": stat})
    return out


def _plots(value) -> list:
    out = []
    for i, p in _entries(value, "plots", ("x", "y"), "{x, y}"):
        y = p.get("y")
        y = [y] if isinstance(y, str) else y
        if not isinstance(p.get("x"), str) or not y or not all(isinstance(c, str) for c in y):
            raise SweepError(f"plots[{i}]: x (a tag.* or case key) and y (table columns) needed")
        out.append({"x": p["x"], "y": list(y)})
    return out
