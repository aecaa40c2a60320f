"""The paper's numbers that natmotion's results are read against (Petersen, Bowyer, Rodriguez y Baena,
IEEE T-RO 2015; restated in docs/method.md), in one place: the report and the benchmarks read them here.
Standard library only."""

PAPER = {
    # the workspace study (Fig. 2): mean (std) reduction from the local maximum to the local minimum posture [%]
    "mass_reduction_pct": (44.23, 20.97),
    "friction_reduction_pct": (41.44, 21.93),
    # Fig. 6: the friction measure's change under model uncertainty
    "friction_uncertainty": {"worst": 5.298, "mean": 0.0631, "std": 0.361},
    # Fig. 5b: the local and global friction optima and the mass optimum along joint 3 [rad]
    "sweep": {"friction_local": 0.4557, "friction_global": -0.8445, "mass": -0.8599},
    "step_worst_case_us": 800.0,  # V-A: worst case 0.8 ms per 1 ms step (i7-3770, Xenomai)
}
