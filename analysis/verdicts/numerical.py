"""The solver's own error at its grid, the verdicts' ``u_num``.

Estimated from one extra solve of the same case at twice the cells and a tenth of the time
tolerances (:func:`refined`): for a scheme of order 2 (the whole run's order,
docs/accuracy.md) the coarse run's error is ``|q_N - q_2N| / (1 - 2^-2)``
(:func:`numerical_error`). At the scenes' numerics it is about 1e-4 d_s in y_com, far below the
DEM seed noise: the verdicts carry it so that they say so.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd

#: the observed order of a whole run (docs/accuracy.md): the Richardson factor of the estimate
ORDER = 2


def refined(scene):
    """The scene at twice its cells and a tenth of its time tolerances."""
    numerics = dict(scene.model.get("numerics", {}))
    numerics.update(cells=2 * int(numerics["cells"]), rtol=float(numerics["rtol"]) / 10,
                    atol=float(numerics["atol"]) / 10)
    return scene.with_changes(model={**scene.model, "numerics": numerics})


def numerical_error(coarse: pd.DataFrame, fine: pd.DataFrame, keys: Sequence[str]) -> pd.DataFrame:
    """``|coarse - fine| / (1 - 2^-ORDER)`` of every shared value column, rows matched on ``keys``
    (rounded to 1e-9); rows the fine run lacks are NaN."""
    keys = list(keys)
    values = [c for c in coarse.columns if c not in keys and c in fine.columns]
    rounded = fine[keys].round(9).assign(**{c: fine[c] for c in values})
    aligned = coarse[keys].round(9).merge(rounded, on=keys, how="left")[values]
    error = np.abs(coarse[values].to_numpy(dtype=float) - aligned.to_numpy(dtype=float)) / (1 - 2.0 ** -ORDER)
    return pd.concat([coarse[keys].reset_index(drop=True), pd.DataFrame(error, columns=values)], axis=1)
