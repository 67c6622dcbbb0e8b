"""The IK's numerical tolerances, one name each (the solver's own are in afford/ik/qp.py)."""

NORM_FLOOR = 1e-12  # a norm below this is zero: divisions by a norm use max(norm, NORM_FLOOR)
ROW_NORM2_FLOOR = NORM_FLOOR * NORM_FLOOR  # the same floor on a squared row norm |A_i|²
PARALLEL_SIN = 1e-9  # [1] sin of the angle below which the QP's two axes count as (anti)parallel
LOG_SMALL_SIN = 1e-6  # [1] below this sin θ, rotation_log uses its θ ≈ 0 or θ ≈ π branch
ORTHONORMAL_TOL = 1e-9  # [1] max |RᵀR - I| of a matrix used as a rotation without re-projection
HINT_PARALLEL = 1e-6  # [1] |x_hint ⊥ z| below this: the hint is parallel to the axis
ACTIVE_BOUND_TOL = 1e-12  # [rad] a step this close to its box counts as at the bound (diagnostics)
FALLBACK_DAMPING = 1e-4  # [m²] damping of the least-squares step used when a QP answer fails
LM_DAMPING_FLOOR = 1e-9  # [1/rad²] keeps the Gauss-Newton Hessian positive definite at e = 0
