"""The paper's seven figures: they exist, are PNG images of the right size, not blank."""

from PIL import Image

from rhtn.lab.figures import FIGURE_DPI, FIGURE_INCHES, figure_name, plot_figures
from rhtn.lab.stats import Cell, Summary

MEASURES = {
    "oreschu": ("goals", "penalty", "discrepancies"),
    "monster": ("goals", "gold", "deaths", "discrepancies"),
}


def _cells():
    cells = []
    for world, measures in MEASURES.items():
        for k, agent in enumerate(("compliant", "nonadaptive", "adaptive")):
            for i, p in enumerate(("0", "0.25", "0.5")):
                for measure in measures:
                    mean = 1.0 + k + 0.2 * i
                    cells.append(
                        Cell(world, agent, p, measure, Summary(mean, mean - 0.3, mean + 0.3, 10))
                    )
    return cells


def test_seven_figures_in_the_papers_order(tmp_path):
    paths = plot_figures(_cells(), tmp_path)
    assert [p.name for p in paths] == [
        "oreschu_goals.png", "oreschu_penalty.png", "oreschu_discrepancies.png",
        "monster_goals.png", "monster_gold.png", "monster_deaths.png",
        "monster_discrepancies.png",
    ]  # fmt: skip


def test_figures_are_non_blank_pngs_of_the_declared_size(tmp_path):
    expected = (round(FIGURE_INCHES[0] * FIGURE_DPI), round(FIGURE_INCHES[1] * FIGURE_DPI))
    for path in plot_figures(_cells(), tmp_path):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        with Image.open(path) as image:
            assert image.size == expected
            colours = image.convert("RGB").getcolors(maxcolors=1_000_000)
        assert len(colours) > 50  # lines, bands, text: far from a blank canvas


def test_only_the_worlds_present_are_drawn_and_a_single_episode_draws_no_band(tmp_path):
    cells = [Cell("monster", "adaptive", p, "gold", Summary(3.0, float("nan"), float("nan"), 1))
             for p in ("0", "0.5")]  # fmt: skip
    paths = plot_figures(cells, tmp_path)
    assert [p.name for p in paths] == [figure_name("monster", "gold")]


def _drawing(monkeypatch):
    """Record the figures drawn from now on (still drawing them)."""
    from rhtn.lab import figures

    drawn = []
    real = figures._draw

    def spy(world, measure, subtitle, series, path):
        drawn.append(path.name)
        real(world, measure, subtitle, series, path)

    monkeypatch.setattr(figures, "_draw", spy)
    return drawn


def test_a_figure_is_drawn_again_only_when_its_data_changed(tmp_path, monkeypatch):
    plot_figures(_cells(), tmp_path)
    drawn = _drawing(monkeypatch)
    assert len(plot_figures(_cells(), tmp_path)) == 7 and drawn == []
    cells = _cells()
    cells[0] = Cell("oreschu", "compliant", "0", "goals", Summary(9.0, 8.0, 10.0, 10))
    plot_figures(cells, tmp_path)
    assert drawn == ["oreschu_goals.png"]
    plot_figures(cells, tmp_path, subtitle="wind q = 0.1")
    assert len(drawn) == 8  # another title: every figure


def test_a_missing_or_replaced_figure_is_drawn_again(tmp_path, monkeypatch):
    paths = plot_figures(_cells(), tmp_path)
    drawn = _drawing(monkeypatch)
    paths[1].unlink()
    paths[2].write_bytes(b"not the figure")
    plot_figures(_cells(), tmp_path)
    assert drawn == ["oreschu_penalty.png", "oreschu_discrepancies.png"]
    (tmp_path / ".drawn.json").write_text("{not json")
    plot_figures(_cells(), tmp_path)
    assert len(drawn) == 9  # an unreadable record: all drawn again
    plot_figures(_cells(), tmp_path, redraw=True)
    assert len(drawn) == 16


def test_each_of_rhtns_variants_is_drawn_in_its_own_colour_and_marker():
    from rhtn.worlds.variants import BUILTIN_VARIANTS

    drawings = [v.drawing for v in BUILTIN_VARIANTS]
    assert all(d.colour for d in drawings)
    assert len({d.colour for d in drawings}) == len({d.marker for d in drawings}) == len(drawings)


def test_a_variants_drawing_is_read_from_its_registry_entry(tmp_path, monkeypatch):
    import dataclasses

    from rhtn.worlds import variants

    plot_figures(_cells(), tmp_path)
    drawn = _drawing(monkeypatch)
    adaptive = variants.VARIANTS["adaptive"]
    recoloured = dataclasses.replace(
        adaptive, drawing=dataclasses.replace(adaptive.drawing, colour="#000000")
    )
    entries = {**variants.VARIANTS, "adaptive": recoloured}
    monkeypatch.setattr(variants, "VARIANTS", entries)
    plot_figures(_cells(), tmp_path)
    assert len(drawn) == 7  # adaptive is in every figure: every one is drawn again
