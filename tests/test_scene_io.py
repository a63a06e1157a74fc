"""Scene <-> dict <-> TOML: round trips, unknown keys, range errors, and genericity over new fields."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from twophase.errors import InputError
from twophase.scene import Block, Boundaries, Domain, Scene, TimeControl, Wall
from solids.material import GranularMaterial
from fluid.material import FluidMaterial
from twophase.scene_io import (dict_to_toml, dump_scene_toml, flatten, from_dict, load_scene,
                               parse_toml, scene_from_dict, scene_from_toml, scene_to_dict, to_dict)


def full_scene(**kw) -> Scene:
    base = dict(
        name="passive \"wall\" test",
        phases=("solids", "fluid"),
        domain=Domain(2.0, 0.6, 0.02),
        gravity=(0.0, -9.81),
        solids=GranularMaterial(density=3000.0, phi_deg=31.0, C=0.5 * 3000 * 9.81, n_rule="mfix"),
        fluid=FluidMaterial(1000.0, 1.0e-3),
        boundaries=Boundaries(
            left=Wall("friction", 19.2, velocity=((0.0, 2.7e-4, 0.0), (1.0, 2.7e-4, 0.0))),
            bottom=Wall("no-slip", apertures=((0.2, 0.3), (1.1, 1.25)))),
        blocks=(Block(0.0, 2.0, 0.0, 0.5, 0.53), Block(0.5, 1.0, 0.5, 0.6, 0.4, (0.1, -0.2))),
        particles_per_cell=3,
        time=TimeControl(end_time=2.5, dt=1e-4, cfl=0.4, output_interval=0.05, checkpoint_interval=0.5, seed=7),
    )
    base.update(kw)
    return Scene(**base)


def test_dict_round_trip():
    s = full_scene()
    d = scene_to_dict(s)
    assert d["blocks"][1]["velocity"] == [0.1, -0.2]
    assert d["boundaries"]["left"]["velocity"][1] == [1.0, 2.7e-4, 0.0]
    assert scene_from_dict(d) == s


def test_toml_round_trip_is_exact(tmp_path):
    s = full_scene()
    path = tmp_path / "scene.toml"
    text = dump_scene_toml(s, path)
    assert "[[blocks]]" in text and "[boundaries.left]" in text
    back = load_scene(path)
    assert back == s
    assert dump_scene_toml(back) == text


def test_optional_material_absent_means_none():
    s = Scene(name="dry", phases=("solids",), solids=GranularMaterial())
    d = scene_to_dict(s)
    assert "fluid" not in d
    assert scene_from_dict(d).fluid is None


def test_missing_keys_take_defaults():
    s = scene_from_toml('phases = ["solids"]\n[solids]\nphi_deg = 25\n')
    assert s.solids == GranularMaterial(phi_deg=25.0)
    assert s.domain == Domain() and s.time == TimeControl() and s.blocks == ()


@pytest.mark.parametrize("text, named", [
    ('[solids]\nphii_deg = 3', "'solids.phii_deg'"),
    ('[boundaries.left]\nkindd = "no-slip"', "'boundaries.left.kindd'"),
    ('[[blocks]]\nnu = 0.5\n[[blocks]]\nx2 = 1', "'blocks[1].x2'"),
    ('colour = "red"', "'colour'"),
    ('[tme]\ndt = 1', "'tme'"),
])
def test_unknown_key_names_the_dotted_key_and_valid_keys(text, named):
    with pytest.raises(InputError) as err:
        scene_from_toml(text)
    msg = str(err.value)
    assert named in msg and "valid keys" in msg and "\n" not in msg


def test_unknown_key_lists_the_valid_keys():
    with pytest.raises(InputError, match="density, phi_deg, stress_model"):
        scene_from_toml('[solids]\nphi = 30')


@pytest.mark.parametrize("text, named", [
    ('phases = ["solids"]\n[solids]\nphi_deg = 95', "solids.phi_deg = 95"),
    ('[domain]\ndx = -1', "domain.dx"),
    ('[time]\nend_time = 0', "time.end_time"),
    ('[boundaries.top]\nkind = "sticky"', "boundaries.top: wall.kind"),
    ('[[blocks]]\nnu = 0.5\n[[blocks]]\nnu = 1.5', "blocks[1]: block.nu = 1.5"),
    ('[domain]\ndx = "fine"', "domain.dx must be a number"),
    ('[time]\nseed = 1.5', "time.seed"),
    ('particles_per_cell = 9\n[solids]', "particles_per_cell = 9"),
    ('gravity = 9.81', "gravity must be an array"),
])
def test_bad_values_are_refused_naming_the_parameter(text, named):
    with pytest.raises(InputError) as err:
        scene_from_toml(text)
    assert named in str(err.value)


def test_toml_syntax_error_is_one_line(tmp_path):
    p = tmp_path / "broken.toml"
    p.write_text("[domain\ndx = 1\n")
    with pytest.raises(InputError) as err:
        load_scene(p)
    assert str(p) in str(err.value) and "\n" not in str(err.value)


def test_missing_file():
    with pytest.raises(InputError, match="no such file"):
        load_scene("/nonexistent/scene.toml")


def test_flatten_uses_dotted_keys():
    flat = flatten(scene_to_dict(full_scene()))
    assert flat["domain.dx"] == 0.02
    assert flat["blocks[1].nu"] == 0.4
    assert flat["boundaries.left.friction_deg"] == 19.2
    assert flat["time.seed"] == 7


# --- genericity: a class the loader has never seen --------------------------------------------
@dataclass(frozen=True)
class Hopper:
    width: float = 0.1
    label: str = "h"


@dataclass(frozen=True)
class FutureScene:
    count: int = 1
    flag: bool = False
    main: Hopper = field(default_factory=Hopper)
    spare: Hopper | None = None
    hoppers: tuple[Hopper, ...] = ()
    pair: tuple[float, int] = (0.0, 0)
    rows: tuple = ()


def test_loader_is_generic_over_new_fields():
    obj = FutureScene(3, True, Hopper(0.2, "a"), Hopper(), (Hopper(0.3), Hopper(0.4, "z")), (1.5, 2),
                      ((1.0, 2.0), (3.0, 4.0)))
    d = to_dict(obj)
    assert from_dict(FutureScene, d) == obj
    assert from_dict(FutureScene, parse_toml(dict_to_toml(d))) == obj
    with pytest.raises(InputError, match="'hoppers\\[1\\].depth'"):
        from_dict(FutureScene, {"hoppers": [{}, {"depth": 1}]})
    with pytest.raises(InputError, match="count must be a whole number"):
        from_dict(FutureScene, {"count": "x"})


# --- property: any valid material survives the TOML round trip exactly -------------------------
@settings(max_examples=40, deadline=None)
@given(phi=st.floats(0.5, 89.5), density=st.floats(1.0, 1e4), n=st.floats(1.01, 20.0),
       delta=st.floats(0.0, 89.0), vx=st.floats(-1e3, 1e3, allow_subnormal=False), seed=st.integers(0, 2**31),
       name=st.text(max_size=12))
def test_property_toml_round_trip(phi, density, n, delta, vx, seed, name):
    s = Scene(name=name, phases=("solids",), solids=GranularMaterial(density, phi, n=n),
              boundaries=Boundaries(left=Wall("friction", delta, velocity=((0.0, vx, 0.0),))),
              time=TimeControl(seed=seed))
    assert scene_from_toml(dump_scene_toml(s)) == s
    assert dataclasses.asdict(scene_from_toml(dump_scene_toml(s))) == dataclasses.asdict(s)
