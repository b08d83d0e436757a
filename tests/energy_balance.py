"""The energy balance the operating tests of both models close: one residual, one tolerance."""

import numpy as np


def balance_residual(ds, sinks, upstream="line_energy") -> float:
    """Largest change over the run of (energy in − every sink and store), relative to the largest
    energy of the run: it must stay constant (its start holds the initial kinetic energy)."""
    residual = ds[upstream].values - sum(ds[name].values for name in sinks)
    scale = max(float(ds[upstream].values[-1]), float(ds.kinetic_energy.values.max()))
    return float(np.abs(residual - residual[0]).max()) / scale


BALANCE_TOLERANCE = 1e-4  # the accumulators are integrated to rtol 1e-6 with 100·rtol·scale atol
