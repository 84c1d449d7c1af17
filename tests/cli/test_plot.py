"""``rhtn plot DIR``: the figures of a results directory, and a clear error without one."""

from PIL import Image

from rhtn.cli import main


def test_plot_draws_one_png_per_measure_of_the_world_swept(tmp_path, capsys):
    sweep = ["sweep", "--world", "oreschu", "--p", "0,0.5", "--episodes", "3"]
    assert main([*sweep, "--out", str(tmp_path), "--backend", "serial"]) == 0
    capsys.readouterr()
    assert main(["plot", str(tmp_path)]) == 0
    paths = capsys.readouterr().out.split()
    assert [p.rsplit("/", 1)[1] for p in paths] == [
        "oreschu_goals.png",
        "oreschu_penalty.png",
        "oreschu_discrepancies.png",
    ]
    for path in paths:
        with Image.open(path) as image:
            assert image.format == "PNG" and image.size == (800, 560)


def test_plot_of_a_directory_without_results_exits_2_with_one_line(tmp_path, capsys):
    assert main(["plot", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rhtn plot: error: no results in") and err.count("\n") == 1
