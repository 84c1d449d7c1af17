"""The package as a whole: import cost and public names."""

import subprocess
import sys

import rhtn


def test_import_rhtn_does_not_pull_in_heavy_dependencies():
    heavy = ["numpy", "matplotlib", "PIL", "ray", "gymnasium", "pettingzoo", "selenium"]
    code = f"import rhtn, sys; print([m for m in {heavy!r} if m in sys.modules])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_public_names_are_importable_from_the_top():
    for name in rhtn.__all__:
        assert getattr(rhtn, name) is not None
