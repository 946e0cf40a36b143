"""The user workflow (issue 25): ParaView output, pictures and movies, sweeps, batch job scripts, examples."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, lmpsed_cmd

DEMO = ROOT / "cases/demo/settling_2d.toml"
SHORT = ["--set", "run.time=0.3", "--set", "grains.0.hold_until=0.05"]


DEFAULT = ROOT / "cases/demo/buoyancy_2d.toml"     # what make demo runs


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """The default case of ``make demo`` as it is (6 s, dumps every 0.25 s), with the ParaView output on."""
    out = tmp_path_factory.mktemp("default") / "run"
    subprocess.run(lmpsed_cmd("run", DEFAULT, "--out", out, "--quiet", "--set", "output.vtk=true"), check=True,
                   capture_output=True)
    return out


def test_default_case_agrees_with_its_reference(default_run):
    """The default case reads the grain's submerged weight (rho_s - rho_f) g pi r_s^2 on its load cell within the
    buoyancy experiment's 1 % (thesis 5.2), with nothing calibrated (resolved boundary-particle coupling)."""
    m = json.loads((default_run / "results.json").read_text())["metrics"]
    assert m["submerged_weight_exact"] == pytest.approx((2800 - 998.21) * 9.81 * np.pi * 0.015 ** 2, rel=1e-9)
    assert abs(m["error_pct"]) <= 1.0 and m["window_complete"] and abs(m["load_cell_drift_pct"]) < 0.5


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    """The settling demo (a falling grain), shortened to 0.3 s, the grain released at 0.05 s."""
    out = tmp_path_factory.mktemp("demo") / "run"
    subprocess.run(lmpsed_cmd("run", DEMO, "--out", out, "--quiet", *SHORT), check=True, capture_output=True)
    return out


def test_vtk_output_reads_back_as_the_dump(default_run, tmp_path):
    """Every dump frame of the default case becomes a .vtp of the same particles: the point count, the positions
    and the velocities equal to the dump's (read back with the vtk library that wrote them); the .pvd has the
    frames' times; the pressure is Tait's of the dumped density and hydrostatic in the still tank; the grain has
    its radius; the boundary file has the tank's force-law bottom."""
    from lmpsed.builder import load_system
    from lmpsed.dumps import dump_steps, read_dump_frame, tait_pressure
    from lmpsed.export import read_pvd, read_vtp

    proc = subprocess.run(lmpsed_cmd("export", default_run, "--vtk", "--out", tmp_path / "vtk"), capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stderr
    steps = dump_steps(default_run / "dump.lammpstrj")
    entries = read_pvd(tmp_path / "vtk/particles.pvd")
    dt = json.loads((default_run / "results.json").read_text())["dt"]
    assert [f for _, f in entries] == [f"particles_{s:09d}.vtp" for s in steps] and len(steps) >= 20
    assert [t for t, _ in entries] == pytest.approx([s * dt for s in steps], rel=1e-9)
    cols, arr = read_dump_frame(default_run / "dump.lammpstrj", steps[-1])
    c = {k: i for i, k in enumerate(cols)}
    vtp = read_vtp(tmp_path / "vtk" / entries[-1][1])
    assert len(vtp["points"]) == len(arr) == vtp["n_cells"]
    assert np.array_equal(vtp["id"], arr[:, c["id"]].astype(int))
    assert np.array_equal(vtp["points"][:, :2], arr[:, [c["x"], c["y"]]])
    assert np.array_equal(vtp["velocity"][:, :2], arr[:, [c["vx"], c["vy"]]])
    assert np.abs(vtp["velocity"]).max() > 0          # a velocity field, not zeros
    system = load_system(default_run)
    grain = vtp["kind"] == 2
    assert grain.sum() == 1 and vtp["radius"][grain] == pytest.approx([0.015])
    fluid = vtp["type"] == 1
    assert vtp["pressure"][fluid] == pytest.approx(tait_pressure(vtp["density"][fluid], system), rel=1e-12)
    # hydrostatic: the pressure against the depth below the surface (0.1 m) has the slope rho g within 10 %
    depth = 0.1 - vtp["points"][fluid, 1]
    slope = np.polyfit(depth, vtp["pressure"][fluid], 1)[0]
    assert slope == pytest.approx(998.21 * 9.81, rel=0.10)
    b = read_vtp(tmp_path / "vtk/boundaries.vtp")
    assert b["n_cells"] == len(system.walls) + len(system.particle_walls) == 3       # the bottom, the side walls
    assert sorted(b["cell/kind"]) == [0, 3, 3]
    # output.vtk = true wrote the same files at the end of the run itself
    res = json.loads((default_run / "results.json").read_text())
    assert res["files"]["vtk"] == "vtk/particles.pvd" and read_pvd(default_run / "vtk/particles.pvd") == entries


def test_progress_bar_on_a_terminal_plain_lines_in_a_log(tmp_path):
    """On a terminal the run shows a tqdm bar (steps, ETA); in a pipe (a log, CI) the plain progress line."""
    import fcntl
    import pty
    import struct
    import termios

    cmd = lmpsed_cmd("run", DEMO, "--out", tmp_path / "tty", "--set", "run.time=0.3", "--set",
                     "grains.0.hold_until=0.05")
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))   # a terminal of 24 x 100
    proc = subprocess.Popen(cmd, stdout=slave, stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    proc.wait()
    os.close(master)
    tty = b"".join(chunks).decode(errors="replace")
    assert proc.returncode == 0 and "step/s" in tty and "100%" in tty and "0.3 s simulated" in tty
    piped = subprocess.run(cmd[:4] + [str(tmp_path / "pipe")] + cmd[5:], capture_output=True, text=True)
    assert piped.returncode == 0 and "%|" not in piped.stdout + piped.stderr


def test_region_surfaces():
    """The wall surfaces: a 2D prism's four corners with its tilt, a plane cut to the box, a 3D box's six faces."""
    from lmpsed.export import region_surface
    from lmpsed.scenario import Region

    pts, cells = region_surface(Region(style="prism", lo=[0.1, -0.1], hi=[0.6, 0.02], tilt=[-0.6, 0, 0]),
                                [0, -0.05], [1.6, 0.25], 2)
    assert np.allclose(pts, [[0.1, -0.1, 0], [0.6, -0.1, 0], [0.0, 0.02, 0], [-0.5, 0.02, 0]]) and cells == [[0, 1, 2, 3, 0]]
    pts, cells = region_surface(Region(style="plane", point=[0, 0.3], normal=[1, 1]), [0, 0], [1, 1], 2)
    assert sorted(map(tuple, np.round(pts, 12))) == [(0.0, 0.3, 0.0), (0.3, 0.0, 0.0)]
    pts, cells = region_surface(Region(style="block", lo=[0, 0, 0], hi=[1, 2, 3]), [-1] * 3, [5] * 3, 3)
    assert len(cells) == 6 and np.ptp(np.asarray(pts), axis=0) == pytest.approx([1, 2, 3])
    pts, cells = region_surface(Region(style="plane", point=[0, 0, 0.5], normal=[0, 0, 1]), [0] * 3, [1] * 3, 3)
    assert len(cells) == 1 and len(pts) == 4 and np.allclose(np.asarray(pts)[:, 2], 0.5)


def test_plot_and_movie_of_the_default_case(default_run, tmp_path):
    """``lmpsed plot`` writes PNG snapshots and the time-series plot, ``lmpsed movie`` a GIF with one frame per
    dump frame (of the default case, as make demo runs it); a time that is no number is refused."""
    from PIL import Image

    from lmpsed.dumps import dump_steps

    proc = subprocess.run(lmpsed_cmd("plot", default_run, "--time", "0", "3", "--color", "pressure", "--out",
                                     tmp_path), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    pngs = sorted(tmp_path.glob("snapshot_*_pressure.png"))
    assert len(pngs) == 2 and pngs[0].name == "snapshot_0.000s_pressure.png"
    assert abs(float(pngs[1].name.split("_")[1].rstrip("s")) - 3.0) <= 0.13     # the frame closest to 3 s
    for p in pngs + [tmp_path / "series.png"]:
        with Image.open(p) as im:
            assert im.format == "PNG" and im.size[0] > 300 and im.size[1] > 200
            assert len(np.unique(np.asarray(im.convert("L")))) > 20      # a picture, not a blank page
    proc = subprocess.run(lmpsed_cmd("movie", default_run, "--out", tmp_path, "--fps", "5"), capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stderr
    with Image.open(tmp_path / "movie_velocity.gif") as im:
        assert im.n_frames == len(dump_steps(default_run / "dump.lammpstrj"))
    bad = subprocess.run(lmpsed_cmd("plot", default_run, "--time", "soon"), capture_output=True, text=True)
    assert bad.returncode == 2 and "--time" in bad.stderr


def test_plot_without_density_in_the_dump_names_the_quantity(tmp_path):
    out = tmp_path / "run"
    subprocess.run(lmpsed_cmd("run", DEMO, "--out", out, "--quiet", "--set", "run.time=0.02", "--set",
                              "run.dump_interval=0.01", "--set", 'output.dump_quantities=["id","type","x","y","z"]'),
                   check=True, capture_output=True)
    proc = subprocess.run(lmpsed_cmd("plot", out, "--color", "pressure"), capture_output=True, text=True)
    assert proc.returncode == 2 and "output.dump_quantities" in proc.stderr


def _sweep_cmd(out):
    return lmpsed_cmd("sweep", DEMO, "--grid", "grains.0.density=2000,2800", "--grid", "fluid.alpha=0.01,0.02",
                      "--set", "run.time=0.15", "--set", "grains.0.hold_until=0.02", "--metric",
                      "max_settling_velocity", "--out", out)


def test_sweep_table_and_restart_after_kill(tmp_path):
    """A 2 x 2 sweep of the demo case: killed (the whole process group, SIGKILL) after its second point, then
    started again, it runs only the two missing points; the table has four rows, and the heavier grain falls
    faster at each viscosity."""
    out = tmp_path / "sweep"
    proc = subprocess.Popen(_sweep_cmd(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    names = ["density-2000_alpha-0.01", "density-2000_alpha-0.02", "density-2800_alpha-0.01",
             "density-2800_alpha-0.02"]
    ok = lambda n: (out / n / "results.json").exists() and \
        json.loads((out / n / "results.json").read_text()).get("status") == "ok"
    t0 = time.time()
    while not (ok(names[0]) and ok(names[1])):
        assert proc.poll() is None and time.time() - t0 < 300, "the sweep ended before it could be killed"
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = {n: (out / n / "results.json").stat().st_mtime_ns for n in names[:2]}
    assert not ok(names[3])
    again = subprocess.run(_sweep_cmd(out), capture_output=True, text=True)
    assert again.returncode == 0, again.stdout + again.stderr
    assert "2 finished before, 2 to run" in again.stdout
    assert {n: (out / n / "results.json").stat().st_mtime_ns for n in names[:2]} == before
    for n in names[:2]:          # each finished point ran once
        assert (out / n / "sweep_point.log").read_text().count("$ ") == 1
    rows = [ln for ln in (out / "sweep.md").read_text().splitlines()[2:] if ln.startswith("| ")]
    assert len(rows) == 4 and all("| ok |" in r for r in rows)
    with open(out / "sweep.csv") as f:
        import csv
        table = list(csv.DictReader(f))
    v = {(r["grains.0.density"], r["fluid.alpha"]): float(r["max_settling_velocity"]) for r in table}
    assert v[("2800", "0.01")] > v[("2000", "0.01")] and v[("2800", "0.02")] > v[("2000", "0.02")]
    assert (out / "sweep.png").stat().st_size > 0


def test_sweep_sigterm_interrupts_the_points_and_a_restart_resumes_them(tmp_path):
    """SIGTERM to the sweep is passed on to its running points: each writes a checkpoint and stops as
    "interrupted"; the next start resumes them from their checkpoints (not from zero) and finishes them."""
    out = tmp_path / "sweep"
    cmd = lmpsed_cmd("sweep", DEMO, "--grid", "grains.0.density=2000,2800", "--set", "run.time=1.5", "--set",
                     "grains.0.hold_until=0.05", "--jobs", "2", "--metric", "max_settling_velocity", "--out", out)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    names = ["density-2000", "density-2800"]

    def steps(n):
        try:
            return json.loads((out / n / "results.json").read_text()).get("steps", 0)
        except (FileNotFoundError, json.JSONDecodeError):
            return 0
    t0 = time.time()
    while not all(steps(n) > 500 for n in names):
        assert proc.poll() is None and time.time() - t0 < 120, proc.stdout.read()
        time.sleep(0.1)
    proc.send_signal(signal.SIGTERM)
    text = proc.communicate(timeout=120)[0]
    assert "stopped by signal" in text
    for n in names:
        res = json.loads((out / n / "results.json").read_text())
        assert res["status"] == "interrupted" and (out / n / "checkpoint").exists(), text
    again = subprocess.run(cmd, capture_output=True, text=True)
    assert again.returncode == 0 and again.stdout.count("resumed: ok") == 2, again.stdout + again.stderr
    for n in names:
        res = json.loads((out / n / "results.json").read_text())
        assert res["status"] == "ok" and res["resumed"][0]["from_step"] > 500


def test_sweep_over_case_files(tmp_path):
    """Several case files are one more axis of the sweep: a point per file (named after it) and grid value."""
    files = [ROOT / "cases/buoyancy/A2d_rho2800_ds0.01.toml", ROOT / "cases/buoyancy/A2d_rho500_ds0.01.toml"]
    proc = subprocess.run(lmpsed_cmd("sweep", *files, "--grid", "fluid.alpha=0.5,1.0", "--set", "run.time=0.05",
                                     "--set", "analysis.window=[0.025, 0.05]", "--metric", "submerged_weight_exact",
                                     "--jobs", "2", "--out", tmp_path), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with open(tmp_path / "sweep.csv") as f:
        import csv
        table = list(csv.DictReader(f))
    assert [(r["case"], r["fluid.alpha"]) for r in table] == [
        ("A2d_rho2800_ds0.01", "0.5"), ("A2d_rho2800_ds0.01", "1.0"), ("A2d_rho500_ds0.01", "0.5"),
        ("A2d_rho500_ds0.01", "1.0")]
    w = [float(r["submerged_weight_exact"]) for r in table]   # (rho_s - rho_f) g pi r^2 of each file's grain
    assert w[0] == w[1] == pytest.approx((2800 - 998.21) * 9.81 * np.pi * 0.015 ** 2, rel=1e-9)
    assert w[2] == pytest.approx((500 - 998.21) * 9.81 * np.pi * 0.015 ** 2, rel=1e-9)


def test_sweep_refuses_a_bad_point_before_running(tmp_path):
    proc = subprocess.run(lmpsed_cmd("sweep", DEMO, "--grid", "run.cfl=0.1,0.9", "--out", tmp_path / "s"),
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "run.cfl" in proc.stderr and "0.5" in proc.stderr
    assert not list((tmp_path / "s").glob("*/results.json"))
    proc = subprocess.run(lmpsed_cmd("sweep", DEMO, "--grid", "fluid.alpha"), capture_output=True, text=True)
    assert proc.returncode == 2 and "key=v1,v2" in proc.stderr


def test_parse_grid_values_and_names():
    from lmpsed.sweep import parse_grid, point_name, points

    grid = parse_grid(["grains.0.center=[0.07, 0.3],[0.08,0.3]", "fluid.alpha=0.01,0.02", "case.name=a,b"])
    assert grid[0] == ("grains.0.center", [[0.07, 0.3], [0.08, 0.3]]) and grid[2] == ("case.name", ["a", "b"])
    pts = points(grid)
    assert len(pts) == 8 and pts[1] == {"grains.0.center": [0.07, 0.3], "fluid.alpha": 0.01, "case.name": "b"}
    assert point_name(pts[1]) == "center-0.07x0.3_alpha-0.01_name-b"


@pytest.mark.parametrize("scheduler", ["slurm", "pbs"])
def test_batch_scripts_pass_bash_and_name_their_deck(tmp_path, scheduler):
    out = tmp_path / "job"
    proc = subprocess.run(lmpsed_cmd("batch", DEMO, "--np", "8", "--scheduler", scheduler, "--time", "02:30:00",
                                     "--resume", "--out", out), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    script = out / f"job.{scheduler}"
    assert subprocess.run(["bash", "-n", str(script)]).returncode == 0
    text = script.read_text()
    assert f"RUN_DIR={out.resolve()}\n" in text and 'DECK="$RUN_DIR/in.lmpsed"' in text
    assert (out / "in.lmpsed").exists() and (out / "particles.data").exists()
    assert ("#SBATCH --ntasks=8" in text and "#SBATCH --time=02:30:00" in text) if scheduler == "slurm" else \
        ("mpiprocs=1" in text and "#PBS -l walltime=02:30:00" in text)
    assert "-np 8" in text and "lmpsed resume" in text and str(DEMO) in text
    bad = subprocess.run(lmpsed_cmd("batch", DEMO, "--np", "2", "--scheduler", scheduler, "--time", "2h",
                                    "--out", tmp_path / "bad"), capture_output=True, text=True)
    assert bad.returncode == 2 and "--time" in bad.stderr and "HH:MM:SS" in bad.stderr


EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(script, tmp_path, demo_run):
    """Every script in examples/ runs as a user would run it (the analysis example on the demo run)."""
    arg = demo_run if script.stem == "custom_analysis" else tmp_path / "out"
    proc = subprocess.run([sys.executable, str(script), str(arg)], capture_output=True, text=True, cwd=tmp_path,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]


def test_examples_exist():
    assert {p.stem for p in EXAMPLES} >= {"run_a_case", "custom_analysis", "case_from_python", "sweep_in_python"}
