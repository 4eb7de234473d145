"""Provenance from Python: a run folder's provenance.json on the loaded run, the in-process
run's own, the robot actually run in the 3D figure, and the run folder recorded in figures."""
import json
import os

import pytest

import cdcr
from cdcr import plot
from conftest import run_cli


@pytest.fixture
def run_folder(cli, source_dir, tmp_path):
    out = tmp_path / "fig7a"
    run_cli(cli, "simulate", os.path.join(source_dir, "examples", "paper", "fig7a_step_cable11.yaml"), "--out", str(out),
            "--duration", "0.02", "--set", "integrator.rtol=1e-9")
    return out


def test_load_run_exposes_the_folders_provenance(run_folder):
    run = cdcr.load_run(run_folder)
    with open(run_folder / "provenance.json") as f:
        assert run.provenance == json.load(f)
    assert run.provenance["command"] == "simulate"
    assert run.provenance["rerun"] == ["simulate", "inputs/scenario.yaml"]
    assert run.provenance["cdcr"]["version"] == cdcr.__version__
    assert run["theta1"].shape == (201,)
    assert repr(run.robot) == repr(cdcr.preset("dcm-cdcr"))  # the robot it ran


def test_in_process_run_has_its_own_provenance(source_dir):
    path = os.path.join(source_dir, "examples", "paper", "fig7a_step_cable11.yaml")
    run = cdcr.simulate(path, ["duration=0.01"])
    p = run.provenance
    assert p["cdcr"]["version"] == cdcr.__version__
    assert p["cdcr"]["revision"] == cdcr.build_info()["revision"]
    assert p["scenario"] == os.path.abspath(path)
    assert p["overrides"] == ["duration=0.01"]
    assert p["command"] == "simulate"


def test_in_process_comparison_rows_name_what_they_ran(source_dir, tmp_path):
    cmp = tmp_path / "c.yaml"
    scen = os.path.join(source_dir, "examples", "paper", "fig15a_module1.yaml")
    cmp.write_text(f"scenarios: [{scen}]\ncontrollers:\n  - {{label: PID, set: [controller.preset=PID, duration=0.01]}}\n")
    row = cdcr.compare(cmp)["rows"][0]
    p = row["run"].provenance
    assert (p["command"], p["comparison"], p["controller"], p["scenario"]) == ("compare", str(cmp), "PID", "fig15a_module1")


def test_robot_3d_draws_the_robot_actually_run(cli, tmp_path):
    robot_file = tmp_path / "heavy.yaml"
    text = run_cli(cli, "info", "--yaml").stdout
    assert 'name: "dcm-cdcr"' in text
    robot_file.write_text(text.replace('name: "dcm-cdcr"', 'name: "heavy"'))
    scen = tmp_path / "s.yaml"
    scen.write_text(f"robot: {{file: {robot_file}}}\nduration: 0.01\n")
    out = tmp_path / "run"
    run_cli(cli, "simulate", str(scen), "--out", str(out))
    assert cdcr.load_robot(str(out / "inputs" / "robot.yaml")).name == "heavy"
    names = [name for name, _, _ in plot.figures_for(str(out))]
    assert "robot_3d" in names  # not a preset's name, yet drawn: from inputs/robot.yaml


def test_figures_record_the_run_folder(run_folder, tmp_path):
    from PIL import Image

    res = plot.plot_run(str(run_folder), out=str(tmp_path / "figs"), formats=("png", "svg"), draw_robot=False, close=True)
    png = next(f for r in res for f in r["files"] if f.endswith(".png"))
    info = Image.open(png).info
    assert info["Source"] == os.path.abspath(run_folder)
    assert "cdcr simulate" in info["Comment"]
    svg = next(f for r in res for f in r["files"] if f.endswith(".svg"))
    assert os.path.abspath(run_folder) in open(svg).read()


def test_viewer_page_records_the_run_folder(run_folder):
    from cdcr import viewer

    meta = viewer.source_meta(str(run_folder))
    assert f'<meta name="cdcr-source" content="{os.path.abspath(run_folder)}">' in meta
    assert 'name="cdcr-provenance" content="cdcr simulate, cdcr ' in meta
    assert viewer.source_meta(None) == ""
