"""The preset listing: every recommended preset says what it gives, and the listing shows each of them."""

from sc2hrl.config import presets


def test_every_recommended_preset_has_a_summary_and_is_listed(capsys):
    rows = presets.presets()
    names = {name for name, _ in rows}
    assert {"move2beacon", "collect_mineral_shards", "defeat_roaches", "acrobot", "hdrln_array"} <= names
    assert all(text for _, text in rows), [name for name, text in rows if not text]
    presets.main([])
    out = capsys.readouterr().out
    assert all(name in out for name in names)
    assert "ablations/" not in out.split("--all")[0]  # the ablations stay out of the default list


def test_all_lists_the_report_runs_and_the_ablations(capsys):
    presets.main(["--all"])
    out = capsys.readouterr().out
    assert "report/cartpole" in out and "ablations/dqfd_cms" in out
