"""amcd.Table: a table as a dict of equal-length 1-D numpy columns, named as in amcd's CSVs."""

from typing import Any


class Table(dict):
    """A table: column name -> 1-D numpy array, every column of shape (n_rows,), named and in
    the units of the CSV amcd writes for it (e.g. amcd.campbell(...)["table"] is
    `amcd campbell --csv`). A dict, so it pickles and converts like one; to_pandas() gives
    a DataFrame (pandas imported only then)."""

    def to_pandas(self) -> Any:
        """The table as a pandas DataFrame, one column per key (ImportError without pandas)."""
        try:
            import pandas
        except ImportError as error:  # an optional dependency
            raise ImportError("Table.to_pandas needs pandas (Debian: python3-pandas)") from error
        return pandas.DataFrame(dict(self))

    def __repr__(self) -> str:
        rows = len(next(iter(self.values()))) if self else 0
        return "<amcd.Table %d rows: %s>" % (rows, ", ".join(self))

    def __reduce__(self):  # pickles as Table(dict) (a dict subclass without instance state)
        return (Table, (dict(self),))
