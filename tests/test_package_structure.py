"""The design card's dependency direction: cases -> coupling -> solids, fluid -> twophase, and a
kernel that knows no physics by name."""
from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROJECT = ("twophase", "solids", "fluid", "coupling", "cases")
MAY_IMPORT = {"twophase": set(), "solids": {"twophase"}, "fluid": {"twophase"},
              "coupling": {"twophase", "solids", "fluid"}}


def project_imports(package: str) -> dict:
    """{module file: set of the project's packages it imports}, imports inside functions included."""
    found = {}
    for path in (ROOT / package).glob("*.py"):
        names = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names.add(node.module.split(".")[0])
        found[path.name] = (names & set(PROJECT)) - {package}
    return found


@pytest.mark.parametrize("package", sorted(MAY_IMPORT))
def test_a_package_imports_only_the_packages_below_it(package):
    for module, names in project_imports(package).items():
        assert names <= MAY_IMPORT[package], f"{package}/{module} imports {sorted(names - MAY_IMPORT[package])}"


def test_the_kernel_names_no_stress_model():
    from solids.material import N_RULES, STRESS_MODELS
    for path in (ROOT / "twophase").glob("*.py"):
        text = path.read_text()
        for word in STRESS_MODELS + N_RULES:
            assert f'"{word}"' not in text, f"twophase/{path.name} names {word!r}"


def test_a_scene_file_finds_each_phase_material_through_its_package():
    """The kernel alone reads a [solids] and a [fluid] table into the classes the two packages
    register (their entry points), and refuses a bad value through them."""
    code = (
        "import sys\n"
        "from twophase.scene_io import scene_from_toml\n"
        "s = scene_from_toml('phases = [\"solids\", \"fluid\"]\\n[solids]\\nphi_deg = 25.0\\n[fluid]\\nviscosity = 0.002\\n')\n"
        "print(type(s.solids).__module__, s.solids.phi_deg, type(s.fluid).__module__, s.fluid.viscosity)\n"
        "try:\n"
        "    scene_from_toml('[solids]\\nstress_model = \"elastic\"\\n')\n"
        "except ValueError as err:\n"
        "    print(err)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    first, second = out.stdout.strip().splitlines()
    assert first == "solids.material 25.0 fluid.material 0.002"
    assert "solids.stress_model = 'elastic' is not valid" in second and "critical-state" in second



@pytest.mark.parametrize("case, settings, phases, absent, absent_parts", [
    ("taylor_green", {"n_cells": 8}, ["fluid"], ("solids", "coupling"), ("particles",)),
    ("passive_earth_pressure", {"dx": 0.1}, ["solids"], ("fluid", "coupling", "pyamg"), ("pressure_solver", "u_fluid")),
])
def test_a_scene_builds_only_its_phases(case, settings, phases, absent, absent_parts):
    """A case run for a few steps imports nothing of the phases it does not name: a fluid-only
    scene makes no particles, a dry one allocates no fluid field and solves no pressure equation
    (pyamg is not even imported)."""
    code = (
        "import sys, json\n"
        f"import cases.{case} as c\n"
        "from cases.settings import resolve\n"
        f"scene, model = c.build(resolve(c.SETTINGS, {settings!r}))\n"
        "for _ in range(3):\n"
        "    model.advance(model.stable_dt())\n"
        f"print(json.dumps({{'modules': sorted(m for m in sys.modules if m.split('.')[0] in {absent!r}),\n"
        "                  'phases': list(scene.phases),\n"
        f"                  'parts': sorted(a for a in vars(model) if a in {absent_parts!r})}}))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    report = json.loads(out.stdout.strip().splitlines()[-1])
    assert report == {"modules": [], "phases": phases, "parts": []}
