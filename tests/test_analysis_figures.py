"""Figures: the alpha_M map's values and sign pattern, and every figure written as PNG and PDF."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from analysis import figures as fg
from analysis.__main__ import main
from scene import load_parameter_set


def binary_cases(tables, n: int, prefix: str = "c") -> list[dict]:
    """``n`` model-only binary cases (L and S) as cases_figure takes them, all on the tables fixture's model."""
    ts, prof = tables.model()
    return [{"name": f"{prefix}{k}", "species": ["L", "S"], "diameters": [2.0, 1.0], "timeseries": ts,
             "profiles": prof} for k in range(n)]



def test_species_colours_follow_the_paper():
    c = fg.species_colours(["M", "S", "L"], [1.5, 1.0, 2.0])
    assert c == {"L": fg.LARGE, "M": fg.MIDDLE[0], "S": fg.SMALL}
    assert len(set(fg.species_colours(list("ABCD"), [2, 1.5, 1.25, 1]).values())) == 4


def test_alpha_map_sign_pattern_of_the_paper():
    params = load_parameter_set("default", "test").values
    fl, fs, alpha = fg.alpha_map([2.0, 1.5, 1.0], 0.58, params, 1, n=21)

    def at(f_l, f_s):
        return alpha[int(round(20 * f_s)), int(round(20 * f_l))]

    assert at(0.0, 0.0) == pytest.approx(0.0, abs=1e-12)          # pure medium: alpha_MM = 0
    assert np.isnan(at(0.8, 0.8))                                 # f_L + f_S > 1 is not a mixture
    assert at(0.25, 0.50) > 0 and at(0.20, 0.70) > 0              # medium rises (fig. 6d, g)
    assert at(0.50, 0.25) < 0 and at(0.70, 0.20) < 0              # medium sinks (fig. 6f, i)
    assert abs(at(0.25, 0.25)) < 0.1 and abs(at(0.20, 0.10)) < 0.1  # near the zero contour (6e, h)


def test_all_figures_png_and_pdf(tables, run_scene_file, tmp_path):
    model = tables.write(tmp_path / "model", *tables.model())
    dem = tables.write(tmp_path / "dem", *tables.dem(sd=True))
    assert main(["figures", "--dem", str(dem), "--model", str(model), "--model-dashed", str(model),
                 "--scene", str(run_scene_file), "-o", str(tmp_path / "fig")]) == 0
    for stem in ("profiles", "phi_profiles", "ycom", "vavg"):
        for ext in ("png", "pdf"):
            assert (tmp_path / "fig" / f"{stem}.{ext}").stat().st_size > 1000


def test_spanwise_and_snapshot_figures(make_dem_run, tmp_path):
    run = make_dem_run(tmp_path / "run")
    assert main(["dem", str(run), "--profile-times", "0", "40", "--slices", "2", "-o", str(tmp_path / "dem")]) == 0
    assert main(["figures", "--dem", str(tmp_path / "dem"), "--run", str(run), "--times", "40",
                 "-o", str(tmp_path / "fig")]) == 0
    names = {p.name for p in (tmp_path / "fig").iterdir()}
    for stem in ("spanwise_profiles_t40", "spanwise_map_t40", "snapshots_side", "snapshots_slices", "ycom"):
        assert f"{stem}.png" in names and f"{stem}.pdf" in names


def test_alpha_map_cli(tmp_path):
    scene = tmp_path / "tern.yaml"
    scene.write_text("""
name: tern-2-map
species:
  - {name: L, d: 2.0, fraction: 0.3333333333}
  - {name: M, d: 1.5, fraction: 0.3333333333}
  - {name: S, d: 1.0, fraction: 0.3333333334}
theta: 25
depth: 20
t_end: 100
""")
    assert main(["alpha-map", "--scene", str(scene), "--phi", "0.58", "-o", str(tmp_path / "a")]) == 0
    assert (tmp_path / "a" / "alpha_M_map.pdf").read_bytes()[:5] == b"%PDF-"
    image = plt.imread(tmp_path / "a" / "alpha_M_map.png")
    assert image.shape[0] > 200 and image[..., :3].std() > 0.05          # a drawn map, not a blank page


@pytest.mark.parametrize("kind", ["ycom", "profiles", "vavg"])
def test_fixed_layout_keeps_every_panel_inside_and_apart(tables, kind):
    """The many-panel figures skip tight_layout's extra draw: their fixed margins must still hold
    every panel's tick labels, axis labels (two lines in the profiles' first column) and title
    inside the figure, without two panels overlapping."""
    cases = binary_cases(tables, 5, prefix="tern-1.5-case")
    fig = fg.cases_figure(kind, cases)
    renderer = fig.canvas.get_renderer()
    outer = fig.bbox
    boxes = [ax.get_tightbbox(renderer) for ax in fig.axes if ax.get_visible() and ax.get_subplotspec() is not None]
    assert len(boxes) == (10 if kind == "profiles" else 5)
    for box in boxes:
        assert box.x0 >= outer.x0 - 0.5 and box.y0 >= outer.y0 - 0.5, box
        assert box.x1 <= outer.x1 + 0.5 and box.y1 <= outer.y1 + 0.5, box
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            overlap_x = min(a.x1, b.x1) - max(a.x0, b.x0)
            overlap_y = min(a.y1, b.y1) - max(a.y0, b.y0)
            assert overlap_x <= 0.5 or overlap_y <= 0.5, (a, b)
    plt.close(fig)


def test_cases_figure_one_panel_per_case_and_overlays(tables, tmp_path):
    ts, prof = tables.model()
    cases = binary_cases(tables, 4)
    cases.append({"name": "one", "species": ["S"], "diameters": [1.0], "timeseries": ts.drop(columns="y_com_L"),
                  "profiles": prof.drop(columns="f_L")})
    fig = fg.cases_figure("ycom", cases)
    assert sum(ax.get_visible() for ax in fig.axes if ax.get_title()) == 5   # 3 + 2 panels, one spare hidden
    fig = fg.cases_figure("profiles", cases)
    assert sum(ax.get_visible() for ax in fig.axes) == 4 * 2 + 1            # a row per case, a panel per species
    assert fg.save(fig, tmp_path / "p", ["png"])[0].stat().st_size > 1000
    with pytest.raises(ValueError, match="unknown kind"):
        fg.cases_figure("snapshots", cases)
    pair = {"label": "c", "names": ("c-a", "c-b"), "legend": ("lines", "symbols"), "species": ["L", "S"],
            "diameters": [2.0, 1.0], "first": ts, "second": ts, "worst": 0.0}
    ax = fg.overlays_figure([pair]).axes[0]
    assert "c: max" in ax.get_title()
    labels = [t.get_text() for t in ax.get_legend().get_texts()] if ax.get_legend() else []
    assert any("lines" in t for t in labels) and any("symbols" in t for t in labels), labels


@pytest.mark.parametrize("kind", ["ycom", "profiles", "vavg"])
def test_titles_at_the_top_are_where_matplotlib_would_place_them(tables, kind, monkeypatch):
    """Titles are set at y = 1 (fg.TITLE_Y) instead of matplotlib's automatic placement, which
    measures every panel's x ticks to clear any on top: the figures have none there, so the
    drawn pixels are the same."""
    cases = binary_cases(tables, 4)

    def pixels():
        fig = fg.cases_figure(kind, cases)
        fig.canvas.draw()
        image = np.asarray(fig.canvas.buffer_rgba()).copy()
        titles = [ax.title.get_window_extent().bounds for ax in fig.axes if ax.get_visible() and ax.get_title()]
        plt.close(fig)
        return image, titles

    fixed, fixed_titles = pixels()
    monkeypatch.setattr(fg, "TITLE_Y", None)                  # matplotlib's automatic placement
    automatic, automatic_titles = pixels()
    assert fixed_titles and fixed_titles == automatic_titles
    assert np.array_equal(fixed, automatic)


