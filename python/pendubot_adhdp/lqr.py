"""Linear designs on the pendubot through Pendubot.fmu: the linearization at upright from the FMU's
exact directional derivatives (or, as a cross-check, by finite differences of its steps), and
continuous and discrete LQR gains from python-control."""

import numpy as np

from .handle import Fmu

CENTRE = ("q1_0", "dq1_0", "q2_0", "dq2_0")
STATE = ("q1", "dq1", "q2", "dq2")


def _state(inst):
    return np.array(inst.slave.getReal([inst.fmu.vr(n) for n in STATE]))


DERIVATIVES = ("der(q1)", "der(dq1)", "der(q2)", "der(dq2)")


def linearize(plant: Fmu, plant_start=None):
    """Continuous-time A, B at upright from fmi2GetDirectionalDerivative: an instance that starts
    exactly at upright (no spread) with zero torque, and the derivatives of der(x) along each state
    and the torque. Exact (the analytic Jacobian of eq. 21)."""
    start = {"q_spread": 0.0, "dq_spread": 0.0, **(plant_start or {})}
    inst = plant.instance("linearize", **start)
    unknowns = [plant.vr(n) for n in DERIVATIVES]
    knowns = [plant.vr(n) for n in (*STATE, "tau")]
    columns = [inst.slave.getDirectionalDerivative(unknowns, knowns, list(e)) for e in np.eye(5)]
    inst.close()
    J = np.column_stack(columns)
    return J[:, :4], J[:, 4:]


def linearize_by_differences(plant: Fmu, h=1e-5, eps=1e-6, plant_start=None):
    """Continuous-time A, B at upright from the FMU: the time derivative from one tiny step,
    (x(h) - x0) / h = f + O(h), extrapolated to h -> 0 from steps h and h/2 (Richardson); central
    differences in each state (instances started exactly at +-eps e_j) and in tau (one saved FMU
    state at upright, restored for each torque)."""
    base = {"q_spread": 0.0, "dq_spread": 0.0, "reset_on_failure": False, **(plant_start or {})}

    def derivative(step):
        return 2.0 * step(h / 2) - step(h)

    def f_at(j, sign):
        start = dict(base)
        start[CENTRE[j]] = sign * eps

        def step(dt):
            inst = plant.instance("linearize", **start)
            x0 = _state(inst)
            inst.step(dt)
            x1 = _state(inst)
            inst.close()
            return (x1 - x0) / dt

        return derivative(step)

    A = np.column_stack([(f_at(j, 1) - f_at(j, -1)) / (2 * eps) for j in range(4)])
    inst = plant.instance("linearize", **base)
    saved = inst.slave.getFMUstate()
    tau = inst.fmu.vr("tau")

    def f_tau(u):
        def step(dt):
            inst.slave.setFMUstate(saved)
            inst.time = 0.0
            inst.slave.setReal([tau], [u])
            x0 = _state(inst)
            inst.step(dt)
            return (_state(inst) - x0) / dt

        return derivative(step)

    B = (f_tau(eps) - f_tau(-eps)) / (2 * eps)
    inst.slave.freeFMUstate(saved)
    inst.close()
    return A, B.reshape(4, 1)


def designs(A, B, Q, R, h=0.01):
    """The continuous LQR gain (control.lqr on A, B) and the discrete one (control.dlqr on the ZOH
    discretization at h), with the discrete model."""
    import control

    K_c, _, _ = control.lqr(A, B, Q, R)
    sys_d = control.c2d(control.ss(A, B, np.eye(4), np.zeros((4, 1))), h, method="zoh")
    K_d, _, _ = control.dlqr(sys_d.A, sys_d.B, Q, R)
    return np.asarray(K_c).ravel(), np.asarray(K_d).ravel(), sys_d
