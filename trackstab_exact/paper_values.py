"""Every value the paper quotes, in one table (section of the paper, value, digits).

The tests compare each of these with what the code computes (``tests/reference_values.py``
re-exports this module).  The package itself uses them only as the *settings* of the paper's
figures (α, κc, damping, windows) and to annotate plots with "paper" marks — never as answers.
"""

from fractions import Fraction

# Sec. 5.2: the track's single resonance (p, α_cr).
TRACK_RESONANCE = {"p": 1.456, "alpha": 0.983, "decimals": 3}

# Table 3: resonances (α, kind, branch label as printed) per case; 3 printed decimals.
TABLE3_RESONANCES = {
    "case1": [(0.151, "CV"), (0.152, "FCV"), (0.627, "CV"), (0.851, "FCV"), (4.244, "CV")],
    "case2": [(2.388, "CV")],
    "case3": [(0.445, "CV"), (0.745, "FCV"), (0.750, "CV")],
    "case4": [(0.437, "CV"), (0.442, "FCV"), (0.456, "CV")],
}

# Table 3: the labels as printed (CV subscript = dispersion branch ϖ_k, Sec. 3.4), in α order.
TABLE3_LABELS = {
    "case1": ["CV1", "FCV", "CV2", "FCV", "CV3"],
    "case2": ["CV3"],
    "case3": ["CV2", "FCV", "CV3"],
    "case4": ["CV2", "FCV", "CV3"],
}

# Table 3 / Sec. 5.3: pseudocritical velocities and the extremes they are based on.
TABLE3_PCV = {
    "case2": {"PCV1": 0.149, "PCV1_active_point": 0.148, "PCV2": 0.599, "PCV2_active_point": 0.581},
    "case3": {"PCV1": 0.404},
    "case4": {"PCV1_range": (0.2932, 0.3291), "extremes": (0.3037, 0.3291, 0.3288, 0.2932)},
}

# Sec. 5.5 / Fig. 20: Case 3, ηp = ηb = ηf = 0.01, ηM = 60.
CASE3_STABILITY = {"damping": Fraction(1, 100), "eta_M": 60, "stable": Fraction(46369, 100000),
                   "unstable": Fraction(46370, 100000)}

# Sec. 5.5 / Fig. 22: Case 4, ηp = ηb = ηf = 1e-6, ηM = 60: the exact stability limit.
CASE4_LIMIT = {"damping": Fraction(1, 10**6), "eta_M": 60, "stable": Fraction(4517, 10000),
               "unstable": Fraction(4518, 10000), "alpha": "0.451710491628607"}

# Sec. 5.4 / Figs. 18-19: number of instability branches (closed ones) the paper shows.
LOW_DAMPING_BRANCHES = {
    "case3": {"1e-4": (6, 1), "1e-5": (6, 1), "1e-10": (7, 1)},
    "case4": {"1e-4": (5, 0), "1e-6": (6, 1), "1e-10": (6, 1)},
}

# Fig. 21: Case 3 at α = 0.46369, contact springs; RMS difference GFM vs SAM.
FIG21 = {"alpha": Fraction(46369, 100000), "kappa_c_unstable": "94.25049",
         "kappa_c_stable": "9425.049", "dtau_green": "0.0258", "rms_percent": 0.44,
         "a": "1e-4", "dq": "5e-5", "q_max": "2.5", "paper_seconds_green": 7850,
         "paper_seconds_sam": 947}

# Fig. 22: Case 4, η = 1e-6, ηM = 60, α = 0.4517 / 0.4518 with κc = 375 and 23,563.
FIG22 = {"alphas": ("0.4517", "0.4518"), "kappa_c": ("375", "23563")}
