"""The segregation judged on the DEM's own flow, beside the coupled model: which part is at fault.

The kinematic model (``model.velocity: given``, :mod:`continuum`) drives the same species
transport with the DEM seed mean's measured ``v(y, t)``, ``phi(y, t)`` and ``h(t)``
(``results/<case>/dem/flow.csv``) instead of the model's momentum balance. Its ``y_com`` and
``f_i`` get verdict rows of their own (``model`` :data:`KINEMATIC`, beside :data:`COUPLED`); its
flow observables are the DEM's and get none. :func:`attribution` reads the pair: the coupled
model deviates where the kinematic one agrees -> the rheology or the coupling is at fault (the
segregation closure is right on the right flow); both deviate -> the segregation closure; the
coupled agrees where the kinematic deviates -> the segregation closure, its error offset by the
model's own flow.
"""

from __future__ import annotations

import pandas as pd

from .rules import AGREES, COUPLED, DEVIATES, KINEMATIC

#: what the pair of verdicts (coupled, kinematic) on one segregation observable says
FINDINGS = {
    (DEVIATES, AGREES): "the rheology or the coupling: the segregation closure agrees on the DEM's own flow",
    (DEVIATES, DEVIATES): "the segregation closure: it deviates on the DEM's own flow too",
    (AGREES, DEVIATES): "the segregation closure, offset by the model's own flow (compensating errors)",
    (AGREES, AGREES): "neither: both agree",
}
#: any other pair (inconclusive, set-up limited): no finding
NO_FINDING = "no finding: a verdict of the pair is neither agrees nor deviates"


def is_segregation_observable(name: str) -> bool:
    """``y_com_<sp>`` and the profiles ``f_<sp>(y) at t=...``: what the kinematic model predicts."""
    return name.startswith("y_com_") or name.startswith("f_")


def attribution(table: pd.DataFrame) -> pd.DataFrame:
    """Per case and segregation observable judged by both models: ``case, observable, coupled,
    kinematic, finding`` (:data:`FINDINGS`); empty when no kinematic row is in ``table`` (the
    verdict rows of ``verdicts.csv``, with their ``model`` column)."""
    columns = ["case", "observable", "coupled", "kinematic", "finding"]
    if "model" not in table or not (table["model"] == KINEMATIC).any():
        return pd.DataFrame(columns=columns)
    rows = table[table["kind"] == "verdict"] if "kind" in table else table
    rows = rows[rows["model"].isin([COUPLED, KINEMATIC])]
    pivot = rows.pivot_table(index=["case", "observable"], columns="model", values="verdict", aggfunc="first")
    out = []
    for (case, obs), pair in pivot.iterrows():
        if not is_segregation_observable(obs) or pd.isna(pair.get(COUPLED)) or pd.isna(pair.get(KINEMATIC)):
            continue
        key = (pair[COUPLED], pair[KINEMATIC])
        out.append({"case": case, "observable": obs, "coupled": key[0], "kinematic": key[1],
                    "finding": FINDINGS.get(key, NO_FINDING)})
    return pd.DataFrame(out, columns=columns)
