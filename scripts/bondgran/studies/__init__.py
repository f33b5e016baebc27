"""Studies built on the tests: the crush on ensembles and its variants, the calibration to
targets and what the model can reach, the uniaxial test's rate ladder, accuracy and stability of
the time step (with the bonded dimer), and the reference scene's results."""
