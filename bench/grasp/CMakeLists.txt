# Grasp grading and grade look-up benchmarks.
