"""Case-file validation: every mistake stops the run before compiling, with one clear line."""

import subprocess
import sys

import pytest
import yaml

from conftest import CONFIGS, ROOT
from taichi_sph.setup.config import ConfigError, load_case, markdown_reference, resolve


def base():
    return {"fluid": [{"box": [0, 0, 1, 1]}]}


@pytest.mark.parametrize(
    "raw, words",
    [
        ({"scheme": {"cfll": 1.0}}, ["scheme.cfll", "unknown key", "cfl"]),
        ({"scheme": {"cfl": 3.0}}, ["scheme.cfl", "3.0", "<= 2"]),
        ({"scheme": {"tic": "yes"}}, ["scheme.tic", "true or false"]),
        ({"case": {"end_time": -1}}, ["case.end_time", "> 0"]),
        ({"runtime": {"arch": "tpu"}}, ["runtime.arch", "one of cpu, cuda, vulkan, auto"]),
        ({"physics": {"gravity": [0, -9.81, 0]}}, ["physics.gravity", "2 numbers"]),
        ({"walls": [{"type": "tank"}]}, ["walls[0].box", "required"]),
        ({"walls": [{"type": "box", "box": [0, 0, 1, 1]}]}, ["walls[0].type", "tank"]),
        (
            {
                "walls": [
                    {"type": "rectangle", "box": [-1, 0, 0, 1], "motion": {"type": "wavemaker"}}
                ]
            },
            ["wavemaker.source", "walls[0]", "file, regular or focused"],
        ),
        ({"wavemaker": {"source": "file"}}, ["wavemaker.file", "required"]),
        (
            {"wavemaker": {"source": "regular", "regular": {"period": 0}}},
            ["wavemaker.regular.period", "> 0"],
        ),
        ({"wavemaker": {"focused": {"spectrum": "pm"}}}, ["wavemaker.focused.spectrum", "jonswap"]),
        ({"wavemaker": {"focused": {"f_min": 1.2}}}, ["wavemaker.focused.f_min", "below"]),
        ({"absorbers": [{"box": [0, 0, 1, 1], "ramp": "x"}]}, ["absorbers[0].ramp", "+x"]),
        (
            {"probes": {"gauges": [{"name": "G", "x": 1}, {"name": "G", "x": 2}]}},
            ["probes.gauges", "unique"],
        ),
        (
            {"probes": {"velocity": [{"name": "V", "position": [1]}]}},
            ["probes.velocity[0].position", "2 numbers"],
        ),
        ({"scheme": {"shifting": "sometimes"}}, ["scheme.shifting", "true, false or auto"]),
    ],
)
def test_mistakes_name_key_value_and_allowed(raw, words):
    cfg = base()
    cfg.update(raw)
    with pytest.raises(ConfigError) as err:
        resolve(cfg)
    msg = str(err.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_shifting_auto_follows_tic_and_validation_leaves_the_value_alone():
    from taichi_sph.setup.case import shifting_on

    assert resolve(base())["scheme"]["shifting"] == "auto"  # derived in the case, not rewritten
    assert shifting_on(resolve(base())["scheme"]) is True
    assert shifting_on(resolve(base(), ["scheme.tic=false"])["scheme"]) is False
    assert shifting_on(resolve(base(), ["scheme.tic=false", "scheme.shifting=true"])["scheme"])


def test_defaults_and_dotted_overrides():
    cfg = resolve(base(), ["scheme.tic=false", "fluid.0.box=[0, 0, 2, 1]"])
    assert cfg["scheme"]["tic"] is False
    assert cfg["fluid"][0]["box"] == [0.0, 0.0, 2.0, 1.0]
    assert cfg["scheme"]["delta"] == 0.1 and cfg["scheme"]["alpha"] == 0.02


def test_every_shipped_case_is_valid():
    for path in sorted(CONFIGS.glob("*.yaml")):
        load_case(path)


def test_reference_table_lists_every_key():
    table = markdown_reference()
    for key in (
        "scheme.tic",
        "walls[].motion.amplitude",
        "probes.pressure[].segment",
        "runtime.precision",
        "output.checkpoint_interval",
    ):
        assert f"| {key} |" in table
    assert (ROOT / "docs/config.md").read_text().count("|") >= table.count("|") - 2, (
        "docs/config.md is stale: python -m taichi_sph.setup.config > docs/config.md"
    )


def test_cli_reports_a_mistake_in_one_line_with_exit_2(tmp_path):
    case = tmp_path / "bad.yaml"
    case.write_text(yaml.safe_dump({"fluid": [{"box": [0, 0, 1, 1]}], "scheme": {"delta": "x"}}))
    res = subprocess.run(
        [sys.executable, "-m", "taichi_sph.simulate", str(case)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert res.returncode == 2
    assert "Traceback" not in res.stderr
    assert "scheme.delta = 'x': must be a number" in res.stderr


def test_backend_from_the_environment_is_checked_and_the_flag_wins(monkeypatch):
    from taichi_sph.simulate import parse_args, resolved_config

    case = str(CONFIGS / "hydrostatic.yaml")
    monkeypatch.setenv("TAICHI_SPH_ARCH", "tpu")
    with pytest.raises(ConfigError, match="TAICHI_SPH_ARCH = 'tpu': must be one of cpu, cuda"):
        resolved_config(parse_args([case]))
    monkeypatch.setenv("TAICHI_SPH_ARCH", "vulkan")
    assert resolved_config(parse_args([case]))["runtime"]["arch"] == "vulkan"
    assert resolved_config(parse_args([case, "--arch", "cpu"]))["runtime"]["arch"] == "cpu"
    monkeypatch.delenv("TAICHI_SPH_ARCH")
    assert resolved_config(parse_args([case]))["runtime"]["arch"] == "cpu"


def test_extends_merges_mappings_replaces_lists_and_keeps_parent_paths(tmp_path):
    child = tmp_path / "child.yaml"
    child.write_text(
        f"extends: {CONFIGS / 'focused_h065.yaml'}\ncase: {{name: child}}\n"
        "probes:\n  gauges: [{name: G, x: 1.0}]\n"
    )
    cfg = load_case(child)
    parent = load_case(CONFIGS / "focused_h065.yaml")
    assert cfg["case"]["name"] == "child"
    assert cfg["case"]["end_time"] == parent["case"]["end_time"]  # merged
    assert [g["name"] for g in cfg["probes"]["gauges"]] == ["G"]  # list replaced
    assert cfg["probes"]["velocity"] == parent["probes"]["velocity"]
    assert (tmp_path / cfg["wavemaker"]["file"]).resolve() == (
        CONFIGS / "focused_h065_paddle.csv"
    ).resolve()
    loop = tmp_path / "loop.yaml"
    loop.write_text("extends: loop.yaml\n")
    with pytest.raises(ConfigError, match="loop"):
        load_case(loop)


def test_three_dimensional_case_defaults_and_two_dimensional_only_features():
    """dim = 3: per-axis defaults written for (x, y-up) gain a zero y axis, z is up; the 2D-only
    features stop the build with one line naming them."""
    from taichi_sph.setup.case import build

    raw = {"case": {"dim": 3}, "fluid": [{"box": [0, 0, 0, 1, 1, 1]}]}
    cfg = resolve(raw)
    assert cfg["physics"]["gravity"] == [0.0, 0.0, -9.81]
    assert cfg["fluid"][0]["velocity"] == [0.0, 0.0, 0.0]
    with pytest.raises(ConfigError, match=r"physics.gravity.*3 numbers"):
        resolve({**raw, "physics": {"gravity": [0, -9.81]}})
    square = {**raw, "fluid": [{"box": [0, 0, 0, 1, 1, 1], "pressure": "rotating_square"}]}
    with pytest.raises(ConfigError, match=r"fluid\[0\].pressure.*only available in 2D"):
        build(resolve(square))
    line = {**raw, "walls": [{"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]}]}
    with pytest.raises(ConfigError, match=r"walls\[0\].type.*only available in 2D"):
        build(resolve(line))


def test_a_missing_required_key_says_required():
    with pytest.raises(ConfigError) as err:
        resolve(dict(base(), probes={"gauges": [{"x": 1.0}]}))
    msg = str(err.value)
    assert msg.startswith("probes.gauges[0].name: required") and "object at" not in msg


def write_case(tmp_path, text, name="case.yaml"):
    path = tmp_path / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return path


def test_numbers_follow_yaml_1_2(tmp_path):
    """1e5 is a number (YAML 1.1 reads it as a string)."""
    path = write_case(
        tmp_path, "physics:\n  p_max: 1e5\n  mach_factor: 1.2E+1\nfluid:\n  - {box: [0, 0, 1, 1]}\n"
    )
    cfg = load_case(path)
    assert cfg["physics"]["p_max"] == 1e5 and cfg["physics"]["mach_factor"] == 12.0
    assert resolve(base(), ["physics.p_max=2e4"])["physics"]["p_max"] == 2e4


def test_a_key_given_twice_is_an_error_with_its_lines(tmp_path):
    path = write_case(tmp_path, "case:\n  end_time: 1.0\n  name: a\n  end_time: 2.0\n")
    with pytest.raises(ConfigError) as err:
        load_case(path)
    assert "line 4" in str(err.value) and "'end_time' given twice" in str(err.value)
    assert "first at line 2" in str(err.value)


def test_a_file_that_is_not_utf8_is_named_with_its_line(tmp_path):
    path = write_case(tmp_path, b"case:\n  name: caf\xe9\n")
    with pytest.raises(ConfigError) as err:
        load_case(path)
    assert "line 2" in str(err.value) and "UTF-8" in str(err.value)
    r = subprocess.run(
        [sys.executable, "-m", "taichi_sph.simulate", str(path)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr and "UTF-8" in r.stderr


def test_flume_and_deck_cases_remove_escaped_spray():
    for name in ("regular_h050", "focused_h065", "focused_h070_sph", "h065", "h070", "h070_single"):
        assert load_case(CONFIGS / f"{name}.yaml")["runtime"]["escaped"] == "remove", name


def test_the_main_job_runs_the_papers_two_phase_model():
    """configs/h070.yaml is h070_single.yaml (same flume, deck and sensors) with air in a window
    around the deck from before the slam (about 18.63 s at H/dx = 25) to the end."""
    main, single = load_case(CONFIGS / "h070.yaml"), load_case(CONFIGS / "h070_single.yaml")
    assert single["air"]["region"] == "none"
    air = main["air"]
    assert air["region"] == "window" and air["start_time"] < 18.63 - 0.2
    x0, y0, x1, y1 = air["window"]
    (deck,) = [w for w in main["walls"] if w["name"] == "platform"]
    assert x0 < deck["box"][0] and x1 > deck["box"][2] and y0 < 0.7 < deck["box"][3] < y1
    for key in ("walls", "probes", "absorbers", "fluid"):
        assert main[key] == single[key], key
