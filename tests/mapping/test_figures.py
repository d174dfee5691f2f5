"""The mapping bench group measures what it names, on its own synthetic inputs."""

from __future__ import annotations

from testbench.bench import figures_mapping


def test_map_update_figure_is_a_positive_time() -> None:
    ms = figures_mapping.map_update_ms(320, 200, repeats=3)
    assert 0.0 < ms < 1000.0


def test_fmm_figures_time_and_path_quality() -> None:
    figs = figures_mapping.fmm_figures(repeats=1)
    assert set(figs) == {
        "fmm_ms_20m_5cm",
        "fmm_cpu_ms_20m_5cm",
        "fmm_full_field_ms_20m_5cm",
        "fmm_path_over_geodesic",
    }
    assert figs["fmm_ms_20m_5cm"] > 0 and figs["fmm_full_field_ms_20m_5cm"] > 0
    # The fast (corridor) plan is within 5 % of the full-field geodesic on the bench grid.
    assert 0.97 <= figs["fmm_path_over_geodesic"] <= 1.05
