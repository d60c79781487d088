"""The thesis's numeric examples: inputs and printed results, exactly as printed.

Used by ``parloco demo`` and by the tests, which compare the compiled solvers against these
values at the printed precision. Errata are recorded beside the value they concern (see
docs/errata.md).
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
# a misprint). Errata (docs/errata.md): row 1's theta32 is -100.922 (the printed +100.922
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
TABLE_3_4_PRECISION_DEG = 0.001  # the tolerance; 0.0006 measured (docs/conventions.md)


# ======================================================================================
# IMPASS (Ch. 9). Lengths in inches, angles in radians, everything printed to 3 decimals.
# Errata map an entry to (corrected value, reason); tests assert the corrected value at the
# printed precision. "Truncated" means the thesis cut a digit where rounding gives one more.
# ======================================================================================

IMPASS_PRECISION = 0.0005  # half a unit in the last printed digit

# Table 9.1: basic geometric parameters of the IMPASS model.
TABLE_9_1 = {
    "axle_length": 16.0,
    "tail_center": (0.0, -35.0, 14.0),
    "tail_radius": 21.0,
    "spoke_length": 23.5,
}

# Sec. 9.3.1 / Eq. 9.12: "1-1: parallel & unequal", theta = 0.5 rad, d1 = 14, d2 = 10 in.
EQ_9_12_JOINTS = (0.5, 14.0, 10.0)
EQ_9_12_SPOKE_DIFFERENCE = 4.0  # d1 - d2 (Eq. 9.4)
# The two tangent points of Sec. 9.3.1, the physical one first, in the body frame.
EQ_9_12_TANGENT_POINTS = ((-4.709, -37.004, -6.367), (3.637, -15.124, 19.720))
EQ_9_12 = (
    (0.970, -0.116, -0.213, 5.336),
    (0.093, 0.989, -0.119, 4.438),
    (0.224, 0.095, 0.970, 10.762),
)
EQ_9_12_ERRATA = {
    (1, 0): (0.092, "printed 0.093; h21 = 0.092457 (one unit off in the last digit)"),
    (2, 3): (10.763, "printed 10.762: truncated from 10.762618"),
}

# Sec. 9.4.3 / Eq. 9.33: "1-1: skew", theta = 0.1 rad, d1 = d2 = 10 in.
EQ_9_33_JOINTS = (0.1, 10.0, 10.0)
EQ_9_33 = (
    (0.848, -0.483, -0.218, 9.434),
    (0.467, 0.876, -0.126, -4.109),
    (0.251, 0.005, 0.968, 7.623),
)

# Table 9.2: the forward-model IK (Sec. 9.2) with B_x, B_y specified: rows theta, d1, d2,
# P3x, P3y, P3z; one tuple per solution, in the printed order.
TABLE_9_2_TARGETS = {"h14": 5.336, "h24": 4.438}
TABLE_9_2_COLUMNS = ("theta", "d1", "d2", "P3x", "P3y", "P3z")
TABLE_9_2 = (
    (-2.881, 14.0, 10.0, -4.709, -22.405, 30.131),
    (1.827, 14.0, 10.0, 4.709, -14.752, 16.976),
    (0.5, 14.0, 10.0, -4.709, -37.004, -6.367),
    (2.076, 14.0, 10.0, 4.709, -22.390, -2.119),
)
TABLE_9_2_FEASIBLE = (2,)  # "only one feasible solution ... Solution 3"
# Like Table 9.3, Table 9.2 was computed from the unrounded H of Eq. 9.12: from the printed
# 3-decimal inputs these entries move by one unit in the last digit (d1 = 13.9991 and
# d2 = 9.9991 everywhere, since sin(beta) = -0.24 amplifies the rounding of h14; P3z 30.1304,
# 16.9767; P3y -22.3908); from the unrounded inputs every entry matches.
TABLE_9_2_INPUT_SENSITIVE = tuple((r, c) for r in range(4) for c in ("d1", "d2")) + (
    (0, "P3z"), (1, "P3z"), (3, "P3y"))

# Table 9.3: the forward-model IK with y_bx = h12, y_by = h22 specified, from the unrounded H.
TABLE_9_3_TARGETS = ("h12", "h22")  # printed as -0.116, 0.989 (ill-conditioned, see notes)
TABLE_9_3 = (
    (2.642, 44.278, 40.278, -4.709, -37.004, 34.367),
    (2.642, 40.668, 36.668, -4.250, -32.996, 34.467),
    (0.5, 14.0, 10.0, -4.709, -37.004, -6.367),
    (0.5, 6.959, 2.959, -4.250, -32.996, -6.467),
    (2.642, -2.551, -6.551, 4.709, -32.996, -6.367),
    (2.642, -11.211, -15.211, 4.250, -32.004, -6.467),
    (0.5, -32.829, -36.829, 4.709, 32.996, 34.367),
    (0.5, -44.921, -48.921, 4.250, -37.004, 34.467),
)
TABLE_9_3_ERRATA = {
    (5, "P3y"): (-37.004, "printed -32.004 (sol. 6)"),
    (6, "P3y"): (-32.996, "printed +32.996 (sol. 7)"),
}
TABLE_9_3_FEASIBLE = (2, 3)  # "Solution 3 and 4 are both feasible solutions"

# Eqs. 9.27-9.28: reduced IK, parallel, B_x, B_y specified (the inputs of Table 9.2).
EQ_9_27_TARGETS = {"h14": 5.336, "h24": 4.438}
EQ_9_27_D2 = 12.0
EQ_9_27_THETA1 = -0.391          # the solution of Eq. 9.27.2 in [-pi/2, pi/2]
EQ_9_28_GAMMA = (-2.077, 0.5)    # Eq. 9.22's two roots: upper sphere, lower sphere (feasible)

# Eqs. 9.29-9.32: reduced IK, parallel, y_by, y_bz specified (from the unrounded H).
EQ_9_29_TARGETS = ("h22", "h32")  # printed 0.989, 0.095 (ill-conditioned, see notes)
EQ_9_30 = ((2.750, -2.641), (-2.558, 2.641), (0.583, -0.5), (-0.391, 0.5))  # (Theta1, gamma)
EQ_9_30_ERRATA = {
    (0, 1): (-2.642, "printed -2.641: truncated from -2.641593 (Table 9.3 prints 2.642)"),
    (1, 1): (2.642, "printed 2.641: truncated from 2.641593"),
    (2, 0): (0.584, "printed 0.583: truncated from 0.583597"),
}
EQ_9_31 = (12.0, 13.211)  # D2 of solutions 4 and 3 of Eq. 9.30 (printed in that order)
EQ_9_32 = ((-0.5, 15.211, 11.211), (0.5, 14.0, 10.0))  # (gamma = theta, d1, d2), both feasible

# Eqs. 9.34-9.36: reduced IK, skew, B_x, B_y specified (the printed H of Eq. 9.33).
EQ_9_34_TARGETS = {"h14": 9.434, "h24": -4.109}
EQ_9_35 = ((2.647, 0.0), (0.494, 0.0))  # (Theta1, Theta2)
EQ_9_36_GAMMA = (-2.814, -0.424)        # for Theta1 = 0.494; -0.424 is the feasible one

# Eqs. 9.37-9.39: reduced IK, skew, y_by, y_bz specified (from the unrounded H).
EQ_9_37_TARGETS = ("h22", "h32")  # printed 0.876, 0.005 (ill-conditioned, see notes)
EQ_9_38_PAIRS = ((2.659, -2.718), (-2.647, 2.717), (0.494, -0.424), (-0.483, 0.423))  # (Theta1, Theta3)
EQ_9_38_PAIRS_ERRATA = {
    (1, 1): (2.718, "printed 2.717: truncated from 2.717994"),
    (3, 1): (0.424, "printed 0.423: truncated from 0.423599"),
}
EQ_9_39 = {0.494: (-0.857, 0.0), -0.483: (0.865, -0.028)}  # Theta1 -> its two Theta2
EQ_9_38_JOINTS = ((11.495, 6.695, 0.529), (10.0, 10.0, 0.1), (6.661, 11.499, 0.515),
                  (10.079, 9.919, 0.961))  # (d1, d2, theta), the second numbering 9.38.1-4


def corrected(table, errata):
    """A printed table (nested tuples, or a dict of them) with its errata applied.

    Keys of ``errata`` are (row, column) with column an index or a TABLE_9_2_COLUMNS name."""
    rows = [list(row) for row in table]
    for (row, column), (value, _) in errata.items():
        index = TABLE_9_2_COLUMNS.index(column) if isinstance(column, str) else column
        rows[row][index] = value
    return tuple(tuple(row) for row in rows)


# ---------------------------------------------------------------------------------------------
# IMPASS, Ch. 7: mobility of the contact cases (Modified Grubler-Kutzbach criterion, Eq. 7.3)
# ---------------------------------------------------------------------------------------------
# One row per case: (name, contact_case options, n, g, sum f, v, m, continuous DOF, source).
# n, g, sum f, v and m are as printed, with d = 6 and S^c empty throughout ("text" marks a value
# implied by the text rather than printed). "continuous" is what the text says of the DOF.
# Errata (docs/errata.md): Eq. 7.15 prints "+16+3" for v = 2 (the sum is then 1, not 0);
# S^c of 1-1: parallel & equal is one line, not empty (m is 3 either way). The Fig. 7.18 cases
# are reconstructed (the figure is missing): 1-3, 2-3, 3-3 "parallel & unequal".
CH7_MOBILITY_TABLE: tuple = (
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
