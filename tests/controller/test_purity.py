"""The controller is pure: importing it pulls in neither PyBullet, pinocchio nor the CLI."""

import subprocess
import sys


def test_controller_imports_no_simulator_or_cli():
    code = (
        "import sys, cobotgear_cli.controller as c; "
        "bad = [m for m in ('pybullet', 'typer', 'pinocchio', 'cobotgear_cli.cli', "
        "'cobotgear_cli.sim', 'matplotlib') if m in sys.modules]; "
        "print(bad); sys.exit(1 if bad else 0)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_python_dash_m_version():
    r = subprocess.run(
        [sys.executable, "-m", "cobotgear_cli", "--version"], capture_output=True, text=True
    )
    assert r.returncode == 0 and r.stdout.startswith("cobotgear ")
