"""The package gives the command line's numbers bit for bit: the same scenario or sweep through
`wheelrail` (the Rust CLI) and through Python."""

import json
import pathlib

import numpy as np
import pytest

import wheelrail as wr
from conftest import run_cli


def read_csv_exact(path):
    """A CSV file as columns of Python floats (float() reads Rust's shortest form exactly)."""
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    cols = {h: [] for h in header}
    for line in lines[1:]:
        for h, cell in zip(header, line.split(",")):
            cols[h].append(float(cell) if cell else float("nan"))
    return {h: np.array(v) for h, v in cols.items()}


def same(a, b):
    """Equal arrays, NaN where the other is NaN, compared bit for bit."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def small(spec, duration_s=0.1):
    spec = json.loads(json.dumps(spec))
    spec.setdefault("settings", {})["duration_s"] = duration_s
    return spec


@pytest.mark.parametrize("name", ["scenario.json", "scenario_bogie.json", "scenario_lateral.json"])
def test_run_files_equal_cli(cli, docs, tmp_path, name):
    spec = small(json.loads((docs / name).read_text()))
    path = tmp_path / name
    path.write_text(json.dumps(spec))
    run_cli(cli, "run", path, "--out", tmp_path / "cli")
    run = wr.Scenario.from_file(path).run()
    files = run.files()
    written = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(files) == written
    for n, text in files.items():
        assert (tmp_path / "cli" / n).read_text() == text, n
    # the numpy record is the CLI's time history, number for number
    rec = run.record()
    cli_rec = read_csv_exact(tmp_path / "cli" / "time_history.csv")
    assert sorted(rec) == sorted(cli_rec)
    for k in rec:
        assert same(rec[k], cli_rec[k]), k
    assert run.summary == json.loads((tmp_path / "cli" / "summary.json").read_text())


def test_ensemble_and_outputs_equal_cli(cli, docs, tmp_path):
    spec = small(json.loads((docs / "scenario.json").read_text()), 0.1)
    spec["ensemble"] = {"seeds": 3}
    spec["outputs"] = {"linear": True, "equivalent_roughness": True, "sound": {"filter": {"cnossos": {"wheel_diameter_m": 0.92}}}}
    path = tmp_path / "ensemble.json"
    path.write_text(json.dumps(spec))
    run_cli(cli, "run", path, "--out", tmp_path / "cli")
    run = wr.Scenario.from_file(path).run()
    assert run.kind == "ensemble"
    for n, text in run.files().items():
        assert (tmp_path / "cli" / n).read_text() == text, n
    with pytest.raises(wr.InvalidInputError, match="ensemble keeps no time history"):
        run.record()


def test_single_bands_and_tables(cli, docs, tmp_path):
    spec = small(json.loads((docs / "scenario.json").read_text()), 0.25)
    spec["outputs"] = {"linear": True, "equivalent_roughness": True, "sound": {}}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(spec))
    run_cli(cli, "run", path, "--out", tmp_path / "cli")
    run = wr.Scenario.from_file(path).run()
    b = run.bands("force_bands.csv")
    cli_b = read_csv_exact(tmp_path / "cli" / "force_bands.csv")
    assert b.reference == "force" and b.reference_label == "dB re 1 N"
    assert same(b.level_db, cli_b["level_db_re_1n"]) and same(b.low_db, cli_b["low_db_re_1n"])
    assert same(b.centre_hz, cli_b["centre_hz"])
    assert b.confidence == run.summary["force_interval"]["confidence"] == 0.9
    sp = run.sound_power()
    assert same(sp["total_db_re_1pw"], read_csv_exact(tmp_path / "cli" / "sound_power.csv")["total_db_re_1pw"])
    eq = run.bands("equivalent_roughness.csv")
    assert eq.reference == "displacement"
    df = run.to_pandas("linear_comparison.csv")
    assert len(df) == len(b)
    with pytest.raises(wr.InvalidInputError, match="not a file of this run"):
        run.table("nope.csv")


def test_sweep_equals_cli_bytes(cli, docs, tmp_path):
    run_cli(cli, "sweep", docs / "sweep.json", "--out", tmp_path)
    cli_text = (tmp_path / "sweep.csv").read_text()
    sweep = wr.Sweep.from_file(docs / "sweep.json")
    for threads in (1, 2):
        assert sweep.run(threads=threads).to_csv() == cli_text
    # any grouping of the points gives the same rows
    parts = [sweep.run(sweep.shard(k, 3)) for k in range(3)]
    whole = wr.SweepResult.concat(parts)
    assert whole.complete and whole.to_csv() == cli_text
    # and the shard files are the CLI's
    run_cli(cli, "sweep", docs / "sweep.json", "--out", tmp_path / "shard", "--shard", "1/3")
    assert (tmp_path / "shard" / "sweep-1-of-3.csv").read_text() == parts[1].to_csv()
    import pandas as pd

    df = whole.to_pandas()
    ref = wr._read_csv((tmp_path / "sweep.csv").read_text())
    pd.testing.assert_frame_equal(df, ref, check_exact=True)
    # and the DataFrame holds the rows' numbers exactly
    for row, (_, rec) in zip(whole.rows, df.iterrows()):
        for k, v in row.items():
            assert (v is None and pd.isna(rec[k])) or float(rec[k]) == float(v), k


def test_roughness_equals_cli(cli, tmp_path):
    x = np.arange(0.0, 20.0, 1e-3)
    r = 5e-6 * np.sin(2 * np.pi * x / 0.05)
    csv = tmp_path / "record.csv"
    csv.write_text("distance_m,displacement_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, r)))
    run_cli(cli, "roughness", csv, "--out", tmp_path / "spectrum.csv")
    a = wr.analyse_profile(x, r)
    assert a["spectrum"].to_csv() == (tmp_path / "spectrum.csv").read_text()
    # the 5 µm, 50 mm corrugation exceeds the ISO 3095 limit by about 12 dB: never "met"
    assert a["iso3095"]["verdict"] == "exceeded"
    worst = max(a["iso3095"]["bands"], key=lambda b: b["level_db"] - b["limit_db"])
    assert abs(worst["wavelength_m"] - 0.05) < 1e-3
    assert 11.0 < worst["level_db"] - worst["limit_db"] < 13.0
