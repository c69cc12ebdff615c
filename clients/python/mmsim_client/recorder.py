"""Tables of numbers by column: what a Recorder collects from frames and what headless runs read
from run.csv and sweep.csv."""
from __future__ import annotations

import csv
import importlib
import math
import os
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

from .frames import flatten

if TYPE_CHECKING:  # the optional extra: pip install mmsim-client[numpy]
    import numpy

__all__ = ["Table", "Recorder", "read_csv"]

PathLike = Union[str, "os.PathLike[str]"]


class Table:
    """Rows of numbers by column name, in insertion order.

    A column that first appears in a later row is NaN in the rows before it, and a row that
    lacks a column is NaN there, so every column has ``len(table)`` values.
    """

    def __init__(self, columns: Optional[Mapping[str, Sequence[float]]] = None) -> None:
        self._cols: Dict[str, List[float]] = {}
        self._n = 0
        if columns:
            lens = {len(v) for v in columns.values()}
            if len(lens) > 1:
                raise ValueError(f"columns of different lengths: {sorted(lens)}")
            self._cols = {k: [float(x) for x in v] for k, v in columns.items()}
            self._n = lens.pop() if lens else 0

    def add_row(self, row: Mapping[str, float]) -> None:
        """Append one row (a mapping of column name to number)."""
        for k in row:
            if k not in self._cols:
                self._cols[k] = [math.nan] * self._n
        for k, col in self._cols.items():
            col.append(float(row[k]) if k in row else math.nan)
        self._n += 1

    def __len__(self) -> int:
        return self._n

    @property
    def columns(self) -> List[str]:
        """The column names, in the order they first appeared."""
        return list(self._cols)

    def column(self, name: str) -> List[float]:
        """One column's values (a copy); KeyError names the column when it does not exist."""
        if name not in self._cols:
            raise KeyError(f"no column {name!r} (columns: {', '.join(self._cols)[:200]})")
        return list(self._cols[name])

    def __getitem__(self, name: str) -> List[float]:
        return self.column(name)

    def to_dict(self) -> Dict[str, List[float]]:
        """Every column as a list of floats."""
        return {k: list(v) for k, v in self._cols.items()}

    def to_numpy(self) -> Dict[str, "numpy.ndarray[Any, Any]"]:
        """Every column as a numpy array of float64 (needs numpy: the ``numpy`` extra)."""
        import numpy as np
        return {k: np.asarray(v, dtype=np.float64) for k, v in self._cols.items()}

    def to_pandas(self) -> Any:
        """The table as a pandas DataFrame, one column per name (needs the ``pandas`` extra;
        typed Any since pandas ships no type information without pandas-stubs)."""
        pd: Any = importlib.import_module("pandas")
        return pd.DataFrame(self.to_dict())

    def to_csv(self, path: PathLike) -> None:
        """Write a header line of the column names, then one line per row; numbers as the
        shortest text that reads back to the same double (``repr``), NaN as empty."""
        with open(path, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(self._cols)
            cols = list(self._cols.values())
            for i in range(self._n):
                w.writerow(["" if math.isnan(c[i]) else repr(c[i]) for c in cols])


class Recorder(Table):
    """Collects state frames as rows (``flatten``): ``add(frame)``, ``len(rec)``,
    ``to_numpy()``, ``to_pandas()``, ``to_csv(path)``.

    ``cable_names`` names the cable columns (``cables.tension[L1]``) when the frames do not
    carry names themselves; a frame of a refused or failed state is recorded like any other.
    """

    def __init__(self, cable_names: Optional[Sequence[str]] = None) -> None:
        super().__init__()
        self.cable_names: Optional[List[str]] = list(cable_names) if cable_names else None

    def add(self, frame: Mapping[str, Any]) -> None:
        """Append a state frame as one row."""
        self.add_row(flatten(frame, self.cable_names))

    def extend(self, frames: Iterable[Mapping[str, Any]]) -> None:
        """Append several frames."""
        for f in frames:
            self.add(f)


def read_csv(path: PathLike) -> Table:
    """A CSV file with a header line of names and numeric cells (run.csv, sweep.csv) as a Table;
    a cell that is not a number (a text column of sweep.csv) is NaN, so text columns are left
    out when every cell of them is text."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r, None)
        if header is None:
            return Table()
        cols: Dict[str, List[float]] = {h: [] for h in header}
        text = {h: True for h in header}
        for line in r:
            for i, h in enumerate(header):
                cell = line[i] if i < len(line) else ""
                try:
                    cols[h].append(float(cell))
                    text[h] = False
                except ValueError:
                    cols[h].append(math.nan)
    return Table({h: v for h, v in cols.items() if not text[h] or not v})
