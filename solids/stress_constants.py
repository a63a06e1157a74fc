"""The frictional model's constants as the compiled kernels take them: one validated object.

A :class:`solids.material.GranularMaterial` names its model in words and degrees; the kernels take
sin(phi), exponents and small integer codes. :func:`stress_constants` makes that translation once
and checks the one thing the material cannot check alone, the combination of its settings:

- the exponent n of report eq. 6-7 on each branch, from the n rule (solids/frictional_stress.py,
  ``shape_exponent``): the dilating branch (div v >= 0) and the compacting one (div v < 0). Both
  must exceed 1, or the envelope p = p_c b^(n-1) is not a yield surface: the rule "mfix" takes
  n = sqrt(3)/(2 sin phi) when dilating, which is 1 at phi = 60 deg, so it needs phi < 60 deg.

The point law (solids/frictional_stress.py) reads the rule and n itself at every point
(:meth:`StressConstants.point_law`); the projection onto the yield set (solids/yield_set.py) takes
the two branch exponents (:meth:`StressConstants.yield_set`).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from twophase.errors import InputError

from .frictional_stress import CRITICAL_STATE, MODEL_CODES, N_RULE_CODES, shape_exponent

#: exponent handed to the projection of the critical-state model, whose flat disc has none
DISC_EXPONENT = 2.0


class StressConstants(NamedTuple):
    """sin_phi: sin of the internal friction angle; n: the material's exponent; n_dilating,
    n_compacting: the exponent of each branch by the n rule; delta_min: the strain-rate floor of
    the point law (1/s); model, n_rule: the integer codes of solids/frictional_stress.py; cutoff:
    the tension cut-off of report section 2.1."""
    sin_phi: float
    n: float
    n_dilating: float
    n_compacting: float
    delta_min: float
    model: int
    n_rule: int
    cutoff: bool

    def point_law(self):
        """(sin_phi, n, delta_min, model, n_rule, cutoff): the trailing arguments of
        solids.frictional_stress.frictional_stress."""
        return self.sin_phi, self.n, self.delta_min, self.model, self.n_rule, self.cutoff

    def yield_set(self):
        """(sin_phi, n_dil, n_com, model, cutoff): the yield set's constants for its projection
        (solids/yield_set.py). The critical-state disc has no exponent and no separate cut-off."""
        if self.model == CRITICAL_STATE:
            return self.sin_phi, DISC_EXPONENT, DISC_EXPONENT, self.model, False
        return self.sin_phi, self.n_dilating, self.n_compacting, self.model, self.cutoff


def stress_constants(material) -> StressConstants:
    """The kernel constants of a GranularMaterial; raises InputError naming solids.phi_deg where the
    n rule gives an exponent <= 1 on a branch (the rule "mfix" at phi >= 60 deg)."""
    sin_phi = math.sin(material.phi)
    model = MODEL_CODES[material.stress_model]
    rule, n = N_RULE_CODES[material.n_rule], float(material.n)
    n_dil, n_com = shape_exponent(1.0, sin_phi, n, rule), shape_exponent(-1.0, sin_phi, n, rule)
    if model != CRITICAL_STATE and not min(n_dil, n_com) > 1.0:
        raise InputError(
            f"solids.phi_deg = {material.phi_deg!r} is out of range for solids.n_rule = {material.n_rule!r}: "
            f"valid 0 < solids.phi_deg < 60 (deg), where n = sqrt(3)/(2 sin phi) > 1 (here {n_dil:.4g})"
        )
    return StressConstants(sin_phi, n, n_dil, n_com, float(material.delta_min), model, rule,
                           bool(material.tension_cutoff))
