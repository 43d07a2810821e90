"""Sweep specifications: a command, fixed options, and the points to run.

A spec is TOML (or a dict with the same layout)::

    command = "simulate"
    [fixed]
    gait = "sinusoid"
    cycles = 1
    [grid]                      # every combination: one dimension per key
    K = [0.5, 1, 2, 4, 10]
    frames-per-cycle = [50, 100]

``[zip]`` instead of ``[grid]`` pairs equal-length lists (one ``point`` dimension), and a
list of files or a glob under a key names the recordings of commands that read them
(``skeletons = "recordings/*.wcon"`` for ``simulate``, ``file = [...]`` for
``estimate-k``), one point per file. Keys are option names as on the command line
without the dashes; a key that names a positional argument of the command fills it.
"""

from __future__ import annotations

import glob
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ParameterError

#: Commands a sweep does not run: sweeps themselves, and figure reproduction.
NOT_SWEPT = ("sweep", "reproduce")
#: Keys whose string values may be globs of input files.
FILE_KEYS = ("file", "skeletons", "path")


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: ``command``, ``fixed`` options, and either a ``grid`` (every
    combination) or ``zipped`` lists (paired)."""

    command: str
    fixed: dict = field(default_factory=dict)
    grid: dict = field(default_factory=dict)
    zipped: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.grid and self.zipped:
            raise ParameterError("a sweep has a [grid] or a [zip] table, not both")
        for table, name in ((self.grid, "grid"), (self.zipped, "zip")):
            for key, values in table.items():
                if not isinstance(values, list) or not values:
                    raise ParameterError(f"[{name}] {key} must be a non-empty list")
        lengths = {len(v) for v in self.zipped.values()}
        if len(lengths) > 1:
            raise ParameterError(f"[zip] lists must have one length, got {sorted(lengths)}")
        overlap = set(self.fixed) & (set(self.grid) | set(self.zipped))
        if overlap:
            raise ParameterError(f"option(s) {sorted(overlap)} are both fixed and swept")

    @classmethod
    def from_dict(cls, data: dict, base: Path | None = None) -> SweepSpec:
        """A spec from its TOML layout; globs in file keys are expanded relative to
        ``base`` (the spec file's folder)."""
        if not isinstance(data, dict) or "command" not in data:
            raise ParameterError("a sweep spec needs a 'command'")
        unknown = set(data) - {"command", "fixed", "grid", "zip"}
        if unknown:
            raise ParameterError(f"unknown table(s) in the sweep spec: {sorted(unknown)}")
        fixed = dict(data.get("fixed", {}))
        grid = dict(data.get("grid", {}))
        zipped = dict(data.get("zip", {}))
        for table in (fixed, grid, zipped):
            for key in FILE_KEYS:
                if isinstance(table.get(key), str) and any(c in table[key] for c in "*?["):
                    table[key] = _expand(table[key], base)
        # a list of files under [fixed] is a sweep over files, one point each: a `point`
        # dimension with the files as its coordinate (a grid dimension beside a [grid])
        for key in FILE_KEYS:
            if isinstance(fixed.get(key), list):
                (grid if grid else zipped)[key] = fixed.pop(key)
        return cls(str(data["command"]), fixed, grid, zipped)

    @classmethod
    def load(cls, path) -> SweepSpec:
        try:
            import tomllib
        except ModuleNotFoundError:  # Python 3.10
            import tomli as tomllib

        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise ParameterError(f"{path}: cannot read the sweep spec ({exc.strerror})") from None
        except tomllib.TOMLDecodeError as exc:
            raise ParameterError(f"{path}: not valid TOML ({exc})") from None
        return cls.from_dict(data, path.parent)

    def to_dict(self) -> dict:
        out = {"command": self.command, "fixed": self.fixed}
        if self.grid:
            out["grid"] = self.grid
        if self.zipped:
            out["zip"] = self.zipped
        return out

    def fingerprint(self) -> str:
        """A hash of the spec (the store refuses to mix points of different specs)."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @property
    def dims(self) -> dict:
        """Dimension name -> coordinate values of the store."""
        if self.zipped:
            return {"point": list(range(len(next(iter(self.zipped.values())))))}
        return {key: list(values) for key, values in self.grid.items()} or {"point": [0]}

    @property
    def point_coordinates(self) -> dict:
        """Inputs of zipped points as coordinates along ``point``."""
        return {key: list(values) for key, values in self.zipped.items()}

    def points(self) -> list[dict]:
        """The options of every point (fixed merged with the swept values), in store
        order (C order over the grid dimensions)."""
        if self.zipped:
            keys = list(self.zipped)
            rows = zip(*(self.zipped[k] for k in keys), strict=True)
            return [{**self.fixed, **dict(zip(keys, row, strict=True))} for row in rows]
        if not self.grid:
            return [dict(self.fixed)]
        keys = list(self.grid)
        return [
            {**self.fixed, **dict(zip(keys, combo, strict=True))}
            for combo in itertools.product(*(self.grid[k] for k in keys))
        ]


def _expand(pattern: str, base: Path | None) -> list[str]:
    full = pattern if Path(pattern).is_absolute() or base is None else str(base / pattern)
    files = sorted(glob.glob(full))
    if not files:
        raise ParameterError(f"no files match {pattern!r}")
    return files


def command_line(command: str, options: dict) -> list[str]:
    """The ``undulate`` arguments of one point: positional arguments of the command
    filled from options of the same name, ``--key value`` for the rest (``--flag`` for
    true, nothing for false), and ``--json``."""
    import click

    from ..cli import main

    cmd = main.commands.get(command)
    if cmd is None:
        raise ParameterError(f"unknown command {command!r}; known: {sorted(main.commands)}")
    if command in NOT_SWEPT:
        raise ParameterError(f"command {command!r} cannot be swept")
    if "as_json" not in {p.name for p in cmd.params}:
        raise ParameterError(f"command {command!r} has no --json output to sweep")
    positional = [p.name for p in cmd.params if isinstance(p, click.Argument)]
    known = {o.lstrip("-") for p in cmd.params if isinstance(p, click.Option) for o in p.opts}
    args = [command]
    for name in positional:
        key = next((k for k in options if k.replace("-", "_") == name), None)
        if key is not None:
            args.append(str(options[key]))
    for key, value in options.items():
        if key.replace("-", "_") in positional:
            continue
        if key not in known:
            raise ParameterError(f"command {command!r} has no option --{key}")
        if value is True:
            args.append(f"--{key}")
        elif value is False:
            continue
        else:
            text = ",".join(map(str, value)) if isinstance(value, list) else str(value)
            args += [f"--{key}", text]
    return [*args, "--json"]
