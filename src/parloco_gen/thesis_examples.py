"""The thesis's numeric examples: inputs and printed results, exactly as printed.

Used by ``parloco demo`` and by the tests, which compare the compiled solvers against these
values at the printed precision. Errata are recorded beside the value they concern (see
../shared/THESIS_NOTES.md).
"""
from __future__ import annotations

import math

# Table 3.1: body position and orientation relative to the global frame.
TABLE_3_1 = {
    "roll": math.radians(10.0),
    "pitch": math.radians(5.0),
    "yaw": math.radians(0.0),
    "position": (0.0, 0.0, 1.6),
}

# Table 3.2: global foot positions [m] (rounded as printed; the thesis computed with these).
TABLE_3_2 = (
    (0.716, 0.0, 0.0),
    (-0.358, 0.620, 0.0),
    (-0.358, -0.620, 0.0),
)

# Table 3.3: inverse displacement results, elbow (knee) down, degrees, printed to 0.001.
TABLE_3_3_DEG = (
    (-10.0, 59.628, -49.243),
    (0.802, 34.781, -38.275),
    (9.817, 61.252, -49.877),
)
TABLE_3_3_PRECISION_DEG = 0.0005  # half a unit in the last printed digit

# Table 3.4: 2-2-2 forward displacement with theta21, theta32, theta43 unsensed, degrees,
# printed to 0.001. Columns: theta21, theta32, theta43 (the printed third header "theta33" is
# a misprint). Errata (THESIS_NOTES.md): row 1's theta32 is -100.922 (the printed +100.922
# leaves loop residuals of 7.8 and 3.8 m^2); row 2's 190.845 is -169.155 wrapped.
TABLE_3_4_PRINTED_DEG = (
    (174.937, 100.922, 138.802),
    (170.639, 190.845, 172.999),
    (-11.224, 34.111, -132.854),
    (-6.965, 36.389, -51.980),
    (-10.0, 34.781, -49.877),
    (-10.416, -38.078, -49.597),
)
TABLE_3_4_DEG = (
    (174.937, -100.922, 138.802),  # erratum: sign of theta32
    (170.639, 190.845, 172.999),
    (-11.224, 34.111, -132.854),
    (-6.965, 36.389, -51.980),
    (-10.0, 34.781, -49.877),
    (-10.416, -38.078, -49.597),
)
TABLE_3_4_UNSENSED = ((0, 0), (1, 1), (2, 2))  # (leg, joint): theta21, theta32, theta43
TABLE_3_4_STABLE = (False, False, False, True, True, False)  # Sec. 3.2: solutions 4 and 5
TABLE_3_4_POSE_ROW = 4  # solution 5 matches the pre-specified joint angles
TABLE_3_4_TOTAL = 16
TABLE_3_4_PRECISION_DEG = 0.001  # the tolerance; THESIS_NOTES measured 0.0006


# ---------------------------------------------------------------------------------------------
# IMPASS, Ch. 7: mobility of the contact cases (Modified Grubler-Kutzbach criterion, Eq. 7.3)
# ---------------------------------------------------------------------------------------------
# One row per case: (name, contact_case options, n, g, sum f, v, m, continuous DOF, source).
# n, g, sum f, v and m are as printed, with d = 6 and S^c empty throughout ("text" marks a value
# implied by the text rather than printed). "continuous" is what the text says of the DOF.
# Errata (THESIS_NOTES.md): Eq. 7.15 prints "+16+3" for v = 2 (the sum is then 1, not 0);
# S^c of 1-1: parallel & equal is one line, not empty (m is 3 either way). The Fig. 7.18 cases
# are reconstructed (the figure is missing): 1-3, 2-3, 3-3 "parallel & unequal".
CH7_MOBILITY_TABLE = (
    ("1-1: parallel & unequal", {}, 4, 4, 8, 0, 2, 2, "Eq. 7.1; Sec. 7.1: both DOF continuous"),
    ("1-1: parallel & equal", {}, 4, 4, 8, 1, 3, 2, "Eq. 7.2; Eq. 7.7: omega_z instantaneous"),
    ("2-1: parallel & unequal", {}, 5, 6, 12, 0, 0, 0, "Eq. 7.9"),
    ("1-2: parallel & unequal", {}, 5, 6, 12, 0, 0, 0, "Eq. 7.9"),
    ("2-1: parallel & equal", {}, 5, 6, 12, 1, 1, 1, "Eq. 7.10; Fig. 7.8: continuous"),
    ("1-2: parallel & equal", {}, 5, 6, 12, 1, 1, 1, "Eq. 7.10"),
    ("1-2: parallel & equal", {"separation": 120}, 5, 6, 12, 1, 1, 1, "Fig. 7.16a (as Eq. 7.10)"),
    ("2-2: parallel & equal", {}, 6, 8, 16, 3, 1, 1, "Eq. 7.11; Fig. 7.8: continuous"),
    ("2-2: parallel & equal", {"separation": 120}, 6, 8, 16, 3, 1, 1, "Fig. 7.16b (as Eq. 7.11)"),
    ("2-2: parallel & unequal", {}, 6, 8, 16, 2, 0, 0, "Eq. 7.15 (+16+2 erratum)"),
    ("2-2: parallel & unequal", {"separation": 120}, 6, 8, 16, 2, 0, 0, "Eq. 7.15 at 120 deg (text)"),
    ("1-1: skew", {}, 4, 4, 8, 0, 2, 2, "Eq. 7.16"),
    ("3-3: parallel & equal", {}, 8, 12, 24, 6, 0, 0, "Sec. 7.4"),
    ("1-3: parallel & equal", {}, 6, 8, 16, 3, 1, 0, "Fig. 7.17a: instantaneous (v: text)"),
    ("1-2: skew", {}, 5, 6, 12, 1, 1, 0, "Fig. 7.17b: instantaneous (v: text)"),
    ("fig7.18a", {}, 6, 8, 16, 2, 0, 0, "Fig. 7.18: v = 2"),
    ("fig7.18b", {}, 7, 10, 20, 4, 0, 0, "Fig. 7.18: v = 4"),
    ("fig7.18c", {}, 8, 12, 24, 6, 0, 0, "Fig. 7.18: v = 6"),
    ("fig7.19", {}, 6, 8, 16, 2, 0, 0, "Fig. 7.19: non-coplanar, m = 0 (v: text)"),
)
EQ_7_15_PRINTED = "m = 6(6-8-1) + 16 + 3 - 0 = 0"  # the printed sum is 1: v = 2, not 3
EQ_7_15_CORRECTED = "m = 6(6-8-1) + 16 + 2 - 0 = 0"

# Sec. 7.2.2, "2-2: parallel & equal" (c = |P1P2|), as printed: the hub's circle (Fig. 7.8),
# the points C1 (l1 = l2 = c) and C2, C3 (the longest spoke, 2c/sqrt 3) of Fig. 7.9(b), and the
# forward singularities of Eq. 7.14. Ratios to c; angles in degrees.
SEC_7_2_2 = {
    "r_over_c": 1.0 / math.sqrt(3.0),            # r = c / sqrt 3
    "a_over_c": 1.0 / (2.0 * math.sqrt(3.0)),    # a = c / (2 sqrt 3)
    "equal_length_over_c": 1.0,                  # C1: l1 = l2 = c
    "longest_over_c": 2.0 / math.sqrt(3.0),      # C2, C3: 2c / sqrt 3
    "singular_phi_deg": (-60.0, 60.0),           # C1 = 0 or C2 = 0 at phi = +-60 deg
    "skew_twist_deg": 60.0,                      # Sec. 7.3: beta_tw = 60 deg
}
SEC_7_2_2_PRECISION = 1e-12  # the printed values are exact formulas
