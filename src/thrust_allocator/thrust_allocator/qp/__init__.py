"""The allocation QP of eq. (38): its standard form, its solvers and its dual bounds."""
