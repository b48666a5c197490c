"""The warm-up's length scaling is generic: a module is scaled by its type's own lengths
(config_keys in m), not by the keys L, l of the 2-UPS/PS+RPS type."""
import shrm.modules as modules
from shrm.warmup import WARMUP_CONFIG, _scaled
from tilter import Tilter


def test_a_module_is_scaled_by_its_own_length_keys(monkeypatch):
    monkeypatch.setitem(modules.MODULE_TYPES, Tilter.type_name, Tilter)
    cfg = dict(WARMUP_CONFIG, modules=[{"type": Tilter.type_name, "c": 0.5, "legs": [1.0, 1.1, 1.2],
                                        "rates": [0.5, 0.5, 0.5]}])
    m = _scaled(cfg, 0.5)["modules"][0]
    assert m["c"] == 0.25 and m["legs"] == [0.5, 0.55, 0.6] and "L" not in m


def test_the_default_warm_up_is_scaled_as_before():
    m, src = _scaled(WARMUP_CONFIG, 2.0)["modules"][0], WARMUP_CONFIG["modules"][0]
    assert (m["L"], m["l"], m["legs"]) == (src["L"] * 2.0, src["l"] * 2.0, [r * 2.0 for r in src["legs"]])
