"""A custom control loop around quatasc.controller.Controller.update: the e-stop task's
controller drives a simple simulated servo (first-order lag, velocity limits) to a pose
5 mm off the start along f1's axes, holding the orientation; no contact, zero wrench.
Exits 1 if the tool does not get there. Usage, from the repository root after the build
(build/python/python: the interpreter the module is built for):
    build/python/python examples/python/control_loop.py [SECONDS]"""
import sys

import quatasc  # first: under an interpreter that cannot run it, its error names the one that can

import numpy as np

controller = quatasc.controller.Controller(quatasc.assembly.default_task_file())
h = 0.004                                    # the task's control period [s]
q = controller.initial_q.copy()
qdot = np.zeros(controller.dof)
wrench = np.zeros(6)                         # what a wrist F/T sensor would read

controller.measure(q, wrench)                # first half of a sample: outputs y at q
for name in controller.output_names:         # x, y, z of f1, and the angular outputs
    controller.set_mode(name, "position")
    controller.set_gains(name, 2.0, 0.0)     # K_p = 2/s
controller.set_mode("wz", "free")            # the spin about the button axis is redundant
controller.hold_current()                    # references := current values
target = controller.y[:3] + [0.005, -0.005, 0.005]
for i, name in enumerate(["x", "y", "z"]):
    controller.set_position_reference(name, target[i])

vmax = controller.model.velocity_limits
for k in range(int(float(sys.argv[1]) / h) if len(sys.argv) > 1 else 1000):
    step = controller.update(q, wrench)      # never raises; on failure qdot = 0 (step.fallback)
    if step.fallback:
        print(f"t = {k * h:.3f} s: fallback, QP {step.qp_status}")
    qdot += (np.clip(step.qdot, -vmax, vmax) - qdot) * (h / 0.02)   # servo: 20 ms lag
    q = q + h * qdot
    if k % 250 == 0:
        print(f"t = {k * h:5.2f} s  |y - y_d| = {np.abs(controller.y[:3] - target).max() * 1e3:.3f} mm")

controller.measure(q, wrench)
error = np.abs(controller.y[:3] - target).max()
print(f"final error {error * 1e3:.4f} mm")
sys.exit(0 if error < 1e-4 else 1)
