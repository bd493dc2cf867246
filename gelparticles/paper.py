"""Numbers quoted from the paper ("Double-peaked impact force of very soft gel balls") that the
package compares against, in one place. (Table I's gels are in gelparticles.materials; the affine
model's V*/Vc = 0.65 and alpha* = 0.497 are computed by gelparticles.reduced.critical_state.)"""

#: V/Vc range over which the experiments see the single-to-double-peak crossover (a shoulder)
EXPERIMENT_CROSSOVER_ND = (0.66, 0.82)
#: V/Vc from which the experiments show a distinct second peak
EXPERIMENT_SECOND_PEAK_ND = 0.88
#: V/Vc at which F(t) separates into two hills with F near zero between them (Fig. 2(d))
EXPERIMENT_TWO_HILLS_ND = 2.56
#: the shipped scenes of the four panels of Fig. 2 (in scenes/), each at the panel's V/Vc
FIG2_SCENES = ("fig2a_A10B30_2.0ms", "fig2b_A10B15_5.0ms", "fig2c_A10B4_3.0ms", "fig2d_A6B6_6.0ms")
