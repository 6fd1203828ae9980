"""The Python module against numpy and the CLI: encode numpy data and check e_max in numpy,
eval equal to `funcvol eval` bit for bit (float32), eval_grid equal to eval at the grid's points,
continuous time at a step's time equal to the step, a generator streamed, bad arguments and files
raising ValueError / OSError with the CLI's messages, and examples/python_quickstart.py running. Run by CTest (tests/CMakeLists.txt) with
PYTHONPATH=build/python and FUNCVOL_CLI=build/funcvol."""
import json
import os
import subprocess

import numpy as np
import pytest

import funcvol

CLI = os.environ.get("FUNCVOL_CLI", "funcvol")


def moving_bump(n=10, steps=4):
    """A Gaussian bump drifting along x on an n³ grid of [0, 1]³, plus a small offset."""
    axis = np.linspace(0.0, 1.0, n)
    z, y, x = np.meshgrid(axis, axis, axis, indexing="ij")
    points = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    values = []
    for t in range(steps):
        cx = 0.35 + 0.05 * t
        r2 = (points[:, 0] - cx) ** 2 + (points[:, 1] - 0.5) ** 2 + (points[:, 2] - 0.5) ** 2
        values.append((2.0 + 3.0 * np.exp(-r2 / (2 * 0.15 ** 2))).astype(np.float32))
    return points, np.stack(values)


@pytest.fixture(scope="module")
def encoded(tmp_path_factory):
    points, values = moving_bump()
    path = str(tmp_path_factory.mktemp("fv") / "bump.fvol")
    seq = funcvol.encode(points, values, path, error=0.05, normalize="range")
    return seq, path, points, values


def test_every_step_meets_e_th_measured_in_numpy(encoded):
    seq, _, points, values = encoded
    assert len(seq) == 4
    assert np.array_equal(seq.times, np.arange(4.0))
    for t in range(4):
        decoded = seq.eval(points, step=t)
        y = values[t].astype(np.float64)
        e_max = np.max(np.abs(decoded - y)) / (y.max() - y.min())
        assert e_max < 0.05, f"step {t}: {e_max}"
        assert e_max == pytest.approx(seq.frames[t]["e_max"], rel=1e-5, abs=1e-7)
    # verify() measures the same.
    for (e_max, _), frame in zip(funcvol.verify(seq, points, values), seq.frames):
        assert e_max == pytest.approx(frame["e_max"], rel=1e-5, abs=1e-7)


def test_eval_equals_the_cli_bit_for_bit(encoded, tmp_path):
    seq, path, _, _ = encoded
    rng = np.random.default_rng(1)
    pts = rng.uniform(0, 1, size=(50, 3)).astype(np.float32)
    pts.tofile(tmp_path / "p.f32")
    subprocess.run([CLI, "eval", path, "--step", "2", "--points", str(tmp_path / "p.f32"),
                    "-o", str(tmp_path / "v.f32")], check=True, capture_output=True)
    cli = np.fromfile(tmp_path / "v.f32", dtype=np.float32)
    ours = seq.eval(pts.astype(np.float64), step=2).astype(np.float32)
    assert np.array_equal(cli, ours)


def test_info_is_the_clis_info_json(encoded):
    seq, path, _, _ = encoded
    cli = json.loads(subprocess.run([CLI, "info", path, "--json"], check=True,
                                    capture_output=True, text=True).stdout)
    assert seq.info == cli
    assert seq.frames == cli["frames"]
    assert seq.frames[0]["e_max_prev"] is None  # the first step has no previous one
    assert seq.info["field"] == ""  # numpy arrays carry no name unless given one


def test_cli_eval_reads_npy_and_csv_by_header_names(encoded, tmp_path):
    seq, path, _, _ = encoded
    rng = np.random.default_rng(5)
    pts = rng.uniform(0, 1, size=(40, 3))
    ours = seq.eval(pts, step=1)  # float64 points, kept float64 by every reader
    np.save(tmp_path / "p.npy", pts)  # float64 (N, 3), as numpy writes it
    subprocess.run([CLI, "eval", path, "--step", "1", "--points", str(tmp_path / "p.npy"),
                    "-o", str(tmp_path / "v.npy")], check=True, capture_output=True)
    got = np.load(tmp_path / "v.npy")
    assert got.dtype == np.float64 and np.array_equal(got, ours)
    # Columns in the order z, y, x, quoted, after a comment: read by name, not by position.
    with open(tmp_path / "p.csv", "w") as f:
        f.write('# points for eval\n"z","y","x"\n')
        for x, y, z in pts:
            f.write(f"{z!r},{y!r},{x!r}\n")
    subprocess.run([CLI, "eval", path, "--step", "1", "--points", str(tmp_path / "p.csv"),
                    "-o", str(tmp_path / "v.csv")], check=True, capture_output=True)
    table = np.loadtxt(tmp_path / "v.csv", delimiter=",", skiprows=1)
    assert table.shape == (40, 4)
    assert np.array_equal(table[:, :3], pts)  # the points back, float64 to the last bit
    assert np.array_equal(table[:, 3], ours)  # full float64 precision in the CSV
    np.save(tmp_path / "bad.npy", pts[:, :2])
    r = subprocess.run([CLI, "eval", path, "--step", "1", "--points", str(tmp_path / "bad.npy"),
                        "-o", str(tmp_path / "w.npy")], capture_output=True, text=True)
    assert r.returncode == 1 and "must be an (N, 3) array" in r.stderr
    assert not (tmp_path / "w.npy").exists()


def test_eval_grid_and_time_agree_with_eval(encoded):
    seq, _, points, _ = encoded
    grid = seq.eval_grid(1)  # the input was scattered points: 64³ over the bounds
    assert grid.shape == (64, 64, 64)
    small = seq.eval_grid(1, dims=(10, 10, 10))
    # The lattice in double against float32 points: equal to the rounding of the positions.
    assert np.allclose(small.ravel(), seq.eval(points, step=1), rtol=0, atol=1e-5)
    assert np.array_equal(seq.eval(points, time=2.0), seq.eval(points, step=2))
    half = seq.eval(points, time=1.5)
    assert half.shape == (len(points),)
    g = seq.grid((10, 10, 10))
    assert g["dims"] == (10, 10, 10) and g["origin"] == pytest.approx((0, 0, 0))
    assert g["spacing"] == pytest.approx((1 / 9, 1 / 9, 1 / 9))
    assert seq.grid()["dims"] == (64, 64, 64)
    # At a time between steps, the grid is the points' evaluation at that time, on the lattice.
    lattice = seq.eval_grid(dims=(10, 10, 10), time=1.5)
    assert np.allclose(lattice.ravel(), half, rtol=0, atol=1e-5)
    # At a step's time, the step's own evaluation at the same lattice points.
    i = np.arange(10)
    kk, jj, ii = np.meshgrid(i, i, i, indexing="ij")
    lat = np.stack([g["origin"][a] + idx.ravel() * g["spacing"][a]
                    for a, idx in enumerate((ii, jj, kk))], axis=1)
    assert np.array_equal(seq.eval_grid(dims=(10, 10, 10), time=1.0).ravel(),
                          seq.eval(lat, step=1))
    fns = seq.functions(1)
    assert len(fns) == seq.frames[1]["evaluated_functions"]
    assert fns.dtype.names == ("weight", "center", "sigma", "rotation")
    assert seq.info["e_th"] == 0.05 and seq.info["steps"] == 4


def test_a_generator_of_steps_is_streamed(encoded, tmp_path):
    seq, _, points, values = encoded
    taken = []

    def steps():
        for t in range(len(values)):
            taken.append(t)  # taken when the encoder reaches the step, not before
            yield values[t]

    streamed = funcvol.encode(points, steps(), str(tmp_path / "g.fvol"), steps=len(values),
                              field="density")
    assert taken == [0, 1, 2, 3]
    assert streamed.info["field"] == "density"
    for t in range(len(values)):
        assert np.array_equal(streamed.eval(points, step=t), seq.eval(points, step=t))
    with pytest.raises(ValueError, match="give steps="):
        funcvol.encode(points, steps(), str(tmp_path / "h.fvol"))
    with pytest.raises(ValueError, match="ended after 4 steps, not 6"):
        funcvol.encode(points, steps(), str(tmp_path / "h.fvol"), steps=6)
    assert not (tmp_path / "h.fvol").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["g.fvol"]  # no temporary left behind


def test_an_absolute_bound_holds_on_every_point_in_data_units(tmp_path):
    """A field in kelvin (300–313 K): abs=0.05 bounds |decoded − input| by 0.05 K, measured here
    in numpy on every point of every step; with error= too, both bounds hold."""
    points, values = moving_bump()
    kelvin = (300.0 + 4.0 * values).astype(np.float32)
    seq = funcvol.encode(points, kelvin, str(tmp_path / "k.fvol"), abs=0.05)
    assert (seq.info["abs_error"], seq.info["e_th"]) == (0.05, 0.0)
    for t in range(len(kelvin)):
        err = np.abs(seq.eval(points, step=t) - kelvin[t].astype(np.float64))
        assert err.max() <= 0.05, f"step {t}: {err.max()} K"
        if seq.frames[t]["mode"] != 2:  # a mode-2 frame stores its group's scale: None
            assert err.max() == pytest.approx(seq.frames[t]["e_max_abs"], rel=1e-5)
    assert seq.info["e_max_abs"] == pytest.approx(
        max(f["e_max_abs"] for f in seq.frames if f["e_max_abs"] is not None))
    both = funcvol.encode(points, kelvin, str(tmp_path / "b.fvol"), abs=0.5, error=0.01)
    for t in range(len(kelvin)):
        y = kelvin[t].astype(np.float64)
        err = np.abs(both.eval(points, step=t) - y)
        assert err.max() <= 0.5 and err.max() / (y.max() - y.min()) < 0.01
    with pytest.raises(ValueError, match="abs_error 1e-06 is .* of the value scale"):
        funcvol.encode(points, kelvin, str(tmp_path / "x.fvol"), abs=1e-6)
    assert not (tmp_path / "x.fvol").exists()
    with pytest.raises(ValueError, match="abs_error must be a finite number > 0"):
        funcvol.encode(points, kelvin, str(tmp_path / "x.fvol"), abs=-1.0)


def test_axis_scale_is_stored_and_applied_and_unweighted_units_warn(tmp_path):
    """Depth in metres below a grid in degrees: without axis_scale a UserWarning names the weights
    that even the spacing; with them the file holds them, and eval at the world points meets the
    bound on every point (numpy)."""
    points, values = moving_bump()
    metres = points * np.array([10.0, 10.0, 2000.0])  # 10 levels 222 m apart, 1.1° apart
    with pytest.warns(UserWarning, match=r"differs 200×.*--axis-scale 1,1,0.005"):
        funcvol.encode(metres, values, str(tmp_path / "p.fvol"), min_points_per_function=0)
    seq = funcvol.encode(metres, values, str(tmp_path / "w.fvol"), axis_scale=(1, 1, 0.005))
    assert seq.info["axis_scale"] == [1.0, 1.0, 0.005]
    assert seq.info["format_version"] == 9  # the default layout holds weights too
    for t in range(len(values)):
        y = values[t].astype(np.float64)
        err = np.abs(seq.eval(metres, step=t) - y).max() / (y.max() - y.min())
        assert err < 0.05, f"step {t}: {err}"
    with pytest.raises(ValueError, match="axis_scale"):
        funcvol.encode(metres, values, str(tmp_path / "x.fvol"), axis_scale=(1, 0, 1))


def test_cli_options_threads_and_progress(encoded, tmp_path):
    seq, _, points, values = encoded
    calls = []
    one = funcvol.encode(points, values, str(tmp_path / "o.fvol"), basis="oriented",
                         quant_budget=0.25, coarse_to_fine=1, threads=1,
                         progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 4), (2, 4), (3, 4), (4, 4)]
    assert (one.info["basis"], one.info["quant_budget"]) == ("oriented", 0.25)
    two = funcvol.encode(points, values, str(tmp_path / "t.fvol"), basis="oriented",
                         quant_budget=0.25, coarse_to_fine=1, threads=2)
    for t in range(4):  # every result is the same for any thread count
        assert np.array_equal(one.eval(points, step=t), two.eval(points, step=t))
    # Without the code economy: the nearest codes, other functions, the same bound.
    plain = funcvol.encode(points, values, str(tmp_path / "n.fvol"), basis="oriented",
                           quant_budget=0.25, coarse_to_fine=1, code_economy=False)
    assert any(not np.array_equal(plain.functions(t), one.functions(t)) for t in range(4))
    assert all(e_max < 0.05 for e_max, _ in funcvol.verify(plain, points, values))
    # I-frame smoothing off (as --no-smooth-iframes): the same steps before the first I-frame
    # that follows a P-frame, the same bound everywhere.
    rough = funcvol.encode(points, values, str(tmp_path / "r.fvol"), gof=2, smooth_iframes=False)
    smooth = funcvol.encode(points, values, str(tmp_path / "m.fvol"), gof=2)
    for t in range(2):
        assert np.array_equal(rough.functions(t), smooth.functions(t))
    for seq in (rough, smooth):
        assert all(e_max < 0.05 for e_max, _ in funcvol.verify(seq, points, values))
    v1 = funcvol.encode(points, values, str(tmp_path / "v1.fvol"), format_version=1)
    assert (v1.info["format_version"], v1.info["modes"]) == (1, "paper")

    def stop(done, total):
        if done == 2:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        funcvol.encode(points, values, str(tmp_path / "s.fvol"), progress=stop)
    assert not (tmp_path / "s.fvol").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.fvol", "n.fvol", "o.fvol", "r.fvol",
                                                          "t.fvol", "v1.fvol"]


def test_bad_arguments_raise_value_error(encoded, tmp_path):
    seq, _, points, values = encoded
    with pytest.raises(ValueError, match=r"must be an \(N, 3\) array"):
        seq.eval(np.zeros((4, 2)), step=0)
    with pytest.raises(ValueError, match="step= or time="):
        seq.eval(points)
    with pytest.raises(ValueError, match="out of range"):
        seq.eval(points, step=9)
    with pytest.raises(ValueError, match="time 9 is outside the series' times"):
        seq.eval(points, time=9.0)
    with pytest.raises(ValueError, match="time 9 is outside the series' times"):
        seq.eval_grid(dims=(4, 4, 4), time=9.0)
    with pytest.raises(ValueError, match="step or time="):
        seq.eval_grid(1, time=1.0)
    with pytest.raises(ValueError, match="spacing must be finite and > 0"):
        seq.eval_grid(1, dims=(4, 4, 4), spacing=(0.1, 0.0, 0.1))
    with pytest.raises(ValueError, match="unknown option 'colour'"):
        funcvol.encode(points, values, str(tmp_path / "x.fvol"), colour="red")
    with pytest.raises(ValueError, match="format_version 2 holds the oriented basis only"):
        funcvol.encode(points, values, str(tmp_path / "x.fvol"), format_version=2)
    with pytest.raises(ValueError, match="quant_budget applies to format versions 3 to 9"):
        funcvol.encode(points, values, str(tmp_path / "x.fvol"), format_version=1,
                       quant_budget=0.2)
    with pytest.raises(ValueError, match="progress must be callable"):
        funcvol.encode(points, values, str(tmp_path / "x.fvol"), progress=3)
    with pytest.raises(ValueError, match="normalize 'median' is not max or range"):
        funcvol.encode(points, values, str(tmp_path / "x.fvol"), normalize="median")
    with pytest.raises(ValueError, match="has 3 values for 1000 points"):
        funcvol.encode(points, [np.zeros(3, np.float32)], str(tmp_path / "x.fvol"))
    nan = values.copy()
    nan[1, 7] = np.nan
    with pytest.raises(ValueError, match="step 1, point 7 is not finite"):
        funcvol.encode(points, nan, str(tmp_path / "x.fvol"))
    assert not (tmp_path / "x.fvol").exists()


def test_files_raise_os_error_and_are_not_overwritten(encoded, tmp_path):
    seq, path, points, values = encoded
    with pytest.raises(OSError, match="missing.fvol"):
        funcvol.open(str(tmp_path / "missing.fvol"))
    (tmp_path / "junk.fvol").write_bytes(b"not a container at all")
    with pytest.raises(OSError, match="junk.fvol"):
        funcvol.open(str(tmp_path / "junk.fvol"))
    before = open(path, "rb").read()
    with pytest.raises(FileExistsError, match="exists; pass overwrite=True"):
        funcvol.encode(points, values, path)
    assert open(path, "rb").read() == before


def test_the_quickstart_example_runs(tmp_path):
    example = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python_quickstart.py")
    done = subprocess.run(["/usr/bin/python3", example, str(tmp_path)], capture_output=True,
                          text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == 0, done.stderr
    assert "e_max" in done.stdout
    png = tmp_path / "quickstart_slice.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
