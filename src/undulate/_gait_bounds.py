"""Default bounds and stopping rules of the gait optimiser, shared by the library
(:mod:`undulate.solver.gait_optimization`) and the ``optimize`` command's options. Plain
numbers with no imports, so that building the command line (``undulate --help``) loads
no numerical module."""

#: A/lambda of the sinusoid.
AMPLITUDE_BOUNDS = (0.01, 0.5)
#: Waves on the body (wavelengths along x per body length) of the sinusoid.
WAVES_BOUNDS = (0.5, 3.0)
#: The sawtooth's angle theta (rad).
ANGLE_BOUNDS = (0.05, 1.4)
#: The Fourier coefficients' bound C (rad): -C <= a_n, b_n <= C.
COEFFICIENT_BOUND = 1.0
#: L-BFGS-B iterations per run.
MAX_ITERATIONS = 100
#: L-BFGS-B's projected-gradient tolerance (on the dimensionless objective).
TOLERANCE = 1e-10
