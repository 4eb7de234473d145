"""Run by the installed environment's interpreter with no PYTHONPATH (tests/install):
`import cdcr` finds the package in that interpreter's site directory under PREFIX, its
__version__ is the project's and the installed `cdcr --version` says the same, and the
module computes: the mass matrix of the paper's robot at rest has M22 = m l^2/36 + I_x/4.

    PREFIX/bin/python3 installed_python.py PREFIX VERSION
"""
import os
import subprocess
import sys

prefix, version = os.path.realpath(sys.argv[1]), sys.argv[2]
assert "PYTHONPATH" not in os.environ, "the test must run without PYTHONPATH"

import cdcr  # noqa: E402

where = os.path.realpath(cdcr.__file__)
assert where.startswith(prefix + os.sep), f"cdcr imported from {where}, not from the installed {prefix}"
assert cdcr.__version__ == version, f"cdcr.__version__ is {cdcr.__version__}, the project's version {version}"
cli = subprocess.run([os.path.join(prefix, "bin", "cdcr"), "--version"], capture_output=True, text=True, check=True)
assert cli.stdout.strip() == f"cdcr {version}", f"installed cdcr --version: {cli.stdout!r}"

robot = cdcr.preset("dcm-cdcr")
M, c, K = cdcr.compute_all(robot, [0.0, 0.0], [0.0, 0.0])
m2 = robot.modules[1]
expected = m2.mass * m2.length ** 2 / 36 + m2.inertia[0] / 4
assert abs(M[1, 1] - expected) <= 1e-14 * expected, f"M22 = {M[1, 1]!r}, expected {expected!r}"
assert all(abs(v) == 0.0 for v in list(c) + list(K)), f"c = {c}, K = {K} at rest, upright"
print(f"installed cdcr {cdcr.__version__} from {os.path.dirname(where)}: M22 = {M[1, 1]:.12g} kg m^2")
