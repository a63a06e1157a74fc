"""Heap runs shared by tests/test_heap.py and tests/test_loaded_edge.py (not a test module)."""
from __future__ import annotations

from cases import heap
from cases import heap_measures
from cases.runner import run_case

# The coarsest grid on which the pour forms a heap that comes to rest: at dx = 0.04 m it measured
# 17.8 or 24.7 deg (11 or 30 outputs, a fixed inlet) and still moved at > 1e-3 m/s; at dx = 0.03125 m
# no flank could be fitted. At dx = 0.025 m with the case's defaults (the rising inlet, the floor
# holding stress-free grains, dilation ending at the critical state), 11 outputs: phi = 20 16.6 deg,
# at rest 0.80 s after the feed stops; phi = 30 35.5 deg and still moving at 2.1e-2 m/s 1 s after it
# (the output times move the CFL steps, and the last avalanche with them).
COARSE_DX = 0.025  # m
# One pour per output count (tests/validation/heap_ensemble.py): the output times move the CFL steps,
# and with them where the last avalanche stops, so a single pour says little.
ENSEMBLE_OUTPUTS = (11, 20, 25, 30, 35, 40)


def pour(out, phi, outputs, **settings):
    """One pour at COARSE_DX (the case's defaults unless settings say otherwise); its Result."""
    return run_case(heap, {"dx": COARSE_DX, "phi": phi, "outputs": outputs, **settings}, out=out, progress=False,
                    plot=False)


def pours(tmp_path, phi, **settings):
    """The default pour at COARSE_DX once per ENSEMBLE_OUTPUTS: (final slopes in deg, how many came
    to rest within 1 s of the feed stopping, heap_measures.at_rest_within)."""
    slopes, at_rest = [], 0
    for k in ENSEMBLE_OUTPUTS:
        res = pour(tmp_path / str(k), phi, k, **settings)
        slopes.append(float(res.series["slope_angle"][-1]))
        at_rest += heap_measures.at_rest_within(res)
    return slopes, at_rest


def wedge(tmp_path, **settings):
    """A pre-formed wedge (heap mode = wedge) at COARSE_DX, 10 outputs; the run's Result."""
    return run_case(heap, {"mode": "wedge", "dx": COARSE_DX, "outputs": 10, **settings}, out=tmp_path,
                    progress=False, plot=False)
