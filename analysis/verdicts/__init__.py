"""Verdicts stage: every DEM-vs-model comparison read against its error budget.

- :mod:`analysis.verdicts.rules`: the verdict of one observable (agrees, deviates, inconclusive)
- :mod:`analysis.verdicts.report`: the band figures and the HTML table of the verdicts
"""
