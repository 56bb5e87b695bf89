"""One time-history type for every simulation, in the manner of python-control's `TimeResponseData`.

A `TimeHistory` holds the sample times [s] and named signals, each an array whose first
axis is time, with its unit and its display label; which signals are states and which are
inputs; the period that expresses time in orbits (or in spin periods); whether the inputs
are held from each sample to the next (sampled control); and why the run stopped early, if
it did. Signals read as attributes (``h.dL``) or items (``h["dL"]``).

>>> import numpy as np
>>> h = TimeHistory(np.linspace(0.0, 10.0, 3), {"dL": np.array([0.5, 0.2, 0.0])}, {"dL": "m"},
...                 state_names=("dL",), labels={"dL": "δL"}, period=20.0)
>>> h.dL[-1], h.t_orbits[-1], h.units["dL"]
(np.float64(0.0), np.float64(0.5), 'm')
>>> h
<TimeHistory: 3 samples over 0.5 orbits; states dL [m]>
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import ParameterError

if TYPE_CHECKING:
    from .plot import Plot

__all__ = ["TimeHistory", "settling_time", "ascii_unit"]

#: Units as ASCII column suffixes (CSV, pandas).
_ASCII = {"μC": "uC", "μC²": "uC2", "μA": "uA", "m/s": "m_s", "rad/s": "rad_s", "m³/s²": "m3_s2", "°": "deg",
          "kg m²/s": "kg_m2_s", "C²": "C2", "": ""}


def ascii_unit(unit: str) -> str:
    """A unit as an ASCII identifier suffix (``μC`` -> ``uC``, ``m/s`` -> ``m_s``)."""
    if unit in _ASCII:
        return _ASCII[unit]
    return unit.replace("μ", "u").replace("²", "2").replace("³", "3").replace("/", "_").replace(" ", "_")


def settling_time(t: np.ndarray, y: np.ndarray, fraction: float = 0.02) -> float | None:
    """Time after which ``|y|`` stays within ``fraction`` of its peak ``max |y|``.

    Returns None when the last sample is still outside the band (not settled
    within the record) or the history is not finite (a diverging linear model
    overflows), and 0 for an identically zero history.
    """
    y = np.abs(np.asarray(y, dtype=float))
    if not np.all(np.isfinite(y)):
        return None
    peak = y.max()
    if peak == 0.0:
        return 0.0
    outside = np.flatnonzero(y > fraction * peak)
    last = outside[-1]
    if last == y.size - 1:
        return None
    return float(t[last + 1])


@dataclass(frozen=True, repr=False)
class TimeHistory:
    """The history of one simulation (module notes).

    Attributes
    ----------
    t : ndarray (n,)
        Sample times [s].
    signals : mapping
        Name -> array whose first axis is time (n, ...).
    units : mapping
        Name -> unit ("" for a ratio, or for scaled units the signal's label says).
    state_names, input_names : tuple of str
        The names of the signals that are states and inputs (the others are outputs).
    labels : mapping
        Name -> display label (``"δL"``); the name by default.
    period : float, optional
        The period [s] that expresses time in orbits (`t_orbits`).
    hold : bool
        The inputs are held from each sample to the next (zero-order hold): the input of the last
        sample repeats the one held over the last interval.
    error : str, optional
        Why the run stopped before its end; None when it completed.
    title : str
        What the history is of (the design's name, "linear", ...).
    """

    t: np.ndarray
    signals: Mapping[str, np.ndarray]
    units: Mapping[str, str] = field(default_factory=dict)
    state_names: tuple[str, ...] = ()
    input_names: tuple[str, ...] = ()
    labels: Mapping[str, str] = field(default_factory=dict)
    period: float | None = None
    hold: bool = False
    error: str | None = None
    title: str = ""

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        signals = {name: np.asarray(value) for name, value in self.signals.items()}
        for name, value in signals.items():
            if value.shape[:1] != t.shape:
                raise ValueError(f"signal {name!r} has {value.shape[:1]} samples, the time {t.shape}")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "signals", signals)
        object.__setattr__(self, "units", {name: self.units.get(name, "") for name in signals})

    def __getattr__(self, name: str) -> np.ndarray:
        signals = self.__dict__.get("signals", {})
        if name in signals:
            return signals[name]
        raise AttributeError(f"{type(self).__name__} has no signal {name!r}; it holds {', '.join(signals)}")

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def __contains__(self, name: object) -> bool:
        return name in self.signals

    def get(self, name: str, default: Any = None) -> Any:
        """The signal ``name``, or ``default`` when the history does not hold it."""
        return self.signals.get(name, default)

    @property
    def names(self) -> tuple[str, ...]:
        """Every signal's name, in order."""
        return tuple(self.signals)

    @property
    def output_names(self) -> tuple[str, ...]:
        """The signals that are neither states nor inputs."""
        return tuple(n for n in self.signals if n not in self.state_names and n not in self.input_names)

    @property
    def time(self) -> np.ndarray:
        """The sample times [s] (python-control's name)."""
        return self.t

    def _stack(self, names: Iterable[str]) -> np.ndarray:
        rows = [self.signals[n].reshape(self.t.size, -1).T for n in names]
        return np.vstack(rows) if rows else np.empty((0, self.t.size))

    @property
    def states(self) -> np.ndarray:
        """The state signals stacked, one row per component (states x time, as python-control's)."""
        return self._stack(self.state_names)

    @property
    def inputs(self) -> np.ndarray:
        """The input signals stacked, one row per component (inputs x time)."""
        return self._stack(self.input_names)

    @property
    def outputs(self) -> np.ndarray:
        """The output signals stacked, one row per component (outputs x time)."""
        return self._stack(self.output_names)

    @property
    def completed(self) -> bool:
        return self.error is None

    @property
    def t_orbits(self) -> np.ndarray:
        """Time in orbits (or spin periods): t / `period`."""
        if self.period is None:
            raise ValueError("the history has no period to express its time in")
        return self.t / self.period

    def label(self, name: str) -> str:
        """``label [unit]`` of a signal, as an axis shows it."""
        unit = self.units.get(name, "")
        return f"{self.labels.get(name, name)} [{unit}]" if unit else self.labels.get(name, name)

    def settling_orbits(self, name: str, fraction: float = 0.02) -> float | None:
        """2 % settling time of signal ``name`` in orbits (None if it has not settled)."""
        ts = settling_time(self.t, self.signals[name], fraction)
        return None if ts is None or self.period is None else ts / self.period

    def replace(self, **changes: Any) -> TimeHistory:
        """A copy with some attributes changed (``title``, ``signals``, ...)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    def columns(self, names: Iterable[str] | None = None) -> dict[str, np.ndarray]:
        """Flat columns ``name_unit`` (ASCII), a vector signal split per component (``r_0_1_m``)."""
        out = {"t_s": self.t}
        if self.period is not None:
            out["t_orbits"] = self.t_orbits
        for name in self.signals if names is None else names:
            value = self.signals[name]
            suffix = ascii_unit(self.units.get(name, ""))
            flat = value.reshape(value.shape[0], -1)
            for k in range(flat.shape[1]):
                index = "" if flat.shape[1] == 1 else "_" + "_".join(
                    str(i) for i in np.unravel_index(k, value.shape[1:]))
                out[f"{name}{index}{'_' + suffix if suffix else ''}"] = flat[:, k]
        return out

    def csv_text(self, names: Iterable[str] | None = None) -> str:
        """The history as CSV (`columns`), numbers in their shortest round-trip decimals."""
        columns = self.columns(names)
        lines = [",".join(columns)]
        data = np.column_stack(list(columns.values()))
        lines += [",".join(map(repr, row.tolist())) for row in data]
        return "\n".join(lines) + "\n"

    def to_pandas(self) -> Any:
        """A `pandas.DataFrame` of the `columns`, indexed by time [s] (pandas is an optional dependency)."""
        try:
            import pandas as pd
        except ImportError:
            raise ParameterError("pandas", "to_pandas needs pandas: pip install pandas") from None
        columns = self.columns()
        return pd.DataFrame(columns).set_index("t_s")

    def plot(self, names: Iterable[str] | None = None, ax: Any = None, **style: Any) -> Plot:
        """Each signal against time in its own axes (`lincoulomb.core.plot.history_plot`)."""
        from .plot import history_plot

        return history_plot(self, names, ax=ax, **style)

    def __repr__(self) -> str:
        span = (f"{self.t_orbits[-1] - self.t_orbits[0]:.4g} orbits" if self.period is not None and self.t.size
                else f"{(self.t[-1] - self.t[0]) if self.t.size else 0:.4g} s")
        parts = []
        for kind, names in (("states", self.state_names), ("inputs", self.input_names),
                            ("outputs", self.output_names)):
            if names:
                shown = ", ".join(f"{n} [{self.units[n]}]" if self.units.get(n) else n for n in names[:8])
                parts.append(f"{kind} {shown}" + (f" and {len(names) - 8} more" if len(names) > 8 else ""))
        text = f"<TimeHistory{' ' + repr(self.title) if self.title else ''}: {self.t.size} samples over {span}"
        text += ("; " + "; ".join(parts)) if parts else ""
        if self.error is not None:
            text += f"; stopped: {self.error[:120]}"
        return text + ">"
