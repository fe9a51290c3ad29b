"""Crocoddyl's BoxFDDP on the problem box-DDP solved (issue 26): the paper's PUMA-560 task on
2000 knots of 1 ms, paper Q and R, terminal weight Qf, the torque limits, one cold solve from
the disturbed start. Reads the JSON of `cargo run --release -p dualtrack-ocp --example
crocoddyl_problem -- problem.json`; prints solve time, iterations and final cost of both, and
the cost of each solution evaluated in Crocoddyl's model (the same cost and Euler step).

Usage: python compare.py problem.json [repeats]   (see README.md for the environment)
"""
import json
import sys
import time

import crocoddyl
import numpy as np
import pinocchio as pin

URDF = "crates/puma560/urdf/puma560.urdf"


def main():
    prob = json.load(open(sys.argv[1]))
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    n, dt = prob["n"], prob["dt"]
    model = pin.buildModelFromUrdf(URDF)
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    model.armature = np.array(prob["armature"])
    data = model.createData()
    # The same dynamics: Pinocchio's ABA against our forward dynamics at four points.
    worst = 0.0
    for c in prob["checks"]:
        x, u = np.array(c["x"]), np.array(c["u"])
        a = pin.aba(model, data, x[:6], x[6:], u)
        worst = max(worst, np.max(np.abs(a - np.array(c["a"]))) / max(1.0, np.max(np.abs(a))))
    print(f"model check: max relative difference of qdd {worst:.2e}")
    assert worst < 1e-9, "Pinocchio's model is not ours"

    nx = 12
    state = crocoddyl.StateMultibody(model)
    actuation = crocoddyl.ActuationModelFull(state)
    xr = np.array(prob["x_ref"]).reshape(n + 1, nx)
    ur = np.array(prob["u_ref"]).reshape(n, 6)
    wq, wr, wf = (np.array(prob[k]) for k in ("q_diag", "r_diag", "qf_diag"))
    lim = np.array(prob["limits"])
    running = []
    for k in range(n):
        costs = crocoddyl.CostModelSum(state, 6)
        costs.addCost("x", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(wq),
            crocoddyl.ResidualModelState(state, xr[k], 6)), 1.0)
        costs.addCost("u", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(wr),
            crocoddyl.ResidualModelControl(state, ur[k])), 1.0)
        dam = crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs)
        iam = crocoddyl.IntegratedActionModelEuler(dam, dt)
        iam.u_lb, iam.u_ub = -lim, lim
        running.append(iam)
    tcosts = crocoddyl.CostModelSum(state, 6)
    tcosts.addCost("x", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuad(wf),
        crocoddyl.ResidualModelState(state, xr[n], 6)), 1.0)
    terminal = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, tcosts), 0.0)
    x0 = np.array(prob["x0"])
    problem = crocoddyl.ShootingProblem(x0, running, terminal)

    def cost_of(us):
        xs = problem.rollout([np.array(u) for u in us])
        return problem.calc(xs, [np.array(u) for u in us])

    us0 = [u.copy() for u in ur]
    starts = {
        "rollout of u_ref (as box-DDP)": (problem.rollout(us0), True),
        "x_ref, infeasible (FDDP's own)": ([x0] + [x.copy() for x in xr[1:]], False),
    }
    for label, (xs0, feasible) in starts.items():
        times, solver = [], None
        for _ in range(repeats):
            solver = crocoddyl.SolverBoxFDDP(problem)
            solver.th_stop = 1e-9
            t = time.perf_counter()
            solver.solve([x.copy() for x in xs0], [u.copy() for u in us0], 200, feasible)
            times.append(time.perf_counter() - t)
        print(f"BoxFDDP from {label}: median {1e3 * np.median(times):.1f} ms, min "
              f"{1e3 * min(times):.1f} ms over {repeats}, {solver.iter} iterations, cost "
              f"{solver.cost:.6f}, rolled-out cost {cost_of(solver.us):.6f}")
    ours = prob["ours"]
    print(f"box-DDP (dualtrack-ocp): {1e3 * ours['seconds']:.1f} ms (one run; criterion: "
          f"BENCHMARKS.md), {ours['iterations']} iterations, cost {ours['cost']:.6f}, its controls "
          f"in Crocoddyl's model {cost_of(np.array(ours['us']).reshape(n, 6)):.6f}")


if __name__ == "__main__":
    main()
