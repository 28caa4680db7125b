"""install.consumer's Python half: the package installed under a prefix imports from there
and works. Usage: check_python_package.py SITE_DIR URDF (SITE_DIR is on PYTHONPATH)."""
import sys

import numpy as np

import quatasc

site, urdf = sys.argv[1], sys.argv[2]
assert quatasc.__file__.startswith(site + "/quatasc/"), f"imported {quatasc.__file__}, not the installed package"
model = quatasc.robot.load_urdf(urdf, "base_link", "tool0")
X = quatasc.robot.forward_kinematics(model, np.zeros(6))
assert np.allclose(X[:3, 3], [0.515, 0.0, 0.712], atol=1e-12), X
print(f"installed quatasc {quatasc.__version__} at {quatasc.__file__}: tool0 at q = 0: {X[:3, 3]} m")
