"""Which region combination: every one (paper section 3.3), or bounded searches with the same optimum.

Enumeration solves eq. (38) once per combination of the thrusters' convex
pieces (2^k for k two-piece thrusters) and keeps the cheapest. Bounded
enumeration skips every combination whose lower bound from the multipliers
of its last solve (``dual_bounds``) cannot beat the best found. Branch and
bound gets the same optimum, often with one QP: a node fixes some
thrusters to a piece and relaxes the others to the convex hull of their
pieces (``HULL``). The relaxation's optimum is a lower bound of every
combination below the node; when each relaxed thruster's setpoint lands in
one of its pieces, that point is feasible for the combination it names and
so is its optimum. Otherwise the search branches on the thruster farthest
outside its pieces, nearest piece first, and prunes nodes whose bound is no
better than the incumbent. With a switching penalty, a node that cannot
contain the previous combination has the penalty in its bound, and a landing
elsewhere is compared with the previous combination solved on its own.

A combination whose QP failed (after the allocator's robust re-solve) may
hold the optimum: such a failure is ``unproven``, and the answer is then not
known to be optimal. Enumeration solves every combination; bounded
enumeration solves one only while its bound could beat the incumbent, and
a later incumbent never costs less than that bound (it comes from a
combination with a bound at least as high), so every failure of either is
unproven. Branch and bound searches below a failed relaxation, so only a
failed leaf (no relaxed thruster) is.
"""
