import json

import pytest

import dvrdiff


def test_presets_are_listed_and_resolve():
    names = [p["name"] for p in dvrdiff.presets()]
    assert "levoy" in names and "splatting" in names and "coherent-projection" in names
    for n in names:
        s = dvrdiff.spec(n)
        assert s.preset == n
        assert dvrdiff.spec(s.to_dict()) == s  # dict out and in again: the same spec


def test_overrides_dict_items_and_set():
    s = dvrdiff.spec("levoy", {"image.width": 512, "classification.color_domain": "NAS"})
    assert s["image.width"] == 512 and s.width == 512 and s.height == 256
    assert s["classification.color_domain"] == "NAS"
    assert dvrdiff.spec("levoy", image__width=512, classification__color_domain="NAS") == s
    t = s.set({"image.height": 64})
    assert (t.width, t.height) == (512, 64) and s.height == 256
    with pytest.raises(KeyError):
        s["image.nothing"]


def test_spec_json_is_the_commands(tmp_path, dvrdiff_bin):
    import subprocess
    s = dvrdiff.spec("splatting", {"image.width": 100})
    out = subprocess.run([dvrdiff_bin, "spec", "show", "splatting", "--set", "image.width=100"],
                         check=True, capture_output=True, text=True).stdout
    assert json.loads(out) == s.to_dict()
    path = tmp_path / "s.json"
    path.write_text(s.json())
    assert dvrdiff.spec(str(path)) == s
    assert dvrdiff.spec(path) == s


def test_errors_carry_the_commands_message_and_exit_code():
    with pytest.raises(dvrdiff.SpecError) as e:
        dvrdiff.spec("levoy", {"image.widht": 5})
    assert 'unknown key "widht"; did you mean "width"?' in str(e.value)
    assert e.value.exit_code == 2 and e.value.kind == "spec"
    assert isinstance(e.value, ValueError)
    with pytest.raises(dvrdiff.SpecError, match=r"image.width: -3 \(expected an integer in \[1, 16384\]\)"):
        dvrdiff.spec("levoy", {"image.width": -3})
    with pytest.raises(dvrdiff.Error, match="levy"):
        dvrdiff.spec("levy")
    with pytest.raises(dvrdiff.UsageError, match="expected a JSON value"):
        dvrdiff.spec("levoy", {"image.width": float("nan")})
    with pytest.raises(dvrdiff.UsageError, match="expected a preset name"):
        dvrdiff.spec(42)
