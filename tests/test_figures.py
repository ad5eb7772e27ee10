"""Tests of the figure modules (``shcsnake.figures``) and ``shcsnake figures``.

Every plot function runs on small synthetic frames with the documented columns
(docs/interfaces.md); the tests check the axes and their labels, not the pixels.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib as mpl  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import shcsnake.cli as cli  # noqa: E402
from shcsnake import STUDY_CONTROLLERS  # noqa: E402
from shcsnake.control.shc import anguilliform_scale, weight_matrix  # noqa: E402
from shcsnake.figures._style import (  # noqa: E402
    CONTROLLERS,
    controller_label,
    controllers_present,
    save_figure,
)
from shcsnake.figures.fig05 import cot_vs_t_start, plot_fig05  # noqa: E402
from shcsnake.figures.fig06 import plot_fig06  # noqa: E402
from shcsnake.figures.fig07 import plot_fig07  # noqa: E402
from shcsnake.figures.fig08 import plot_fig08  # noqa: E402
from shcsnake.figures.fig09 import plot_fig09  # noqa: E402
from shcsnake.figures.fig10 import plot_fig10, progress_table  # noqa: E402
from shcsnake.figures.figE1 import SINKS, plot_figE1  # noqa: E402
from shcsnake.figures.figS1 import plot_figS1  # noqa: E402
from shcsnake.figures.figS2 import convergence_by_group, plot_figS2  # noqa: E402
from shcsnake.figures.figS3 import plot_figS3  # noqa: E402
from shcsnake.robot import Robot  # noqa: E402

OPEN_WATER = ("serpenoid", "shc_lu", "shc_anguilliform", "shc_learned")
G, M_TOTAL = 9.81, 3.44


# --------------------------------------------------------------------------- data


def _series(
    controller: str,
    environment: str,
    t_end: float = 30.0,
    dt: float = 0.05,
    v: float = 0.25,
    power: float = 2.0,
) -> pd.DataFrame:
    """A synthetic time series with every documented column (not a simulation)."""
    t = np.round(np.arange(0.0, t_end + 1e-9, dt), 6)
    w = 2.0 * np.pi / 3.6
    d = {
        "controller": controller,
        "environment": environment,
        "t": t,
        "x_cm": v * t,
        "y_cm": 0.02 * np.sin(w * t),
    }
    for i in range(6):
        d[f"theta_{i + 1}"] = 0.3 * np.sin(w * t + 0.7 * i)
    for i in range(5):
        d[f"phi_{i + 1}"] = d[f"theta_{i + 2}"] - d[f"theta_{i + 1}"]
        d[f"phi_ref_{i + 1}"] = 0.52 * np.sin(w * t + 0.7 * i)
        d[f"u_{i + 1}"] = np.cos(w * t + 0.7 * i)
    for k in range(18):
        d[f"x_{k + 1}"] = np.clip(np.cos(w * t - 2 * np.pi * (k % 9) / 9), 4e-4, 1.0)
    for i in range(5):
        d[f"f_{i + 1}"] = 3.0 * np.sin(w * t + 0.7 * i)
    d["z_T"] = (np.sin(3.0 * t) > 0.3).astype(float)
    d["power"] = np.full(t.size, power)
    d["energy"] = power * t
    d["x_tail"] = d["x_cm"] - 0.55
    d["x_head"] = d["x_cm"] + 0.55
    return pd.DataFrame(d)


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot(
        half_length=np.array([0.09] * 5 + [0.11]),
        mass=np.array([0.5] * 5 + [0.94]),
        e1=0.09,
        e2=0.035,
    )


@pytest.fixture(scope="module")
def open_series() -> pd.DataFrame:
    return pd.concat(
        [_series(c, "open", v=0.2 + 0.02 * k) for k, c in enumerate(OPEN_WATER)],
        ignore_index=True,
    )


@pytest.fixture(scope="module")
def weights() -> dict[str, np.ndarray]:
    lam = np.tile([3.0, 3.0, 7.0, 7.0], (5, 1))
    learned = lam + np.linspace(-0.5, 0.5, 20).reshape(5, 4)
    return {
        "shc_lu": weight_matrix(lam),
        "shc_anguilliform": weight_matrix(lam * anguilliform_scale(6)[:, None]),
        "shc_learned": weight_matrix(learned),
    }


def _runs() -> pd.DataFrame:
    rng = np.random.default_rng(7)
    rows = []
    for c in OPEN_WATER:
        r = {
            "experiment": "open_water",
            "controller": c,
            "environment": "open",
            "status": "ok",
            "v_avg": 0.28,
            "cot": 0.1,
            "progress": None,
        }
        r |= {f"amp_{j}": 30.0 - 2 * j for j in range(1, 6)}
        r |= {f"phase_{j}": 40.0 - j for j in range(1, 5)}
        rows.append(r)
    for c in STUDY_CONTROLLERS:
        for w in np.round(np.arange(0.20, 0.71, 0.05), 2):
            v = 0.25 * np.tanh((w - 0.3) / 0.1)
            rows.append(
                {
                    "experiment": "straight",
                    "controller": c,
                    "width": w,
                    "environment": f"straight:{w:.2f}",
                    "status": "ok",
                    "v_avg": v,
                    "cot": 0.1 / v if v > 0 else np.nan,
                }
            )
        for ch in range(6):
            v = float(rng.uniform(0.01, 0.12))
            rows.append(
                {
                    "experiment": "uneven",
                    "controller": c,
                    "channel": ch,
                    "environment": f"uneven:{ch}",
                    "status": "excluded" if ch == 5 else "ok",
                    "progress": ("continual", "intermittent", "ceased")[ch % 3],
                    "v_avg": v,
                    "cot": 0.05 / v,
                    "t_start": 8.0,
                }
            )
    df = pd.DataFrame(rows)
    df["controller"] = pd.Categorical(
        df["controller"], categories=CONTROLLERS, ordered=True
    )
    return df


@pytest.fixture(scope="module")
def runs() -> pd.DataFrame:
    return _runs()


@pytest.fixture(scope="module")
def channels() -> pd.DataFrame:
    x = np.round(np.arange(0.0, 12.0, 0.025), 4)
    frames = []
    for ch in range(6):
        wiggle = np.where(x > 1.5, 0.05 * np.sin(x * (1 + ch)), 0.0)
        frames.append(
            pd.DataFrame(
                {
                    "channel": ch,
                    "x": x,
                    "y_lower": -0.25 + wiggle,
                    "y_upper": 0.25 + wiggle,
                    "seed": 1,
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


@pytest.fixture(scope="module")
def uneven_series() -> pd.DataFrame:
    cols = ["controller", "environment", "t", "x_cm", "y_cm"]
    cols += [f"theta_{i}" for i in range(1, 7)] + ["z_T", "x_tail", "x_head", "energy"]
    frames = []
    for k, c in enumerate(STUDY_CONTROLLERS):
        for ch in range(6):
            s = _series(c, f"uneven:{ch}", t_end=20.0, dt=0.1, v=0.05 + 0.01 * k)
            s["x_cm"] += 0.65
            frames.append(s[cols])
    return pd.concat(frames, ignore_index=True)


def _bca(runs: pd.DataFrame, value: str) -> pd.DataFrame:
    ok = runs[(runs["experiment"] == "uneven") & (runs["status"] == "ok")]
    g = ok.groupby("controller", observed=True)[value]
    m = g.mean()
    return pd.DataFrame(
        {
            "group": m.index.astype(str),
            "n": g.size().to_numpy(),
            "mean": m.to_numpy(),
            "lower": 0.9 * m.to_numpy(),
            "upper": 1.1 * m.to_numpy(),
            "reason": "",
        }
    )


def _labels(fig: Figure) -> tuple[set[str], set[str]]:
    return ({ax.get_xlabel() for ax in fig.axes}, {ax.get_ylabel() for ax in fig.axes})


def _texts(fig: Figure) -> set[str]:
    return {t.get_text() for ax in fig.axes for t in ax.texts}


# --------------------------------------------------------------------------- style


class TestStyle:
    def test_controllers_follow_spec_order(self):
        assert CONTROLLERS[:7] == (
            "serpenoid",
            "serpenoid_T",
            "shc_lu",
            "shc_lu_T",
            "shc_learned_T",
            "shc_anguilliform",
            "shc_learned",
        )
        # beyond the paper (docs/future.md), appended after the paper's
        assert CONTROLLERS[7:] == ("serpenoid_joint_T", "shc_joint_T")
        assert controllers_present(["shc_lu", "serpenoid", "x", "shc_lu"]) == [
            "serpenoid",
            "shc_lu",
            "x",
        ]
        assert controller_label("shc_lu_T") == "Lateral Undulation SHC (+T)"

    def test_save_figure_writes_png_and_pdf_deterministically(self, tmp_path):
        fig = plot_fig09(_runs())
        a = save_figure(fig, tmp_path / "a" / "fig.png")
        b = save_figure(fig, tmp_path / "b" / "fig.png")
        assert [p.name for p in a] == ["fig.png", "fig.pdf"]
        for pa, pb in zip(a, b, strict=True):
            assert pa.read_bytes() == pb.read_bytes()
        assert a[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        pdf = a[1].read_bytes()
        assert pdf[:5] == b"%PDF-"
        assert b"CreationDate" not in pdf
        assert not list(tmp_path.rglob("*.tmp"))

    def test_plot_functions_leave_rcparams_alone(self, runs):
        before = dict(mpl.rcParams)
        plot_fig09(runs)
        assert dict(mpl.rcParams) == before


# --------------------------------------------------------------------------- figures


class TestFig05:
    def test_cot_vs_t_start_constant_power_and_speed(self, open_series):
        # energy = P t and X = v t give COT = P / (G m v) for every t_start over the
        # displacement since t_start, and P (T - t0) / (G m v T) over X_CM(T) (printed)
        t0 = np.array([0.0, 1.0, 5.0])
        t_end = open_series["t"].max()
        for distance in ("displacement", "position"):
            cot = cot_vs_t_start(
                open_series, t0, m_total=M_TOTAL, gravity=G, distance=distance
            )
            for k, c in enumerate(OPEN_WATER):
                expect = 2.0 / (G * M_TOTAL * (0.2 + 0.02 * k))
                if distance == "position":
                    expect = expect * (t_end - t0) / t_end
                got = cot.loc[cot["controller"] == c, "cot"].to_numpy()
                np.testing.assert_allclose(got, expect, rtol=1e-9)

    def test_plot_fig05_axes_and_labels(self, open_series):
        fig = plot_fig05(open_series, m_total=M_TOTAL)
        assert len(fig.axes) == 4
        xl, yl = _labels(fig)
        assert {"Time (s)", r"$X_{CM}$ (m)", r"$t_{start}$ (s)"} <= xl
        assert {r"Joint angle $\phi_i$ (°)", r"$Y_{CM}$ (m)", "Cost of transport"} <= yl
        assert {"A", "B", "C", "D"} <= _texts(fig)


class TestFig06:
    def test_plot_fig06_axes_and_labels(self, open_series, runs, weights):
        fig = plot_fig06(open_series, runs, weights)
        assert len(fig.axes) == 7
        xl, yl = _labels(fig)
        assert "Time (s)" in xl and "Joint (1 = tail, 5 = head)" in xl
        assert {
            "Kernel activity $x$",
            "$f_5(x)$ (rad/s²)",
            "Joint amplitude (°)",
            r"Joint phase offset $\Delta\delta_j$ (°)",
        } <= yl
        assert set("ABCDEF") <= _texts(fig)


class TestFig07:
    def test_plot_fig07_heatmaps_colorbar_amplitudes(self, weights):
        fig = plot_fig07(weights)
        assert len(fig.axes) == 5  # 3 heatmaps, colour bar, weight amplitudes
        images = [ax for ax in fig.axes if ax.images]
        assert len(images) == 3
        assert images[0].images[0].get_array().shape == (5, 18)
        xl, yl = _labels(fig)
        assert "Joint $j$ (1 = tail, 5 = head)" in xl
        assert "Weight $w_{jk}$" in yl

    def test_plot_fig07_rejects_bad_shape(self):
        with pytest.raises(ValueError, match="weights"):
            plot_fig07({"shc_lu": np.zeros((5, 9, 2))})


class TestFig08:
    def test_plot_fig08_axes_and_labels(self, robot):
        series = pd.concat(
            [_series(c, "straight:0.30") for c in STUDY_CONTROLLERS],
            ignore_index=True,
        )
        fig = plot_fig08(series, robot=robot)
        assert len(fig.axes) == 5
        xl, yl = _labels(fig)
        assert {"x (m)", "Time (s)"} <= xl
        assert {
            r"Forward position $X_{CM}$ (m)",
            "Kernel activity $x$",
            r"Joint angle $\phi_i$ (°)",
        } <= yl
        # 4 snapshots x 6 link rectangles
        assert len(fig.axes[0].patches) == 24


class TestFig09:
    def test_plot_fig09_axes_and_labels(self, runs):
        fig = plot_fig09(runs)
        assert len(fig.axes) == 2
        xl, yl = _labels(fig)
        assert xl == {"Channel width W (m)"}
        assert yl == {r"Average velocity $v_{avg}$ (m/s)", "Cost of transport"}
        assert len(fig.axes[0].lines) == len(STUDY_CONTROLLERS) + 1  # + zero line


class TestFig10:
    def test_progress_table_percentages(self, runs):
        table = progress_table(runs)
        assert list(table.index) == list(STUDY_CONTROLLERS)
        np.testing.assert_allclose(
            table[["continual", "intermittent", "ceased"]].sum(axis=1), 100.0
        )
        assert (table["n"] == 5).all()  # channel 5 is excluded

    def test_plot_fig10_axes_and_labels(self, runs, channels, uneven_series, robot):
        fig = plot_fig10(
            runs,
            channels,
            uneven_series,
            _bca(runs, "v_avg"),
            _bca(runs, "cot"),
            robot=robot,
            channel=2,
        )
        assert len(fig.axes) == len(STUDY_CONTROLLERS) + 3
        xl, yl = _labels(fig)
        assert "y (m)" in yl
        assert {
            "Runs (%)",
            r"Average velocity $v_{avg}$ (m/s)",
            "Cost of transport",
        } <= yl
        assert any(label.startswith("x (m)") for label in xl)
        assert {"A", "B", "C", "D"} <= _texts(fig)

    def test_plot_fig10_default_channel(self, runs, channels, uneven_series, robot):
        fig = plot_fig10(runs, channels, uneven_series, robot=robot)
        assert len(fig.axes) == len(STUDY_CONTROLLERS) + 3


class TestSupplementary:
    def test_plot_figS1_axes_and_labels(self):
        it = pd.DataFrame(
            {
                "iteration": np.arange(10),
                "cost": -np.arange(10.0),
                "v_avg": 0.28 + 0.001 * np.arange(10),
                "cot": 0.1 - 0.001 * np.arange(10),
            }
        )
        fig = plot_figS1(it)
        assert len(fig.axes) == 2
        xl, yl = _labels(fig)
        assert xl == {"Iteration"}
        assert yl == {r"Average velocity $v_{avg}$ (m/s)", "Cost of transport"}

    def test_convergence_last_row_is_reported_bca(self, runs):
        from shcsnake.stats import bca_by_group

        ok = runs.query("experiment == 'uneven' and status == 'ok'")
        conv = convergence_by_group(ok, "cot", seed=11, n_resamples=300, step=100)
        assert set(conv["n_resamples"]) == {100, 200, 300}
        last = conv[(conv["method"] == "BCa") & (conv["n_resamples"] == 300)]
        ref = bca_by_group(ok, "cot", "controller", seed=11, n_resamples=300)
        np.testing.assert_allclose(last["lower"], [r.lower for r in ref])
        np.testing.assert_allclose(last["upper"], [r.upper for r in ref])
        assert list(last["group"]) == [str(r.group) for r in ref]

    @pytest.mark.parametrize(
        ("plot", "value", "ylabel"),
        [
            (plot_figS2, "cot", "Mean cost of transport"),
            (plot_figS3, "v_avg", r"Mean velocity $v_{avg}$ (m/s)"),
        ],
    )
    def test_plot_convergence_axes_and_labels(self, runs, plot, value, ylabel):
        ok = runs.query("experiment == 'uneven' and status == 'ok'")
        conv = convergence_by_group(ok, value, seed=3, n_resamples=200, step=50)
        fig = plot(conv, _bca(runs, value))
        visible = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
        assert len(visible) == len(STUDY_CONTROLLERS)
        assert {ax.get_ylabel() for ax in visible} == {ylabel}
        assert {ax.get_xlabel() for ax in visible} == {"Bootstrap resamples B"}
        assert {ax.get_title(loc="left") for ax in visible} == {
            controller_label(c) for c in STUDY_CONTROLLERS
        }

    def test_plot_convergence_marks_where_each_bound_stabilises(self, runs):
        from shcsnake.stats import stable_from

        ok = runs.query("experiment == 'uneven' and status == 'ok'")
        conv = convergence_by_group(ok, "cot", seed=3, n_resamples=400, step=20)
        last = conv[(conv["method"] == "BCa") & (conv["n_resamples"] == 400)]
        bca = last[["group", "lower", "upper"]].assign(
            lower_mcse=0.02 * last["lower"].abs(), upper_mcse=0.02 * last["upper"]
        )
        fig = plot_figS2(conv, bca)
        expected = set()
        for r in bca.itertuples():
            d = conv[(conv["group"] == r.group) & (conv["method"] == "BCa")]
            for bound, err in (("lower", r.lower_mcse), ("upper", r.upper_mcse)):
                b = stable_from(d["n_resamples"], d[bound], getattr(r, bound), err)
                assert b is not None and 20 <= b <= 400
                expected.add(f"{b:,}")
        labels = {t.get_text() for ax in fig.axes for t in ax.texts}
        assert expected <= labels
        # the legend explains the band and the ticks
        legend = [t.get_text() for ax in fig.axes if ax.get_legend()
                  for t in ax.get_legend().get_texts()]  # fmt: skip
        assert "bound stable from this B on" in legend


def _with_accounts(runs: pd.DataFrame) -> pd.DataFrame:
    """The run rows with energy accounts: a run's motor work goes 60 % to drag,
    10 % to wall damping, 5 % each to stiction and kinetic friction, 15 % back into
    the motors, 5 % left (kinetic and elastic energy)."""
    from shcsnake.energy import COLUMNS

    df = runs.copy()
    df["duration"] = 20.0
    df["energy_first"], df["energy_end"] = 0.0, 12.0
    df["t_first"], df["t_end"] = 0.0, 20.0
    for c in COLUMNS:
        df[c] = 0.0
    pos = 10.0 + np.arange(len(df)) % 3
    df["e_motor_pos"] = pos
    for col, share in (("e_drag", 0.6), ("e_wall_damping", 0.1), ("e_stiction", 0.05),
                       ("e_kinetic_friction", 0.05), ("e_motor_neg", 0.15)):  # fmt: skip
        df[col] = -share * pos
    return df


class TestFigE1:
    def test_bars_stack_the_positive_motor_work_by_sink(self, runs):
        df = _with_accounts(runs)
        fig = plot_figE1(df)
        axes = fig.get_axes()
        assert [a.get_title(loc="left") for a in axes] == [
            "Open water", "Straight channels", "Uneven channels"]  # fmt: skip
        ok = df[(df["experiment"] == "uneven") & (df["status"] == "ok")]
        want = ok.groupby("controller", observed=True)["e_motor_pos"].mean() / 20.0
        bars = [p for p in axes[2].patches]  # sink by sink, controller by controller
        n = len(want)
        assert len(bars) == n * (len(SINKS) + 1)
        tops = [max(b.get_y() + b.get_height() for b in bars[k::n]) for k in range(n)]
        np.testing.assert_allclose(tops, want.to_numpy(), rtol=1e-12)
        drag = [b.get_height() for b in bars[:n]]
        np.testing.assert_allclose(drag, 0.6 * want.to_numpy(), rtol=1e-12)
        legend = {t.get_text() for t in fig.legends[0].get_texts()}
        assert {"drag", "wall damping", "paper COT·G·m·v", "Σ|uφ̇| (Eq. 20)"} <= legend

    def test_runs_without_accounts_are_refused(self, runs):
        with pytest.raises(ValueError, match="energy accounts"):
            plot_figE1(runs)


# --------------------------------------------------------------------------- CLI


@pytest.fixture
def only_figures_command(monkeypatch):
    """The real dispatcher with only this sub-command (others may be in flux)."""
    monkeypatch.setattr(cli, "COMMANDS", ("figures",))


@pytest.mark.usefixtures("only_figures_command")
class TestCli:
    def test_missing_input_exits_2_naming_the_file(self, tmp_path, capsys):
        rc = cli.main(
            [
                "figures",
                "fig09",
                "--results",
                str(tmp_path),
                "--out",
                str(tmp_path / "fig09.png"),
            ]
        )
        assert rc == 2
        err = capsys.readouterr().err
        assert "missing input" in err
        assert str(tmp_path / "runs.parquet") in err
        assert not (tmp_path / "fig09.png").exists()

    def test_missing_uneven_series_names_the_shards(
        self, tmp_path, capsys, runs, channels
    ):
        runs.to_parquet(tmp_path / "runs.parquet")
        (tmp_path / "channels").mkdir()
        channels.to_parquet(tmp_path / "channels" / "uneven.parquet")
        rc = cli.main(
            [
                "figures",
                "fig10",
                "--results",
                str(tmp_path),
                "--out",
                str(tmp_path / "fig10.png"),
            ]
        )
        assert rc == 2
        assert "shard0_series.parquet" in capsys.readouterr().err

    def test_fig09_writes_png_and_pdf(self, tmp_path, capsys, runs):
        runs.to_parquet(tmp_path / "runs.parquet")
        out = tmp_path / "figs" / "fig09.png"
        rc = cli.main(
            ["figures", "fig09", "--results", str(tmp_path), "--out", str(out)]
        )
        assert rc == 0
        assert out.is_file() and out.with_suffix(".pdf").is_file()
        assert '"figure": "fig09"' in capsys.readouterr().out

    def test_figE1_writes_png_and_refuses_runs_without_accounts(
        self, tmp_path, capsys, runs
    ):
        _with_accounts(runs).to_parquet(tmp_path / "runs.parquet")
        out = tmp_path / "figE1.png"
        argv = ["figures", "figE1", "--results", str(tmp_path), "--out", str(out)]
        assert cli.main(argv) == 0 and out.with_suffix(".pdf").is_file()
        runs.to_parquet(tmp_path / "runs.parquet")
        out.unlink()
        assert cli.main(argv) == 2 and not out.exists()
        assert "energy accounts" in capsys.readouterr().err

    def test_unknown_figure_is_a_usage_error(self, tmp_path):
        with pytest.raises(SystemExit) as exc:
            cli.main(
                [
                    "figures",
                    "fig99",
                    "--results",
                    str(tmp_path),
                    "--out",
                    str(tmp_path / "x.png"),
                ]
            )
        assert exc.value.code == 2

    def test_out_must_be_png(self, tmp_path, capsys, runs):
        runs.to_parquet(tmp_path / "runs.parquet")
        rc = cli.main(
            [
                "figures",
                "fig09",
                "--results",
                str(tmp_path),
                "--out",
                str(tmp_path / "fig09.svg"),
            ]
        )
        assert rc == 2
        assert "--out" in capsys.readouterr().err
