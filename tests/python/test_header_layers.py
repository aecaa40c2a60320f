"""The C++ headers are grouped by layer (cpp/include/natmotion/natmotion.hpp says which): a header includes
only headers of its own layer or of lower ones, so that the real-time step (control/) never depends on the
offline plant (sim/)."""

import re
from pathlib import Path

import pytest

INCLUDE = Path(__file__).resolve().parents[2] / "cpp" / "include" / "natmotion"
LAYERS = ("math", "model", "algorithm", "control", "sim")


def headers():
    return sorted(p for p in INCLUDE.rglob("*.hpp") if p.parent != INCLUDE)


def test_every_header_is_in_a_layer_and_the_umbrella_includes_them():
    umbrella = (INCLUDE / "natmotion.hpp").read_text()
    assert {p.parent.name for p in headers()} == set(LAYERS)
    assert [p for p in INCLUDE.glob("*.hpp")] == [INCLUDE / "natmotion.hpp"]
    public = [p for p in headers() if p.name != "spatial_inertia.hpp"]  # an implementation detail of Data
    for path in public:
        assert f'"natmotion/{path.parent.name}/{path.name}"' in umbrella, path.name


@pytest.mark.parametrize("path", headers(), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_a_header_includes_no_higher_layer(path):
    own = LAYERS.index(path.parent.name)
    for layer in re.findall(r'#include "natmotion/([a-z]+)/', path.read_text()):
        assert LAYERS.index(layer) <= own, f"{path.parent.name}/{path.name} includes a {layer}/ header"
